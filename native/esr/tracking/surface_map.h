// esr/tracking/surface_map.h: exact tracking of M's vertices on M_O (paper §3.2, docs/DESIGN.md#tracking):
// lifts points of M back onto the original surface through the patch pool, evaluates positions
// and normals on the PN surface, and walks feature curves by arc length.
#pragma once

#include "esr/core/stats_fields.h"
#include "esr/surface/features.h"
#include "esr/tracking/patch_pool.h"
#include "esr/surface/pn_triangles.h"
#include "esr/tracking/work_mesh.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace esr {

struct TrackingStats {
    std::size_t lifts = 0;              // lift() calls
    std::size_t same_face_lifts = 0;    // all three corners on one original face: affine, no patch
    std::size_t patch_lifts = 0;        // through a patch and a walk
    std::size_t walk_faces_visited = 0; // over all walks
    std::size_t walks_outside = 0;      // the point fell outside its patch by rounding (projected)
    std::size_t patch_failures = 0;     // no patch could be built: the lift failed
    TrackingStats& operator+=(const TrackingStats& o)
    {
        combine(*this, o);
        return *this;
    }

    template <class Visit>
    static void for_each_field(Visit&& visit)
    {
        using S = TrackingStats;
        visit("lifts", &S::lifts);
        visit("same_face_lifts", &S::same_face_lifts);
        visit("patch_lifts", &S::patch_lifts);
        visit("walk_faces_visited", &S::walk_faces_visited);
        visit("walks_outside", &S::walks_outside);
        visit("patch_failures", &S::patch_failures);
    }
};

class SurfaceMap {
public:
    /// `patch_lifetime`: T of paper §4.4 in look-ups (tau x the result's face count).
    SurfaceMap(const TriMesh& original, const Features& features, const PnSurface& pn,
               std::size_t patch_lifetime, std::uint64_t random_seed, PatchOptions patch_options = {});

    const TriMesh& original() const { return original_; }
    const Features& features() const { return features_; }

    Vec3 position(const SurfacePoint& p) const { return pn_.point(p.face, p.bary); }
    Vec3 normal(const SurfacePoint& p) const { return pn_.normal(p.face, p.bary); }

    /// The point of M_O that corresponds to sum_m b[m] * u[m] for three vertices of M that
    /// form a triangle of M (paper §3.2): an affine combination when they share an original
    /// face, else through a patch containing their faces, located by a walk from the face of
    /// u[start]. nullopt when no patch can be built (counted).
    std::optional<SurfacePoint> lift(const WorkMesh& work, const std::array<TriMesh::VertexHandle, 3>& u,
                                     const Bary& b, int start = 0);

    /// The point at arc length s of feature curve `curve` (wrapped for closed curves, clamped
    /// for open ones): on the straight original edge, on a face of that edge.
    SurfacePoint point_on_curve(int curve, double s) const;
    /// s taken into [0, length) on a closed curve, clamped to [0, length] on an open one.
    double wrap_arc(int curve, double s) const;

    /// Arc-length offset from work vertex v (on `curve`) to its neighbour u along the curve:
    /// u's arc length minus v's, taking the shorter way round a closed curve; for a corner the
    /// curve end that is u's original vertex.
    double arc_offset(const WorkMesh& work, TriMesh::VertexHandle v, TriMesh::VertexHandle u) const;

    /// The surface normal at work vertex v as seen from a face of M with unit normal
    /// `face_normal`: for curve and corner vertices the side (sector) normal closest to it.
    Vec3 normal_facing(const WorkMesh& work, TriMesh::VertexHandle v, const Vec3& face_normal) const;
    /// The same for a vertex that is not in M yet (a split's new vertex).
    Vec3 normal_facing(VertexType type, const SurfacePoint& p, int curve, double arc, int origin,
                       const Vec3& face_normal) const;
    /// The normals normal_facing(work, v, .) chooses from, appended to `out`: v's surface normal
    /// for a smooth vertex, one per side (sector) for curve and corner vertices. They depend on v
    /// alone, so a caller that evaluates many faces around v gathers them once.
    void append_side_normals(const WorkMesh& work, TriMesh::VertexHandle v, std::vector<Vec3>& out) const;
    /// Of normals [first, last) (non-empty), the first closest to `face_normal`: the choice of
    /// normal_facing.
    static Vec3 closest_normal(const Vec3* first, const Vec3* last, const Vec3& face_normal);

    /// Arc length of vertex v on `curve`: its own for a curve vertex; for a corner the end of
    /// the curve it stands on, the one nearer `near_arc` when it stands on both.
    double arc_on_curve(const WorkMesh& work, TriMesh::VertexHandle v, int curve, double near_arc) const;
    /// The largest distance from the segment (xa, xb) of the original curve's vertices strictly
    /// between arc lengths sa and sb; on a closed curve these may lie outside [0, length), e.g.
    /// s - 0.1 and s + 0.2 for the way through s across the curve's start.
    double curve_chord_gap(int curve, double sa, double sb, const Vec3& xa, const Vec3& xb) const;
    /// The arc length halfway between a and b along `curve` (the shorter way on a closed curve).
    double arc_midpoint(const WorkMesh& work, TriMesh::VertexHandle a, TriMesh::VertexHandle b, int curve) const;

    /// Recomputes a vertex's 3-D position from its surface point.
    void place(WorkMesh& work, TriMesh::VertexHandle v) const { work.mesh.point(v) = position(work.surface(v)); }
    /// Puts v at p on M_O: surface point, cached normal and 3-D position.
    void set_surface(WorkMesh& work, TriMesh::VertexHandle v, const SurfacePoint& p) const
    {
        work.set_surface(v, p, normal(p));
        work.mesh.point(v) = position(p);
    }

    /// Twice-area below which a face counts as degenerate (relative to M_O's size).
    double min_twice_area() const { return min_twice_area_; }
    double bbox_diagonal() const { return bbox_diagonal_; }

    const TrackingStats& stats() const { return stats_; }
    const PatchPoolStats& pool_stats() const { return pool_.stats(); }
    const PatchPool& pool() const { return pool_; }

private:
    /// An arc-length difference taken the shorter way round a closed curve.
    double shorter_way(int curve, double d) const;
    void side_normals(VertexType type, const SurfacePoint& p, int curve, double arc, int origin,
                      std::vector<Vec3>& out) const;
    Bary bary_on_edge(TriMesh::FaceHandle f, TriMesh::VertexHandle a, double wa, TriMesh::VertexHandle b,
                      double wb) const;

    const TriMesh& original_;
    const Features& features_;
    const PnSurface& pn_;
    PatchPool pool_;
    std::uint64_t random_state_;
    double bbox_diagonal_ = 0.0;
    double min_twice_area_ = 0.0;
    TrackingStats stats_;
};

}  // namespace esr
