// esr/pipeline/angle_smoothing.h: stage 4 (paper §3.1, §3.4, ALGORITHM.md §15), angle-based
// smoothing: relocation passes that polish the triangles' angles without changing the
// connectivity, each followed by a Delaunay pass that keeps the regularity.
#pragma once

#include "esr/pipeline/delaunay_flips.h"
#include "esr/pipeline/relocation_lanes.h"
#include "esr/pipeline/stage_context.h"

namespace esr {

/// Whether a smoothing move may lower the smallest angle of its star.
enum class StarAngles { MayFall, NeverFall };

/// pass that keeps the regularity. Angle-based passes alone left the mean min angle 0.5-1 deg
/// below CGAL's; every pass a centroid one raised it by 0.3-0.6 deg but the irregular share of
/// triceratops and cow by 0.5 and 0.25 points; taking turns kept the irregular share and gained
/// 0.2-0.6 deg (10 models, 2-3 seeds each).
/// StarAngles::NeverFall: a move may not lower its star's smallest angle (ALGORITHM.md §15). Stage 4 runs
/// without it: on cow, helmet, triceratops and horse (3 seeds each) the mean min angle rose by
/// 0.5-0.7 deg and the min angle did not fall; only the passes after the sliver repair use it,
/// so that they cannot undo a repair.
void angle_based_smoothing(StageContext& ctx, int passes, StarAngles star_angles, KeepRegularity flips);

}  // namespace esr
