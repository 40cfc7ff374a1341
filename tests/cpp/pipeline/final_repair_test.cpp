// The final repair: valence-3 vertices collapsed, slivers moved away.
#include "esr/pipeline/final_repair.h"
#include "fixtures.h"
#include "pipeline_fixture.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

using namespace esr;
using namespace esr::test;

TEST(FinalRepair, SliverMovesRaiseTheSmallestAngleOnAFlatGrid)
{
    // a flat grid with one interior vertex pushed close to a neighbour: its faces are slivers;
    // moving for the smallest angle must raise the grid's smallest angle and keep it flat
    TriangleSoup s = grid(6, 6);
    int pushed = -1;
    for (std::size_t i = 0; i < s.vertices.size() && pushed < 0; ++i)
        if (std::abs(s.vertices[i][0] - 0.5) < 1e-9 && std::abs(s.vertices[i][1] - 0.5) < 1e-9) pushed = static_cast<int>(i);
    ASSERT_GE(pushed, 0);
    s.vertices[pushed][0] += 0.14;  // a sixth of a cell from its right neighbour
    Pipeline p(mesh_of(s));
    auto smallest = [&] {
        double a = M_PI;
        for (auto f : p.work->mesh.faces()) {
            auto h = p.work->mesh.halfedge_handle(f);
            const auto& m = p.work->mesh;
            a = std::min(a, min_triangle_angle(m.point(m.from_vertex_handle(h)), m.point(m.to_vertex_handle(h)),
                                               m.point(m.to_vertex_handle(m.next_halfedge_handle(h)))));
        }
        return a;
    };
    const double before = smallest();
    ASSERT_LT(before, radians(10.0));
    const double max_angle_rad = radians(20.0), strict = 0.0;
    const int rounds = 3;
    EXPECT_GT(improve_slivers(*p.ctx, max_angle_rad, rounds, strict), 0u);
    EXPECT_GT(smallest(), before + radians(10.0));
    for (auto v : p.work->mesh.vertices()) EXPECT_NEAR(p.work->mesh.point(v)[2], 0.0, 1e-12);
}

TEST(FinalRepair, ValenceThreeVerticesAreCollapsed)
{
    // a sphere with one face split at its centre (lifted onto the sphere): one valence-3 vertex
    TriangleSoup s = icosphere(2);
    const auto t = s.triangles[0];
    std::array<double, 3> c{0, 0, 0};
    for (auto i : t)
        for (int k = 0; k < 3; ++k) c[k] += s.vertices[i][k] / 3.0;
    const double r = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    for (auto& x : c) x /= r;
    const auto centre = static_cast<std::int64_t>(s.vertices.size());
    s.vertices.push_back(c);
    s.triangles[0] = {t[0], t[1], centre};
    s.triangles.push_back({t[1], t[2], centre});
    s.triangles.push_back({t[2], t[0], centre});
    Pipeline p(mesh_of(s));
    auto threes = [&] {
        int n = 0;
        for (auto v : p.work->mesh.vertices()) n += valence(p.work->mesh, v) == 3;
        return n;
    };
    ASSERT_EQ(threes(), 1);
    const std::size_t before = p.work->live_vertex_count();
    EXPECT_EQ(remove_valence_three(*p.ctx), 1u);
    EXPECT_EQ(threes(), 0);
    EXPECT_EQ(p.work->live_vertex_count(), before - 1);
}
