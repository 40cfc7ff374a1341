// esr/pipeline/local_ops.h: edge flip, split and collapse on M, each checked in layers (docs/DESIGN.md#local-operations):
// topology (OpenMesh's is_flip_ok / is_collapse_ok, valences, feature rules), then geometry
// (no fold-over, a convex hinge for flips, a min-angle gain in the Delaunay pass), then fidelity
// (E_smth and E_dist on every created or changed face). They keep the surface tracking in sync.
// A refused operation leaves M exactly as it was and is counted by reason, never thrown.
#pragma once

#include "esr/core/stats_fields.h"
#include "esr/core/tuning.h"
#include "esr/surface/fidelity.h"
#include "esr/metrics/metrics.h"
#include "esr/tracking/surface_map.h"
#include "esr/tracking/work_mesh.h"

#include <array>
#include <cstddef>
#include <optional>

namespace esr {

enum class OpRefusal { None, Topology, Feature, Geometry, NoGain, PatchFailed, Inadmissible };

struct OpCounts {
    std::size_t applied = 0;
    std::size_t topology = 0, feature = 0, geometry = 0, no_gain = 0, patch_failed = 0, inadmissible = 0;
    void count(OpRefusal r);
    std::size_t refused() const { return topology + feature + geometry + no_gain + patch_failed + inadmissible; }

    template <class Visit>
    static void for_each_field(Visit&& visit)
    {
        visit("applied", &OpCounts::applied);
        visit("refused_topology", &OpCounts::topology);
        visit("refused_feature", &OpCounts::feature);
        visit("refused_geometry", &OpCounts::geometry);
        visit("refused_no_gain", &OpCounts::no_gain);
        visit("refused_patch", &OpCounts::patch_failed);
        visit("refused_fidelity", &OpCounts::inadmissible);
    }
};

struct LocalOpStats {
    OpCounts flips, splits, collapses;

    template <class Visit>
    static void for_each_field(Visit&& visit)
    {
        visit("flips", &LocalOpStats::flips);
        visit("splits", &LocalOpStats::splits);
        visit("collapses", &LocalOpStats::collapses);
    }
};

/// What a flip must do for the angles of its two faces.
enum class FlipRule {
    AnyAngles,       // the connectivity flips of the regularization (paper §5)
    RaisesMinAngle,  // the Delaunay rule (paper §3): the smallest of the six angles grows by more
                     // than Tuning::delaunay_min_gain_rad
};

/// How an operation judges the faces it creates or changes (paper §2.2, docs/DESIGN.md#fidelity).
enum class FaceRule {
    Faithful,  // the fidelity test, as each operation states it
    Repair,    // for removing caps and needles: faces judged by their distance to the surface
               // where the corner normals say little (each operation states how)
};

/// The Delaunay rule of LocalOps::flip for an interior edge e: flipping it raises the smallest of
/// the six angles of its two faces by more than min_gain_rad. `before_tan`, if given, receives
/// the min_angle_tan of the smaller smallest angle of the two faces as they are.
bool flip_raises_min_angle(const TriMesh& m, TriMesh::EdgeHandle e, double min_gain_rad,
                           double* before_tan = nullptr);

class LocalOps {
public:
    /// `tuning`: the Delaunay rule's gain and the tiny-edge ratio of check_collapse.
    LocalOps(WorkMesh& work, SurfaceMap& map, FidelityThresholds fidelity, const Tuning& tuning = {})
        : work_(work), map_(map), fidelity_(fidelity), min_gain_rad_(tuning.delaunay_min_gain_rad),
          tiny_edge_ratio_(tuning.tiny_edge_ratio)
    {
    }

    //  flip(e):   c          c     h = halfedge a->b of e, c on its left, d on its right;
    //           a-h-b  =>  a | b   the new edge c-d reuses e.
    //             d          d
    /// FaceRule::Faithful: both new faces admissible. FaceRule::Repair: the new faces need only be
    /// no worse (in fidelity error) than the two they replace, or else face the surface with the
    /// new edge near it (edge_near_surface).
    OpRefusal flip(TriMesh::EdgeHandle e, FlipRule rule, FaceRule faces = FaceRule::Faithful);

    //  split(e):  c          c       the new vertex m lies on the surface at the midpoint:
    //           a---b  =>  a-m-b     lifted through the hinge (a, b, c), or at the arc-length
    //             d          d       midpoint of the curve for a feature edge.
    /// Returns the new vertex through `created` when applied. With `max_error` the new faces need
    /// not be admissible, only of fidelity error below it (refinement of faces that are
    /// inadmissible from the start, paper §3.4; docs/DESIGN.md#refinement).
    OpRefusal split(TriMesh::EdgeHandle e, TriMesh::VertexHandle* created = nullptr,
                    std::optional<double> max_error = std::nullopt);

    /// The fidelity error err(f) of a face of M (with the side normals facing it).
    double face_error(TriMesh::FaceHandle f) const;
    /// The fidelity test for a face of M as it is (cheaper than face_error: no angles).
    bool face_is_admissible(TriMesh::FaceHandle f) const;

    //  collapse(h): a -> b  removes a = from(h); b keeps its place on the surface.
    /// FaceRule::Faithful: every face around b admissible, or no worse than the worst around a
    /// where those fail already. FaceRule::Repair (for removing needles): a face that fails the
    /// fidelity test is accepted too if it faces the surface and its edges from b are near it,
    /// as for flips.
    OpRefusal collapse(TriMesh::HalfedgeHandle h, FaceRule faces = FaceRule::Faithful);
    /// Tries both directions of e and applies the valid one whose star keeps the larger smallest
    /// angle.
    OpRefusal collapse_edge(TriMesh::EdgeHandle e, FaceRule faces = FaceRule::Faithful);

    /// Checks of collapse(h) without applying it; `min_angle` receives the resulting star's
    /// smallest angle.
    OpRefusal check_collapse(TriMesh::HalfedgeHandle h, double* min_angle = nullptr,
                             FaceRule faces = FaceRule::Faithful) const;

    const LocalOpStats& stats() const { return stats_; }
    FidelityThresholds fidelity() const { return fidelity_; }
    /// Stage 1 relaxes the thresholds where the count stalls (docs/DESIGN.md#stalled-decimation).
    void set_fidelity(const FidelityThresholds& fidelity) { fidelity_ = fidelity; }

private:
    /// The two halves of check_collapse.
    OpRefusal check_collapse_connectivity(TriMesh::HalfedgeHandle h) const;
    OpRefusal check_collapse_faces(TriMesh::HalfedgeHandle h, double* min_angle, FaceRule faces) const;
    /// collapse(h) once check_collapse(h) has passed: OpenMesh's collapse, feature edges merged.
    void apply_collapse(TriMesh::HalfedgeHandle h);
    /// The face (a, b, c) at the given positions passes the fidelity test, or, where the faces it
    /// replaces already fail it, is no worse than the worst of them (`old_error`, their err):
    /// so an operation may repair a bad region without making fidelity worse anywhere.
    /// A new edge p-q that is not a feature edge but joins two feature vertices bridges over the
    /// surface where the corner-normal test cannot see it (each end offers the side normal facing
    /// the face). Its midpoint, lifted through the triangle (p, q, apex), must lie within
    /// |pq|/2 * tan(theta_dist / 4) of M_O: the gap of a circular arc whose end normals differ by
    /// theta_dist. Always true when p or q is a smooth vertex.
    bool bridge_ok(TriMesh::VertexHandle p, const Vec3& xp, TriMesh::VertexHandle q, const Vec3& xq,
                   TriMesh::VertexHandle apex) const;
    /// The gap test of bridge_ok for any edge.
    bool edge_near_surface(TriMesh::VertexHandle p, const Vec3& xp, TriMesh::VertexHandle q, const Vec3& xq,
                           TriMesh::VertexHandle apex) const;
    /// The face (a, b, c) at these positions has a positive dot product with the surface normal
    /// (the side facing it) at each corner.
    bool faces_surface(TriMesh::VertexHandle a, const Vec3& xa, TriMesh::VertexHandle b, const Vec3& xb,
                       TriMesh::VertexHandle c, const Vec3& xc) const;
    bool face_admissible(TriMesh::VertexHandle a, const Vec3& xa, TriMesh::VertexHandle b, const Vec3& xb,
                         TriMesh::VertexHandle c, const Vec3& xc, double old_error = 1.0) const;

    WorkMesh& work_;
    SurfaceMap& map_;
    FidelityThresholds fidelity_;
    double min_gain_rad_;
    double tiny_edge_ratio_;
    LocalOpStats stats_;
};


}  // namespace esr
