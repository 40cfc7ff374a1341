// esr/pipeline/final_repair.h: what we do after the paper's four stages: the slivers that
// smoothing and flips left are removed or moved, and every vertex goes to the best of a few
// nearby points by its star's angles, without undoing the regularization
// (docs/DESIGN.md#final-repair).
#pragma once

#include "esr/pipeline/stage_context.h"
#include "esr/pipeline/vertex_count.h"

#include <cstddef>
#include <cstdint>

namespace esr {

/// The whole repair, in order: valence-3 vertices and slivers removed, the vertex count brought
/// back to `target` if that took it out of tolerance (restore_vertex_count, counted in `stats`),
/// then two monotone smoothing passes (or a flip pass when there was nothing to remove or
/// restore), the best-angle passes, then the sliver moves, strict and then with a worsening
/// tolerance. Collects M's garbage when it removed vertices.
void final_repair(StageContext& ctx, std::int64_t target, VertexCountStats& stats);

/// Collapses every smooth interior vertex of valence 3 into one of its neighbours (repair mode):
/// its three faces always hold a small angle, and R drops. Returns the number removed.
std::size_t remove_valence_three(StageContext& ctx);

/// Removes slivers: every triangle whose smallest angle is below `max_angle_rad` gets its
/// longest edge flipped or, failing that, its shortest edge collapsed (both in repair mode:
/// no face may get a worse fidelity error). Returns the number of operations.
std::size_t remove_slivers(StageContext& ctx, double max_angle_rad);

/// Moves the vertices of faces whose smallest angle is below `max_angle_rad` to a place among
/// their smoothing targets and short steps in 12 directions (2 along a curve) that raises the
/// smallest angle in the star map, the best first that is accepted, if the 3-D star's smallest
/// angle does not fall (at most `rounds` rounds). Where a star already fails the fidelity test
/// its faces may end up `worsening_tolerance` x worse than its worst
/// (MoveOptions::no_worse_tolerance). Returns the number of moves.
std::size_t improve_slivers(StageContext& ctx, double max_angle_rad, int rounds, double worsening_tolerance);

}  // namespace esr
