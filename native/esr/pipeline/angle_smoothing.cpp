#include "esr/pipeline/angle_smoothing.h"

namespace esr {

void angle_based_smoothing(StageContext& ctx, int passes, StarAngles star_angles, KeepRegularity flips)
{
    MoveOptions move = ctx.move;
    move.keep_min_angle = star_angles == StarAngles::NeverFall;
    // where the input froze the stars (sharp regions that are not creases) the regularized
    // connectivity can then still be smoothed
    move.relaxed_gap_fraction = ctx.tuning.smoothing_gap_fraction;
    for (int p = 0; p < passes; ++p) {
        relocation_pass(ctx, p % 2 == 0 ? RelocationMode::Angle : RelocationMode::Centroid, move);
        delaunay_flip_pass(ctx, flips);
        ctx.progress.checkpoint(Stage::AngleSmoothing, static_cast<double>(p + 1) / passes);
    }
}

}  // namespace esr
