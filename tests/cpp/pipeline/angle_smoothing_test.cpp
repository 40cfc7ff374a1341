// Stage 4, angle-based smoothing (paper §3.1, §3.4): it raises the triangles' angles, and the
// monotone passes never lower the smallest one.
#include "esr/metrics/metrics.h"
#include "esr/pipeline/angle_smoothing.h"
#include "fixtures.h"
#include "pipeline_fixture.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace esr;
using namespace esr::test;

TEST(AngleSmoothing, RaisesTheMeanSmallestAngleAndKeepsTheGridFlat)
{
    Pipeline p(mesh_of(jittered_grid(10, 0.025)));  // up to a quarter of a cell
    const double before = measure_quality(p.work->mesh).mean_min_angle_deg;
    angle_based_smoothing(*p.ctx, 4, StarAngles::MayFall, KeepRegularity{radians(10.0)});
    EXPECT_GT(measure_quality(p.work->mesh).mean_min_angle_deg, before + 1.0);
    EXPECT_GT(p.ctx->moves.moved, 0u);
    for (auto v : p.work->mesh.vertices()) EXPECT_NEAR(p.work->mesh.point(v)[2], 0.0, 1e-12);
}

TEST(AngleSmoothing, MonotonePassesNeverLowerTheSmallestAngle)
{
    Pipeline p(mesh_of(jittered_grid(10, 0.025)));  // up to a quarter of a cell
    const double before = measure_quality(p.work->mesh).min_angle_deg;
    angle_based_smoothing(*p.ctx, 4, StarAngles::NeverFall, KeepRegularity{radians(10.0)});
    EXPECT_GE(measure_quality(p.work->mesh).min_angle_deg, before);
    EXPECT_GT(p.ctx->moves.moved, 0u);
}
