// Redistribution (esr/pipeline/redistribution.h) and the splits it makes: regions between creases
// judged against the size field, and an n-gon-capped cylinder, whose vertices all sit on its two
// rims, filled where relocation cannot reach.
#include "esr/pipeline/redistribution.h"
#include "esr/pipeline/vertex_count.h"
#include "fixtures.h"
#include "pipeline_fixture.h"

#include <gtest/gtest.h>

using namespace esr;
using namespace esr::test;

namespace {

SizeField size_at_own_count(const Pipeline& p)
{
    return SizeField(p.original, *p.density, static_cast<std::int64_t>(p.work->live_vertex_count()));
}

}  // namespace

TEST(Redistribution, NgonCapsLeaveEveryRegionOfACylinderWithoutFreeVertices)
{
    Pipeline p(mesh_of(ngon_cylinder(32)));
    const SizeField size = size_at_own_count(p);
    const auto regions = region_sampling(*p.work, size);
    ASSERT_EQ(regions.size(), 3u);  // the side and two caps
    for (const RegionSampling& r : regions) {
        EXPECT_EQ(r.free_vertices, 0u);
        EXPECT_GT(r.wanted_free_vertices, 4.0);
    }
    EXPECT_TRUE(regions_undersampled(*p.work, size, Tuning{}));
}

TEST(Redistribution, EvenlySampledRegionsHoldWhatTheSizeFieldAsks)
{
    // six flat sides of 7 x 7 smooth vertices each; a sphere of one region
    for (const TriangleSoup& soup : {cube_grid(8), icosphere(3)}) {
        Pipeline p(mesh_of(soup));
        const SizeField size = size_at_own_count(p);
        for (const RegionSampling& r : region_sampling(*p.work, size)) {
            ASSERT_GT(r.wanted_free_vertices, 0.0);
            const double share = static_cast<double>(r.free_vertices) / r.wanted_free_vertices;
            EXPECT_GT(share, 0.9);
            EXPECT_LT(share, 1.1);
        }
        EXPECT_FALSE(regions_undersampled(*p.work, size, Tuning{}));
    }
}

TEST(Redistribution, FillsTheRegionsOfACylinderAtItsOwnCount)
{
    Pipeline p(mesh_of(ngon_cylinder(32)));
    const std::int64_t target = 64;
    const SizeField size(p.original, *p.density, target);
    VertexCountStats stats;
    redistribute(*p.ctx, size, stats);
    adjust_vertex_count(*p.ctx, size, target, stats);
    EXPECT_TRUE(stats.redistributed);
    EXPECT_GT(stats.collapses, 0u);
    EXPECT_GT(stats.long_splits, 0u);
    EXPECT_EQ(p.work->live_vertex_count(), static_cast<std::size_t>(target));
    // every region now has free vertices for the area stage to spread
    for (const RegionSampling& r : region_sampling(*p.work, size)) EXPECT_GT(r.free_vertices, 0u);
    EXPECT_FALSE(regions_undersampled(*p.work, size, Tuning{}));
}
