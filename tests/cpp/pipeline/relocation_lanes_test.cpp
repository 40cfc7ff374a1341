// Relocation passes in slabs: the slabs and their borders never touch each other, thin slabs
// become fewer, and the number of threads changes nothing.
#include "esr/pipeline/angle_smoothing.h"
#include "esr/pipeline/area_remeshing.h"
#include "esr/pipeline/relocation_lanes.h"
#include "fixtures.h"
#include "pipeline_fixture.h"

#include <gtest/gtest.h>

#include <deque>
#include <vector>

using namespace esr;
using namespace esr::test;

namespace {

// Every movable vertex in exactly one slab or border; no inner vertex of a slab next to another
// slab's; every border vertex's neighbours in the two slabs of its cut and in no other cut's
// border. Returns the number of border vertices.
std::size_t expect_independent(const WorkMesh& work, const RelocationSplit& split)
{
    const TriMesh& m = work.mesh;
    const std::size_t n_slabs = split.slabs.size();
    EXPECT_EQ(split.borders.size(), n_slabs - 1);
    std::vector<int> slab_of(m.n_vertices(), -1), cut_of(m.n_vertices(), -1), seen(m.n_vertices(), 0);
    for (std::size_t i = 0; i < n_slabs; ++i)
        for (auto v : split.slabs[i]) {
            slab_of[v.idx()] = static_cast<int>(i);
            ++seen[v.idx()];
        }
    std::size_t border = 0;
    for (std::size_t k = 0; k + 1 < n_slabs; ++k)
        for (auto v : split.borders[k]) {
            cut_of[v.idx()] = static_cast<int>(k);
            ++seen[v.idx()];
            ++border;
        }
    for (auto v : m.vertices()) EXPECT_EQ(seen[v.idx()], work.type(v) == VertexType::Corner ? 0 : 1) << v.idx();
    for (std::size_t i = 0; i < n_slabs; ++i)
        for (auto v : split.slabs[i])
            for (auto w : m.vv_range(v))
                EXPECT_TRUE(slab_of[w.idx()] == static_cast<int>(i) || cut_of[w.idx()] == static_cast<int>(i) ||
                            cut_of[w.idx()] == static_cast<int>(i) - 1 || work.type(w) == VertexType::Corner)
                    << v.idx() << " " << w.idx();
    for (std::size_t k = 0; k + 1 < n_slabs; ++k)
        for (auto v : split.borders[k])
            for (auto w : m.vv_range(v)) {
                EXPECT_TRUE(cut_of[w.idx()] == -1 || cut_of[w.idx()] == static_cast<int>(k)) << v.idx() << " " << w.idx();
                EXPECT_TRUE(slab_of[w.idx()] == -1 || slab_of[w.idx()] == static_cast<int>(k) ||
                            slab_of[w.idx()] == static_cast<int>(k) + 1)
                    << v.idx() << " " << w.idx();
            }
    return border;
}

}  // namespace

TEST(RelocationSlabs, AreIndependentAndCoverEveryMovableVertex)
{
    Pipeline p(mesh_of(icosphere(4)));
    const RelocationSplit split = split_for_relocation(*p.work, 8);
    ASSERT_EQ(split.slabs.size(), 8u);
    for (const auto& slab : split.slabs) EXPECT_GT(slab.size(), 0u);
    const std::size_t border = expect_independent(*p.work, split);
    EXPECT_GT(border, 0u);
    EXPECT_LT(border, p.work->mesh.n_vertices() / 2);  // seven cuts through a sphere: 45 %
}

TEST(RelocationSlabs, ThinSlabsBecomeFewer)
{
    // 162 vertices: eight slabs would be thinner than an edge, so a vertex would see three
    Pipeline p(mesh_of(icosphere(2)));
    const RelocationSplit split = split_for_relocation(*p.work, 8);
    EXPECT_GE(split.slabs.size(), 2u);
    EXPECT_LT(split.slabs.size(), 8u);
    expect_independent(*p.work, split);
    // a tetrahedron's vertices are corners, which never move: none is in a slab
    Pipeline tet(mesh_of(tetrahedron()));
    const RelocationSplit none = split_for_relocation(*tet.work, 8);
    for (const auto& slab : none.slabs) EXPECT_TRUE(slab.empty());
}

TEST(RelocationSlabs, ThreadsChangeNothing)
{
    // the same passes in eight slabs on 1, 2, 3, 8 and 16 threads: equal to the bit. Each slab
    // has its own map with its own walk seed, so a map chosen by the thread would show here.
    TriMesh input = mesh_of(icosphere(4));
    const std::size_t thread_counts[] = {1, 2, 3, 8, 16};
    std::vector<std::vector<Vec3>> results;
    for (std::size_t threads : thread_counts) {
        Pipeline p(input);
        std::deque<SurfaceMap> lanes;
        for (std::uint64_t slab = 1; slab < 8; ++slab) {
            lanes.emplace_back(p.original, p.features, *p.pn, 2 * p.original.n_faces() + 1, 7 * slab);
            p.ctx->lane_maps.push_back(&lanes.back());
        }
        p.ctx->threads = threads;
        ASSERT_EQ(split_for_relocation(*p.work, 8).slabs.size(), 8u);
        area_based_remeshing(*p.ctx, 2);
        angle_based_smoothing(*p.ctx, 2, StarAngles::MayFall, KeepRegularity{0.0});
        EXPECT_GT(p.ctx->moves.moved, 4 * p.work->mesh.n_vertices());
        results.emplace_back();
        for (auto v : p.work->mesh.vertices()) results.back().push_back(p.work->mesh.point(v));
    }
    for (std::size_t t = 1; t < results.size(); ++t) {
        ASSERT_EQ(results[t].size(), results[0].size());
        std::size_t differing = 0;
        for (std::size_t i = 0; i < results[0].size(); ++i) differing += results[t][i] != results[0][i];
        EXPECT_EQ(differing, 0u) << thread_counts[t] << " threads";
    }
}
