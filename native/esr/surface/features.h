// esr/surface/features.h: feature edges, vertex classes, feature curves and per-corner (sector)
// normals of the original mesh M_O (paper §2, docs/DESIGN.md#features).
#pragma once

#include "esr/core/angles.h"
#include "esr/core/mesh.h"
#include "esr/core/options.h"
#include "esr/core/progress.h"
#include "esr/core/tuning.h"

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace esr {

/// How a vertex may move.
enum class VertexType : std::uint8_t {
    Smooth,  // no feature edge: moves in 2-D on the surface
    Curve,   // exactly two feature edges: slides along its curve
    Corner,  // one, or three or more feature edges, or a sharp turn: never moves
};

/// A maximal chain of feature edges between corners, or a closed loop without corners.
struct FeatureCurve {
    /// Original halfedges in walking order; halfedges[j] runs from point j to point j+1.
    std::vector<TriMesh::HalfedgeHandle> halfedges;
    /// arc_length[j] = length of the chain up to point j (size halfedges.size() + 1).
    std::vector<double> arc_length;
    bool closed = false;

    double length() const { return arc_length.back(); }
};

struct Features {
    std::vector<char> is_feature_edge;     // per original edge; boundary edges are features
    /// Per original edge: a feature edge with geometric meaning (a crease, a marked or a
    /// boundary edge). These bound the normal sectors and keep PN edges straight; a constraint
    /// edge that is nothing else is a feature edge (M keeps edges along it, its vertices are
    /// curve vertices and corners) but no crease (docs/DESIGN.md#constraint-curves).
    std::vector<char> is_crease_edge;
    /// Per original edge: given by the caller as a constraint edge (a UV seam, a material
    /// border). Islands of faces between them are what the result's faces may not span.
    std::vector<char> is_constraint_edge;
    /// Per original face: its island (face_islands of the constraint edges), the region no
    /// result face may leave; empty when there are no constraint edges.
    std::vector<int> face_island;
    std::vector<VertexType> vertex_type;   // per original vertex
    std::vector<int> curve_of_edge;        // per original edge: index into curves, or -1
    std::vector<FeatureCurve> curves;
    /// Unit normal of each face corner, one per halfedge h: the corner of face(h) at
    /// to_vertex(h). Angle-weighted over the sector of faces around the vertex that is bounded
    /// by feature edges ("as if the mesh was cut along the feature edges", paper §2).
    std::vector<Vec3> corner_normal;
    std::size_t feature_edge_count = 0;
    std::size_t corner_count = 0;
    std::size_t curve_vertex_count = 0;

    bool is_feature(TriMesh::EdgeHandle e) const { return is_feature_edge[e.idx()] != 0; }
    bool is_crease(TriMesh::EdgeHandle e) const { return is_crease_edge[e.idx()] != 0; }
    /// Island of original face f (0 for all without constraint edges).
    int island(int f) const { return face_island.empty() ? 0 : face_island[f]; }
    bool same_island(TriMesh::FaceHandle a, TriMesh::FaceHandle b) const { return island(a.idx()) == island(b.idx()); }
    VertexType type(TriMesh::VertexHandle v) const { return vertex_type[v.idx()]; }
};

/// The defaults are RemeshOptions' and Tuning's; remesh() sets every field (feature_options).
struct FeatureOptions {
    // theta_feat: crease if normals differ more; theta_corner: a curve turning more => corner
    double feature_angle_rad = RemeshOptions{}.feature_angle_rad;
    double corner_angle_rad = RemeshOptions{}.corner_angle_rad;
    /// Detected creases that end in the open after at most this many edges are dropped: on
    /// scanned and sculpted meshes they are folds of single slivers, not creases.
    int max_noise_chain_edges = Tuning{}.noise_chain_edges;
    /// Detected creases that touch no other crease (open at both ends, or closed loops) and are
    /// shorter than this length are dropped: shorter than about two result edges, a crease is
    /// kept only as fixed corners with caps between them (remesh() sets it). 0 keeps them.
    double min_isolated_crease_length = 0.0;
    /// Two detected creases that meet in one face at less than this angle form a wedge no
    /// remesh keeping both can widen: the one of lower dihedral angle is dropped (marked and
    /// boundary edges never are). 0 keeps every wedge.
    double min_wedge_angle_rad = radians(Tuning{}.wedge_angle_deg);
    /// An interior vertex without creases whose angle deficit (2 pi minus its face angles)
    /// exceeds this is a corner: the tip of a cone (the cow's horns and tail, the feline's
    /// claws), where the largest distances to the input were when no vertex stayed on it
    /// (docs/DESIGN.md#cone-tips). A smooth tip sampled finely has no such vertex. 0: none.
    double cone_deficit_rad = radians(Tuning{}.cone_deficit_deg);
    /// Cone tips closer than this to another corner (the sharper tip kept) stay smooth (remesh()
    /// sets it from the target edge length). 0 keeps every tip.
    double min_cone_tip_spacing = 0.0;
    /// A vertex inside a constraint curve (both its feature edges constraint edges and no
    /// creases) turns by the angle between the chords to the points this far along the curve
    /// either way, and is a corner when that exceeds the corner angle and no vertex within this
    /// arc length turns more (docs/DESIGN.md#constraint-curves). 0: by its own two edges, as a
    /// crease vertex. remesh() sets it from the target edge length.
    double constraint_turn_span = 0.0;
    /// When false, a boundary vertex is a corner only where the boundary meets a crease or
    /// has a single face: the turning-angle rule is not applied along boundaries.
    bool boundary_corners = true;
};

/// Finds the features of `original`: edges whose face normals differ by more than the feature
/// angle (less short dangling chains and short isolated creases), every edge in `marked_edges`
/// (pairs of vertex indices, e.g. Blender's sharp edges), and every boundary edge; these are
/// its creases. Every edge in `constraint_edges` (pairs of vertex indices, e.g. UV seams) is a
/// feature edge too, never dropped, but no crease unless it is one anyway. Throws
/// InvalidInputError when a marked or constraint pair is not an edge. `progress`, when given,
/// is polled for cancellation as it goes.
Features detect_features(const TriMesh& original, const FeatureOptions& options,
                         const std::vector<std::pair<int, int>>& marked_edges = {}, Progress* progress = nullptr,
                         const std::vector<std::pair<int, int>>& constraint_edges = {});

/// Connected regions of the faces of `mesh` across edges that are not constraint edges, one id
/// per face: the islands (UV islands, materials) no result face may span. `is_constraint_edge`:
/// one entry per edge, or empty for none (one island per connected component).
std::vector<int> face_islands(const TriMesh& mesh, const std::vector<char>& is_constraint_edge);

/// Unit normal of a face from its corners (zero vector for a degenerate face).
Vec3 face_normal(const TriMesh& mesh, TriMesh::FaceHandle f);

/// The interior angle of face(h) at to_vertex(h), in radians.
double corner_angle(const TriMesh& mesh, TriMesh::HalfedgeHandle h);
/// Sum of the face angles at v.
double angle_sum(const TriMesh& mesh, TriMesh::VertexHandle v);
/// 2 pi minus the sum of v's face angles: the discrete Gaussian curvature at an interior v.
double angle_deficit(const TriMesh& mesh, TriMesh::VertexHandle v);

}  // namespace esr
