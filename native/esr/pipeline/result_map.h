// esr/pipeline/result_map.h: where the result lies on the input (docs/DESIGN.md#result-map). Every
// vertex of M knows its exact point of M_O (paper §3.2); this turns those points, and one point
// inside each face, into input triangles and barycentric coordinates, so a caller can carry
// whatever the input carries (UV maps, weights, materials) to the result without projecting.
#pragma once

#include "esr/core/mesh.h"
#include "esr/surface/pn_triangles.h"
#include "esr/tracking/surface_map.h"
#include "esr/tracking/work_mesh.h"

#include <array>
#include <vector>

namespace esr {

/// The result's map onto the original mesh M_O. Face indices are M_O's faces, which for a mesh
/// from build_mesh are the rows of the triangle soup it was built from; barycentric
/// coordinates are in the face's canonical corner order (face_corners), which for such a mesh
/// is the row's own order. Each set of barycentrics sums to 1 with entries >= 0.
struct ResultMap {
    /// Per result vertex: the original face of its tracked point (the point M's vertex was
    /// lifted to, paper §3.2, not a projection of its 3-D position) and its barycentrics there.
    std::vector<int> vertex_face;
    std::vector<Bary> vertex_bary;
    /// Per result face f and corner k (the k-th vertex of f): an original face on f's side of
    /// every constraint curve that contains the corner's tracked point, and the point's
    /// barycentrics there. Without constraint curves the vertex's own face and barycentrics.
    std::vector<std::array<int, 3>> corner_face;
    std::vector<std::array<Bary, 3>> corner_bary;
    /// Per result face: the original face its interior lies on (the lift of its centroid; on a
    /// constraint island when the lift left it).
    std::vector<int> face_source;
};

/// The map of M's live vertices and faces, in the order extract() writes them (live elements in
/// index order). Lifts each face's centroid through `map` (counted in its statistics). The
/// islands are those of map.features() (Features::face_island).
ResultMap map_result(const WorkMesh& work, SurfaceMap& map);

}  // namespace esr
