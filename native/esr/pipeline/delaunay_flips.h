// esr/pipeline/delaunay_flips.h: the angle-improving ("Delaunay") edge flips of paper §3, run
// until none is left, after every relocation pass of stages 2 and 4 and after stage 1's rounds.
#pragma once

#include "esr/pipeline/stage_context.h"

#include <cstddef>

namespace esr {

/// Flips every non-feature edge whose flip raises the smallest of its six angles by more than
/// Tuning::delaunay_min_gain_rad (§11.3), until none does; bounded by 20 x the edge count. With `keep_regularity`, flips that raise the
/// valence energy R (§5) are made only to repair a triangle whose smallest angle is below
/// `repair_angle_rad`, so the pass does not undo the regularization.
/// Returns the number of flips.
std::size_t delaunay_flip_pass(StageContext& ctx, bool keep_regularity = false, double repair_angle_rad = 0.0);

}  // namespace esr
