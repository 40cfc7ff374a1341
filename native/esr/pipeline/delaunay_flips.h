// esr/pipeline/delaunay_flips.h: the angle-improving ("Delaunay") edge flips of paper §3, run
// until none is left, after every relocation pass of stages 2 and 4 and after stage 1's rounds.
#pragma once

#include "esr/pipeline/stage_context.h"

#include <cstddef>

namespace esr {

/// The passes after the regularization keep what it did: a flip that raises the valence energy
/// R (paper §5) is made only to repair a triangle whose smallest angle is below
/// `repair_angle_rad` (docs/DESIGN.md#repair-angles).
struct KeepRegularity {
    double repair_angle_rad;
};

/// Flips every non-feature edge whose flip raises the smallest of its six angles by more than
/// Tuning::delaunay_min_gain_rad, until none does (paper §3.4: "until a Delaunay edge-flip can no
/// longer be applied"); bounded by 20 x the edge count.
/// Returns the number of flips.
std::size_t delaunay_flip_pass(StageContext& ctx);
/// The same, keeping the regularity.
std::size_t delaunay_flip_pass(StageContext& ctx, KeepRegularity keep);

}  // namespace esr
