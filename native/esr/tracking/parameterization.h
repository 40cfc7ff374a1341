// esr/tracking/parameterization.h: the overlapping local parameterization of paper §4.1-4.2
// (docs/DESIGN.md#tracking): a patch of original faces that is a topological disk, flattened
// with its boundary on the unit circle and Floater's mean-value coordinates inside, and point
// location by walking in it (paper §3.2).
#pragma once

#include "esr/core/mesh.h"
#include "esr/core/tuning.h"
#include "esr/surface/pn_triangles.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace esr {

/// An immutable flattened disk of original faces. Local faces keep the canonical corner order
/// of face_corners(), so a barycentric triple means the same in the patch and on M_O.
struct Patch {
    std::vector<TriMesh::FaceHandle> faces;       // local face -> original face
    std::vector<std::array<int, 3>> corners;      // local face -> local vertex of corner i
    std::vector<std::array<int, 3>> adjacent;     // local face across the edge opposite corner i, or -1
    std::vector<TriMesh::VertexHandle> vertices;  // local vertex -> original vertex
    std::vector<Eigen::Vector2d> uv;              // local vertex -> position in the unit disk
    bool used_tutte_fallback = false;             // mean-value weights folded; uniform weights used

    std::size_t memory_bytes() const;
    Eigen::Vector2d uv_of(int local_face, const Bary& b) const
    {
        const auto& c = corners[local_face];
        return b[0] * uv[c[0]] + b[1] * uv[c[1]] + b[2] * uv[c[2]];
    }
};

enum class PatchFailure : std::uint8_t {
    None,
    TooLarge,        // more than max_faces before all three faces were joined
    Unreachable,     // a BFS ran out of faces (other component, or blocked by the disk rule)
    NotADisk,        // internal: the boundary is not one loop (never expected)
    Flattening,      // both mean-value and Tutte embeddings folded or the solve failed
};
const char* to_string(PatchFailure failure);

struct PatchOptions {
    std::size_t max_faces = Tuning{}.patch_max_faces;  // P_max
};

/// Builds patches; keeps scratch arrays sized to M_O so each build costs only its own size.
class PatchBuilder {
public:
    explicit PatchBuilder(const TriMesh& original, PatchOptions options = {});

    /// A disk containing f1, f2, f3 (not necessarily distinct), trimmed and flattened.
    /// On failure returns false and sets `failure`; `out` is then unspecified.
    bool build(TriMesh::FaceHandle f1, TriMesh::FaceHandle f2, TriMesh::FaceHandle f3, Patch& out,
               PatchFailure& failure);

private:
    bool grow(const std::array<TriMesh::FaceHandle, 3>& seeds, PatchFailure& failure);
    bool can_add(TriMesh::FaceHandle g) const;
    void add(TriMesh::FaceHandle g);
    void remove(TriMesh::FaceHandle g);
    void trim_ears(const std::array<TriMesh::FaceHandle, 3>& keep);
    bool flatten(Patch& out, PatchFailure& failure);
    // the steps of flatten (paper §4.2)
    enum class Weights { MeanValue, Tutte };
    int number_locally(Patch& out, TriMesh::HalfedgeHandle& boundary_start);  // boundary halfedges
    bool trace_boundary(const Patch& out, TriMesh::HalfedgeHandle boundary_start, int boundary_halfedges);
    void place_boundary(Patch& out);
    bool weight_rows(const Patch& out, Weights weights, Eigen::MatrixXd& rhs);
    bool place_interior(Patch& out, Weights weights);
    void reset();

    const TriMesh& original_;
    PatchOptions options_;
    std::vector<int> local_face_;     // original face -> index in members_, or -1
    std::vector<int> vertex_uses_;    // original vertex -> number of patch faces using it
    std::vector<int> local_vertex_;   // original vertex -> local vertex while flattening, or -1
    std::vector<std::uint32_t> seen_; // original face -> BFS stamp
    std::vector<std::uint32_t> deferred_;  // original face -> BFS stamp when refused by can_add
    std::uint32_t stamp_ = 0;
    std::vector<TriMesh::FaceHandle> members_;  // faces of D (removed ones are invalid handles)
    std::vector<TriMesh::VertexHandle> touched_vertices_;
    // scratch of grow() and flatten(), kept so that a build allocates only its Patch
    std::vector<TriMesh::FaceHandle> ring_, next_ring_, retry_, ears_;
    std::vector<TriMesh::HalfedgeHandle> loop_;
    std::vector<char> on_boundary_;
    std::vector<int> interior_index_;
    int n_interior_ = 0;
    std::vector<TriMesh::HalfedgeHandle> spokes_;  // one vertex's outgoing halfedges
    std::vector<double> half_tan_;                 // tan(alpha / 2) in the face of each
    std::vector<Eigen::Triplet<double>> entries_;
    Eigen::VectorXi column_sizes_;                 // entries per column of the patch matrix
};

/// Where a point of the patch plane lies: a local face and barycentric coordinates in it.
struct PatchLocation {
    int local_face = -1;
    Bary bary{0.0, 0.0, 0.0};
    int faces_visited = 0;
    bool outside = false;  // q was outside the patch; projected onto its boundary
};

/// Remembering stochastic walk (Devillers, Pion & Teillaud) from `start`; falls back to testing
/// every face after 4 |F| steps, so it always terminates. `random_state` is advanced.
PatchLocation locate_in_patch(const Patch& patch, const Eigen::Vector2d& q, int start,
                              std::uint64_t& random_state);

/// Twice the signed area of the 2-D triangle (a, b, c); positive when counter-clockwise.
inline double orient2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c)
{
    return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

}  // namespace esr
