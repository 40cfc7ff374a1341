// esr/surface/features.h: feature edges, vertex classes, feature curves and per-corner (sector)
// normals of the original mesh M_O (paper §2, ALGORITHM.md §2.2-2.5).
#pragma once

#include "esr/core/mesh.h"
#include "esr/core/options.h"
#include "esr/core/progress.h"

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace esr {

/// How a vertex may move (ALGORITHM.md §2.4).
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
    VertexType type(TriMesh::VertexHandle v) const { return vertex_type[v.idx()]; }
};

struct FeatureOptions {
    // theta_feat: crease if normals differ more; theta_corner: a curve turning more => corner
    double feature_angle_rad = RemeshOptions{}.feature_angle_rad;
    double corner_angle_rad = RemeshOptions{}.corner_angle_rad;
    /// Detected creases that end in the open after at most this many edges are dropped: on
    /// scanned and sculpted meshes they are folds of single slivers, not creases.
    int max_noise_chain_edges = 4;
    /// Detected creases that touch no other crease (open at both ends, or closed loops) and are
    /// shorter than this length are dropped: shorter than about two result edges, a crease is
    /// kept only as fixed corners with caps between them (remesh() sets it). 0 keeps them.
    double min_isolated_crease_length = 0.0;
    /// Two detected creases that meet in one face at less than this angle form a wedge no
    /// remesh keeping both can widen: the one of lower dihedral angle is dropped (marked and
    /// boundary edges never are). 0 keeps every wedge.
    double min_wedge_angle_rad = 0.2617993877991494;  // 15 deg
    /// An interior vertex without creases whose angle deficit (2 pi minus its face angles)
    /// exceeds this is a corner: the tip of a cone (the cow's horns and tail, the feline's
    /// claws), where the largest distances to the input were when no vertex stayed on it.
    /// 90 deg, seeds 1-16: the cow's Hausdorff error 6.2 -> 5.5e-3, the feline's 3.4 -> 3.1
    /// (60, 75 and 120 deg measured less well, README). A smooth tip sampled finely has no such
    /// vertex. 0: none.
    double cone_deficit_rad = 1.5707963267948966;
    /// Cone tips closer than this to another corner (the sharper tip kept) stay smooth (remesh()
    /// sets it from the target edge length). 0 keeps every tip.
    double min_cone_tip_spacing = 0.0;
    /// When false, a boundary vertex is a corner only where the boundary meets a crease or
    /// has a single face: the turning-angle rule is not applied along boundaries.
    bool boundary_corners = true;
};

/// Finds the features of `original`: edges whose face normals differ by more than the feature
/// angle (less short dangling chains and short isolated creases), every edge in `marked_edges`
/// (pairs of vertex indices, e.g. Blender's sharp edges), and every boundary edge. Throws
/// InvalidInputError when a marked pair is not an edge. `progress`, when given, is polled for
/// cancellation as it goes.
Features detect_features(const TriMesh& original, const FeatureOptions& options,
                         const std::vector<std::pair<int, int>>& marked_edges = {}, Progress* progress = nullptr);

/// Unit normal of a face from its corners (zero vector for a degenerate face).
Vec3 face_normal(const TriMesh& mesh, TriMesh::FaceHandle f);

/// The interior angle of face(h) at to_vertex(h), in radians.
double corner_angle(const TriMesh& mesh, TriMesh::HalfedgeHandle h);
/// Sum of the face angles at v.
double angle_sum(const TriMesh& mesh, TriMesh::VertexHandle v);
/// 2 pi minus the sum of v's face angles: the discrete Gaussian curvature at an interior v.
double angle_deficit(const TriMesh& mesh, TriMesh::VertexHandle v);

}  // namespace esr
