#include "esr/pipeline/angle_smoothing.h"

namespace esr {

void angle_based_smoothing(StageContext& ctx, int passes, StarAngles star_angles, KeepRegularity flips)
{
    MoveOptions move = ctx.move;
    move.keep_min_angle = star_angles == StarAngles::NeverFall;
    // Stage 4 gives moves refused for fidelity a second try too (MoveOptions::relaxed_gap_fraction),
    // with a tighter gap: where the input froze the stars (sharp regions that are not creases)
    // the regularized connectivity can then be smoothed. Seeds 1-6: triceratops 12.6 -> 11.7 %
    // irregular, helmet 7.45 -> 7.2 %, min angle cow 9.2 -> 10.2 deg and helmet 10.2 -> 11.3
    // (triceratops 5.8 -> 5.5), Hausdorff errors within 0.08e-3 (cow 5.65 -> 5.63, helmet 6.58 ->
    // 6.52, feline 3.64 -> 3.70). All stages with 0.1 (the sliver moves' value) raised the errors
    // by 0.2-0.5e-3 (cow 6.2e-3); stage 2 as well, at 0.03: cow and helmet 0.3 points more irregular.
    move.relaxed_gap_fraction = ctx.tuning.smoothing_gap_fraction;
    for (int p = 0; p < passes; ++p) {
        relocation_pass(ctx, p % 2 == 0 ? RelocationMode::Angle : RelocationMode::Centroid, move);
        delaunay_flip_pass(ctx, flips);
        ctx.progress.checkpoint(Stage::AngleSmoothing, static_cast<double>(p + 1) / passes);
    }
}

}  // namespace esr
