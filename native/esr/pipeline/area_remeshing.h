// esr/pipeline/area_remeshing.h: stage 2 (paper §3.3, ALGORITHM.md §12), area equalization alternated
// with Delaunay flips, and stage 4 (§3.1, §15), angle-based smoothing; both are passes of
// relocations in the star maps of §3.1, lifted back onto M_O.
#pragma once

#include "esr/pipeline/stage_context.h"

#include <cstddef>
#include <vector>

namespace esr {

/// Area: Eq. 3-4 with density; Angle: weighted angle-based (§3.1); Centroid: the area-weighted
/// centroid of the star (tangential relaxation, as in CGAL's isotropic remeshing).
enum class RelocationMode { Area, Angle, Centroid, BestAngle };

/// Moves every smooth and curve vertex once (Gauss-Seidel) to its area- or angle-based target.
/// Area targets use mu_i from Psi at the star's vertices (§10.5). The vertices are split into
/// slabs (split_for_relocation) whose inner vertices move in parallel, one lane per surface map
/// (ctx.map and ctx.lane_maps), each lane in vertex order from a seed-chosen start; the border
/// between the slabs moves last. The result depends on the seed and the number of lanes, not
/// on the number of cores.
MoveStats relocation_pass(StageContext& ctx, RelocationMode mode, const MoveOptions& options);

/// Flips every non-feature edge whose flip raises the smallest of its six angles (§11.3), until
/// none does; bounded by 20 x the edge count. With `keep_regularity`, flips that raise the
/// valence energy R (§5) are made only to repair a triangle whose smallest angle is below
/// `repair_angle_rad`, so the pass does not undo the regularization.
/// Returns the number of flips.
std::size_t delaunay_flip_pass(StageContext& ctx, bool keep_regularity = false, double repair_angle_rad = 0.0);

/// Area-based relocation of the given vertices only (the neighbourhood of a round of splits or
/// collapses in stage 1), then a flip pass.
void local_area_step(StageContext& ctx, const std::vector<TriMesh::VertexHandle>& vertices, int area_iterations);

/// n_step alternations of n_area area passes and a flip pass.
void area_based_remeshing(StageContext& ctx, int steps, int area_iterations, Stage stage);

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

/// m_step passes, angle-based and centroid in turn (angle first), each followed by a Delaunay
/// pass that keeps the regularity. Angle-based passes alone left the mean min angle 0.5-1 deg
/// below CGAL's; every pass a centroid one raised it by 0.3-0.6 deg but the irregular share of
/// triceratops and cow by 0.5 and 0.25 points; taking turns kept the irregular share and gained
/// 0.2-0.6 deg (10 models, 2-3 seeds each).
/// `monotone`: a move may not lower its star's smallest angle (ALGORITHM.md §15). Stage 4 runs
/// without it: on cow, helmet, triceratops and horse (3 seeds each) the mean min angle rose by
/// 0.5-0.7 deg and the min angle did not fall; only the passes after the sliver repair use it,
/// so that they cannot undo a repair.
void angle_based_smoothing(StageContext& ctx, int passes, bool monotone, double repair_angle_rad);

}  // namespace esr
