// Relocation passes in two lanes: the lanes never touch each other, and threads change nothing.
#include "esr/pipeline/angle_smoothing.h"
#include "esr/pipeline/area_remeshing.h"
#include "esr/pipeline/relocation_lanes.h"
#include "fixtures.h"
#include "pipeline_fixture.h"

#include <gtest/gtest.h>

#include <vector>

using namespace esr;
using namespace esr::test;

TEST(RelocationLanes, AreIndependentAndCoverEveryMovableVertex)
{
    Pipeline p(mesh_of(cube_grid(8)));
    const TriMesh& m = p.work->mesh;
    const RelocationSplit split = split_for_relocation(*p.work, 2);
    ASSERT_EQ(split.lanes.size(), 2u);
    std::vector<int> lane_of(m.n_vertices(), -1);
    std::size_t covered = split.border.size();
    for (int i = 0; i < 2; ++i) {
        EXPECT_GT(split.lanes[i].size(), 0u);
        covered += split.lanes[i].size();
        for (auto v : split.lanes[i]) lane_of[v.idx()] = i;
    }
    std::size_t movable = 0;
    for (auto v : m.vertices()) movable += p.work->type(v) != VertexType::Corner;
    EXPECT_EQ(covered, movable);
    EXPECT_LT(split.border.size(), movable / 4);
    // no vertex of one lane is a neighbour of a vertex of the other
    for (int i = 0; i < 2; ++i)
        for (auto v : split.lanes[i])
            for (auto w : m.vv_range(v)) EXPECT_NE(lane_of[w.idx()], 1 - i) << v.idx() << " " << w.idx();
}

TEST(RelocationLanes, ThreadsChangeNothing)
{
    // the same passes with the lanes in parallel and one after the other: equal to the bit
    TriMesh input = mesh_of(icosphere(4));
    std::vector<Vec3> result[2];
    for (int threaded = 0; threaded < 2; ++threaded) {
        Pipeline p(input);
        SurfaceMap lane(p.original, p.features, *p.pn, 2 * p.original.n_faces() + 1, 7);
        p.ctx->lane_maps.push_back(&lane);
        p.ctx->use_threads = threaded == 1;
        area_based_remeshing(*p.ctx, 2);
        angle_based_smoothing(*p.ctx, 2, StarAngles::MayFall, KeepRegularity{0.0});
        EXPECT_GT(p.ctx->moves.moved, 4 * p.work->mesh.n_vertices());
        for (auto v : p.work->mesh.vertices()) result[threaded].push_back(p.work->mesh.point(v));
    }
    ASSERT_EQ(result[0].size(), result[1].size());
    for (std::size_t i = 0; i < result[0].size(); ++i) EXPECT_EQ(result[0][i], result[1][i]) << "vertex " << i;
}
