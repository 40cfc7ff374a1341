// esr/pipeline/count_tolerance.h: keeping the result's vertex count promise (result_check.h).
// The result has the target count to within Tuning::vertex_count_tolerance, or the run refuses
// the target at the start with the reason (check_target_reachable); the repairs after the
// regularization, which collapse needles and valence-3 vertices, are followed by
// restore_vertex_count when they lose more (docs/DESIGN.md#uneven-sampling).
#pragma once

#include "esr/pipeline/vertex_count.h"
#include "esr/surface/features.h"

#include <cstddef>
#include <cstdint>

namespace esr {

/// The fewest vertices a remesh of `original` can have: every connected component keeps its
/// topology (a closed one at least a tetrahedron's 4 vertices, more for a higher genus, an open
/// one 3 for each boundary loop) and its corners, which are never removed.
std::int64_t fewest_vertices(const TriMesh& original, const Features& features);

/// Throws InvalidInputError naming the reason when `target` is below fewest_vertices.
void check_target_reachable(const TriMesh& original, const Features& features, std::int64_t target);

/// When |V| is off `target` by more than vertex_count_tolerance: rounds of count_round (splits
/// of the longest edges, or collapses of the shortest, for the size field) until |V| = target,
/// at most Tuning::restore_rounds, each operation followed by the flips around it that lower
/// the valence energy R (paper §5), at most Tuning::restore_flip_sweeps sweeps. Returns the
/// number of operations (0 when the count was within tolerance).
std::size_t restore_vertex_count(StageContext& ctx, const SizeField& size, std::int64_t target,
                                 VertexCountStats& stats);

}  // namespace esr
