// esr/pipeline/angle_smoothing.h: stage 4 (paper §3.1, §3.4), angle-based smoothing: relocation
// passes that polish the triangles' angles without changing the connectivity, each followed by a
// Delaunay pass that keeps the regularity (docs/DESIGN.md#angle-smoothing).
#pragma once

#include "esr/pipeline/delaunay_flips.h"
#include "esr/pipeline/relocation_lanes.h"
#include "esr/pipeline/stage_context.h"

namespace esr {

/// Whether a smoothing move may lower the smallest angle of its star.
enum class StarAngles { MayFall, NeverFall };

/// `passes` (m_step) relocation passes, angle-based and centroid in turn, angle first
/// (docs/DESIGN.md#centroid-passes), each followed by a Delaunay pass that keeps the regularity.
/// Stage 4 runs with StarAngles::MayFall; only the passes after the final repair's sliver
/// removal use NeverFall, so that they cannot undo a repair. A move refused for fidelity gets a
/// second try within Tuning::smoothing_gap_fraction (docs/DESIGN.md#frozen-stars).
void angle_based_smoothing(StageContext& ctx, int passes, StarAngles star_angles, KeepRegularity flips);

}  // namespace esr
