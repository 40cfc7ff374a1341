// esr/pipeline/relocation_lanes.h: relocation passes over the whole mesh (paper §3.1-3.2), the
// one way the stages move vertices: every smooth and curve vertex once, in slabs of the mesh that
// move in parallel, each with its own surface map.
#pragma once

#include "esr/pipeline/stage_context.h"

#include <vector>

namespace esr {

/// M's smooth and curve vertices split for parallel relocation into slabs across the longest
/// side of M's bounding box (equal counts, ranked along that axis, ties by index): `slabs[i]` are
/// the vertices of slab i that have no neighbour in another slab, `borders[k]` those of slab k
/// or k + 1 that have a neighbour across cut k (between the two), each in vertex order. A move
/// reads its star and writes only its centre, so the slabs can move at the same time without
/// touching each other, and then the borders: a border vertex's star lies in the two slabs of
/// its cut, and no vertex of one cut's border is a neighbour of another cut's. Where slabs are
/// so thin on M that this fails (a vertex with neighbours in two other slabs, or borders of two
/// cuts that touch), there are fewer slabs, the most up to `most_slabs` for which it holds (two
/// slabs always can): a rule of M alone.
struct RelocationSplit {
    std::vector<std::vector<TriMesh::VertexHandle>> slabs;
    std::vector<std::vector<TriMesh::VertexHandle>> borders;  // slabs.size() - 1 cuts
};
RelocationSplit split_for_relocation(const WorkMesh& work, std::size_t most_slabs);

/// Area: Eq. 3-4 with density; Angle: weighted angle-based (paper §3.1); Centroid: the area-weighted
/// centroid of the star (tangential relaxation, as in CGAL's isotropic remeshing).
enum class RelocationMode { Area, Angle, Centroid, BestAngle };

/// Moves every smooth and curve vertex once (Gauss-Seidel) to its area- or angle-based target.
/// Area targets use mu_i from Psi at the star's vertices (§3.3.3). The vertices are split into
/// slabs (split_for_relocation, at most one per surface map: ctx.map and ctx.lane_maps), each
/// slab's inner vertices moved with its own map in vertex order from a seed-chosen start, then
/// each cut's border with the map of the slab below it; slabs and borders are tasks run on
/// ctx.threads threads. The result depends on the seed and the maps, never on the number of
/// threads or their timing.
MoveStats relocation_pass(StageContext& ctx, RelocationMode mode, const MoveOptions& options);

/// Moves the given vertices once each, in order, on the calling thread with ctx.map (the
/// neighbourhood of a round of stage 1's operations).
MoveStats relocate_vertices(StageContext& ctx, const std::vector<TriMesh::VertexHandle>& vertices, RelocationMode mode,
                            const MoveOptions& options);

}  // namespace esr
