// The Delaunay flip passes: they end where no flip raises the smallest angle, threads or not.
#include "esr/pipeline/delaunay_flips.h"
#include "fixtures.h"
#include "pipeline_fixture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

using namespace esr;
using namespace esr::test;

TEST(DelaunayFlips, PassEndsWithNoFlipLeftAndTheSameWithoutThreads)
{
    // a flat grid whose inner vertices are jittered by up to 0.4 of a cell: many edges to flip.
    // The pass (its angle rule computed up front, again where a flip changed a quad) must end
    // where no flip that raises the smallest angle is left, threads or not.
    TriangleSoup soup = grid(14, 12, 1.4, 1.2);
    for (int j = 1; j < 12; ++j)
        for (int i = 1; i < 14; ++i) {
            auto& x = soup.vertices[static_cast<std::size_t>(j * 15 + i)];
            x[0] += 0.04 * std::sin(12.9898 * i + 78.233 * j);
            x[1] += 0.04 * std::cos(39.3468 * i + 11.135 * j);
        }
    std::vector<std::array<int, 3>> faces[2];
    for (int threaded = 0; threaded < 2; ++threaded) {
        Pipeline p(mesh_of(soup));
        p.ctx->threads = threaded == 1 ? 2 : 1;
        EXPECT_GT(delaunay_flip_pass(*p.ctx), 20u);
        const TriMesh& m = p.work->mesh;
        int left = 0;
        for (auto e : m.edges()) left += p.ops->flip(e, FlipRule::RaisesMinAngle) == OpRefusal::None;
        EXPECT_EQ(left, 0);
        for (auto f : m.faces()) {
            std::array<int, 3> c{};
            int k = 0;
            for (auto v : m.fv_range(f)) c[k++] = v.idx();
            std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
            faces[threaded].push_back(c);
        }
    }
    EXPECT_EQ(faces[0], faces[1]);
}
