// esr/pipeline/relocation_lanes.h: relocation passes over the whole mesh (paper §3.1-3.2), the
// one way the stages move vertices: every smooth and curve vertex once, in relocation lanes that
// run in parallel, each with its own surface map.
#pragma once

#include "esr/pipeline/stage_context.h"

#include <vector>

namespace esr {

/// M's smooth and curve vertices split for parallel relocation: `lanes[i]` are the vertices of
/// slab i of M (cut across the longest side of its bounding box, equal counts) that have no
/// neighbour in another slab, in vertex order; `border` are the others, in vertex order. A move
/// reads its star and writes only its centre, so the lanes can be moved at the same time
/// without touching each other, and the border after them.
struct RelocationSplit {
    std::vector<std::vector<TriMesh::VertexHandle>> lanes;
    std::vector<TriMesh::VertexHandle> border;
};
RelocationSplit split_for_relocation(const WorkMesh& work, std::size_t n_lanes);

/// Area: Eq. 3-4 with density; Angle: weighted angle-based (paper §3.1); Centroid: the area-weighted
/// centroid of the star (tangential relaxation, as in CGAL's isotropic remeshing).
enum class RelocationMode { Area, Angle, Centroid, BestAngle };

/// Moves every smooth and curve vertex once (Gauss-Seidel) to its area- or angle-based target.
/// Area targets use mu_i from Psi at the star's vertices (§3.3.3). The vertices are split into
/// slabs (split_for_relocation) whose inner vertices move in parallel, one lane per surface map
/// (ctx.map and ctx.lane_maps), each lane in vertex order from a seed-chosen start; the border
/// between the slabs moves last. The result depends on the seed and the number of lanes, not
/// on the number of cores.
MoveStats relocation_pass(StageContext& ctx, RelocationMode mode, const MoveOptions& options);

/// Moves the given vertices once each, in order, on the calling thread with ctx.map (the
/// neighbourhood of a round of stage 1's operations, the border between the lanes).
MoveStats relocate_vertices(StageContext& ctx, const std::vector<TriMesh::VertexHandle>& vertices, RelocationMode mode,
                            const MoveOptions& options);

}  // namespace esr
