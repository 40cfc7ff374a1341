// Stage 1, the vertex count (paper §3.4).
#include "esr/pipeline/vertex_count.h"
#include "fixtures.h"
#include "pipeline_fixture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace esr;
using namespace esr::test;

TEST(VertexCount, LongEdgesAreSplitWhateverTheCount)
{
    // a flat grid whose right half is stretched threefold along x: at the size field of its own
    // vertex count, the right half's edges are long and the left half's short
    TriangleSoup s = grid(12, 8);
    for (auto& x : s.vertices)
        if (x[0] > 0.5) x[0] = 0.5 + 3.0 * (x[0] - 0.5);
    Pipeline p(mesh_of(s));
    const auto count = static_cast<std::int64_t>(p.work->live_vertex_count());
    const SizeField size(p.original, *p.density, count);
    const TriMesh& m = p.work->mesh;
    auto longest = [&] {
        double r = 0.0;
        for (auto e : m.edges()) r = std::max(r, size.length_ratio(*p.work, e));
        return r;
    };
    ASSERT_GT(longest(), 1.8);
    VertexCountStats stats;
    split_long_edges(*p.ctx, size, 4.0 / 3.0, stats);
    EXPECT_GT(stats.long_splits, 0u);
    EXPECT_EQ(p.work->live_vertex_count(), static_cast<std::size_t>(count) + stats.long_splits);
    EXPECT_LE(longest(), 4.0 / 3.0 + 1e-9);
    for (auto v : m.vertices()) EXPECT_NEAR(m.point(v)[2], 0.0, 1e-12);
}
