// Stage 2, area-based remeshing (paper §3.3).
#include "esr/pipeline/area_remeshing.h"
#include "fixtures.h"
#include "pipeline_fixture.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace esr;
using namespace esr::test;

TEST(AreaRemeshing, EqualizesTriangleAreasOnAFlatSquare)
{
    // a grid with jittered interior vertices: area equalization lowers the spread of areas
    Pipeline p(mesh_of(jittered_grid(10, 0.03)));
    auto spread = [&] {
        double sum = 0, sq = 0;
        std::size_t n = 0;
        for (auto f : p.work->mesh.faces()) {
            const double a = p.work->mesh.calc_face_area(f);
            sum += a;
            sq += a * a;
            ++n;
        }
        const double mean = sum / n;
        return std::sqrt(sq / n - mean * mean) / mean;
    };
    const double before = spread();
    area_based_remeshing(*p.ctx, 5);
    EXPECT_LT(spread(), 0.7 * before);
}
