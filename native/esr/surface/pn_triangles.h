// esr/surface/pn_triangles.h: the smooth reconstruction of M_O, one cubic PN triangle per original face
// (paper §2.1, Vlachos et al. 2001), with straight creases and clamped bulges (docs/DESIGN.md#pn-surface).
#pragma once

#include "esr/surface/features.h"
#include "esr/core/mesh.h"
#include "esr/core/progress.h"
#include "esr/core/tuning.h"

#include <array>
#include <cstdint>
#include <vector>

namespace esr {

/// Barycentric coordinates in a face, weight i belonging to corner i (see face_corners).
using Bary = std::array<double, 3>;

/// The corners of original face f in canonical order: corner i is to_vertex(h_i) with
/// h_0 = halfedge_handle(f), h_{i+1} = next(h_i) (the order of OpenMesh's face-vertex circulator).
std::array<TriMesh::HalfedgeHandle, 3> face_corners(const TriMesh& mesh, TriMesh::FaceHandle f);

/// Clamps rounding negatives (>= -1e-9) to zero and renormalises to sum 1.
Bary clamp_bary(const Bary& b);

struct PnOptions {
    /// Edge curves may bulge off M_O by at most about this fraction of the bounding-box diagonal
    /// (the tangent offset w_ij is clamped). Where M_O is coarse (the helmet's faces span half
    /// the model) unclamped PN patches sit 4e-2 diagonals off the mesh that Metro measures
    /// against; on fine meshes the clamp never acts. Infinity gives Vlachos' PN triangles.
    double max_bulge_over_diagonal = Tuning{}.pn_max_bulge_over_diagonal;
    /// The largest tilt of a corner normal against an edge that the edge curve follows.
    double max_tilt_rad = radians(Tuning{}.pn_max_tilt_deg);
    /// Edges whose faces' normals differ by more than this stay straight.
    double straight_edge_angle_rad = radians(Tuning{}.pn_straight_edge_deg);
};

class PnSurface {
public:
    /// Builds the patches from the corner (sector) normals of `features`. Feature and boundary
    /// edges get straight control points, so both faces of a crease meet on the original edge
    /// (no PN crack) and a point on a feature edge is the same for either face.
    /// `original` and `features` must outlive the surface: a patch is evaluated from its face's
    /// corners and corner normals and the six stored tangent offsets, the rest of its control
    /// points are not stored (docs/DESIGN.md#pn-surface). `progress`, when given, is polled for
    /// cancellation as it goes.
    PnSurface(const TriMesh& original, const Features& features, const PnOptions& options = {},
              Progress* progress = nullptr);

    Vec3 point(TriMesh::FaceHandle f, const Bary& b) const;
    /// Unit normal of the quadratic normal patch; the flat face normal when it degenerates.
    Vec3 normal(TriMesh::FaceHandle f, const Bary& b) const;

private:
    // Face f's corner points P and corner normals N in canonical order.
    struct Corners {
        Vec3 P[3], N[3];
    };
    Corners corners(TriMesh::FaceHandle f) const;

    const TriMesh& mesh_;
    const std::vector<Vec3>& corner_normal_;  // Features::corner_normal, per original halfedge
    // Per face, the clamped tangent offset w of its six edge control points in the order
    // b210 b120 b021 b012 b102 b201, and which of the six lie on a straight edge (bit k).
    std::vector<std::array<double, 6>> offset_;
    std::vector<std::uint8_t> straight_;
};

}  // namespace esr
