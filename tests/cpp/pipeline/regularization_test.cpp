// Stage 3, the valence puzzle of paper §5: it lowers R, moves isolated vertices, thins corner
// fans and keeps the features.
#include "esr/pipeline/regularization.h"
#include "esr/surface/features.h"
#include "fixtures.h"
#include "pipeline_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace esr;
using namespace esr::test;

namespace {

// A closed sharp cone: apex (vertex 0) at height 1, `rings` rings of 16 vertices down to radius
// 0.4 at height 0, and a base centre. Apex angles about 8.9 deg (sum 142 deg): a cone-tip corner
// with 16 faces, where 142 / 24 deg allows 5.
TriangleSoup ringed_cone(int rings)
{
    TriangleSoup s;
    const int n = 16;
    s.vertices.push_back({0, 0, 1});
    for (int r = 1; r <= rings; ++r) {
        const double t = static_cast<double>(r) / rings, shift = r % 2 ? 0.0 : M_PI / n;
        for (int k = 0; k < n; ++k)
            s.vertices.push_back({0.4 * t * std::cos(2 * M_PI * k / n + shift), 0.4 * t * std::sin(2 * M_PI * k / n + shift), 1 - t});
    }
    const int base = static_cast<int>(s.vertices.size());
    s.vertices.push_back({0, 0, 0});
    auto ring = [&](int r, int k) { return 1 + (r - 1) * n + (k % n + n) % n; };
    for (int k = 0; k < n; ++k) s.triangles.push_back({0, ring(1, k), ring(1, k + 1)});
    for (int r = 1; r < rings; ++r)
        for (int k = 0; k < n; ++k) {
            // ring r + 1 is turned half a step ahead of ring r when r is odd, behind when even
            const int a = ring(r, k), b = ring(r, k + 1);
            const int c = r % 2 ? ring(r + 1, k) : ring(r + 1, k + 1), d = r % 2 ? ring(r + 1, k - 1) : ring(r + 1, k);
            s.triangles.push_back({a, c, b});
            s.triangles.push_back({a, d, c});
        }
    for (int k = 0; k < n; ++k) s.triangles.push_back({base, ring(rings, k + 1), ring(rings, k)});
    return s;
}

}  // namespace

TEST(Regularization, EasyFlipRestoresARegularTorus)
{
    // flip one edge of a fully regular torus: two valence-5 and two valence-7 vertices appear,
    // and the edge between the 5s is easy again
    Pipeline p(mesh_of(torus(24, 12)));
    ASSERT_EQ(valence_energy(*p.work), 0);
    p.work->mesh.flip(TriMesh::EdgeHandle(100));
    ASSERT_EQ(valence_energy(*p.work), 4);
    RegularizationStats stats;
    regularize_connectivity(*p.ctx, static_cast<std::int64_t>(p.work->live_vertex_count()), stats);
    EXPECT_EQ(stats.energy_after, 0);
    EXPECT_GE(stats.easy_flips, 1u);
}

TEST(Regularization, LowersTheEnergyOfARandomTriangulationWithinTheVertexBudget)
{
    Pipeline p(mesh_of(icosphere(3)));
    // scramble the connectivity with admissible flips that lower the minimum angle
    std::size_t flipped = 0;
    for (auto e : p.work->mesh.edges())
        if (e.idx() % 7 == 0 && p.work->mesh.is_flip_ok(e)) {
            p.work->mesh.flip(e);
            ++flipped;
        }
    ASSERT_GT(flipped, 50u);
    const std::int64_t before = valence_energy(*p.work);
    const std::size_t v0 = p.work->live_vertex_count();
    RegularizationStats stats;
    regularize_connectivity(*p.ctx, static_cast<std::int64_t>(v0), stats);
    EXPECT_LT(stats.energy_after, before / 3);
    EXPECT_LE(std::abs(static_cast<double>(p.work->live_vertex_count()) - v0), 0.02 * v0);
}

TEST(Regularization, MovingIsolatedVerticesLowersTheEnergyBelowThePuzzlesEnd)
{
    // scramble a regular torus: after the queue (paper §5.1) only isolated irregular vertices
    // and refused edges are left; the §5.3 moves must then lower R further, each move by >= 1
    Pipeline p(mesh_of(torus(40, 20)));
    for (auto e : p.work->mesh.edges())
        if (e.idx() % 11 == 0 && p.work->mesh.is_flip_ok(e)) p.work->mesh.flip(e);
    const std::int64_t before = valence_energy(*p.work);
    ASSERT_GT(before, 100);
    RegularizationStats stats;
    regularize_connectivity(*p.ctx, static_cast<std::int64_t>(p.work->live_vertex_count()), stats);
    std::printf("torus: R %lld -> %lld at the queue's end -> %lld after %zu isolated moves\n",
                static_cast<long long>(before), static_cast<long long>(stats.energy_at_queue_end),
                static_cast<long long>(stats.energy_after), stats.isolated_moves);
    EXPECT_GE(stats.isolated_moves, 1u);
    EXPECT_LE(stats.energy_after, stats.energy_at_queue_end - static_cast<std::int64_t>(stats.isolated_moves));
    EXPECT_EQ(stats.energy_after, valence_energy(*p.work));
}

TEST(Regularization, ThinsTheFanOfAConeTip)
{
    // the tip is a corner (not in R) with 16 faces of 8.9 deg: collapses of its ring edges take
    // faces away towards 142 / 24 deg = 5. On this coarse cone (16 vertices a ring) they stop at
    // 7, where merging more of ring 1 would put new edges too far from the surface.
    Pipeline p(mesh_of(ringed_cone(4)));
    const TriMesh::VertexHandle tip(0);
    ASSERT_EQ(p.work->type(tip), VertexType::Corner);
    ASSERT_EQ(valence(p.work->mesh, tip), 16);
    RegularizationStats stats;
    regularize_connectivity(*p.ctx, static_cast<std::int64_t>(p.work->live_vertex_count()), stats);
    const TriMesh& m = p.work->mesh;
    EXPECT_LE(valence(m, tip), 8);
    EXPECT_GE(stats.corner_collapses, 8u);
    double smallest = M_PI;
    for (auto h : m.vih_range(tip)) smallest = std::min(smallest, corner_angle(m, h));
    EXPECT_GT(smallest, 1.5 * 8.9 * M_PI / 180);
    EXPECT_TRUE(m.is_valid_handle(tip) && !m.status(tip).deleted());
}

TEST(Regularization, FeatureEdgesKeepTheirCurvesOnACube)
{
    // scrambled flats on a cube: the puzzle's splits, collapses and undone tentative splits
    // must leave every feature edge on a curve and every curve vertex on feature edges
    Pipeline p(mesh_of(cube_grid(8)));
    for (auto e : p.work->mesh.edges())
        if (e.idx() % 5 == 0 && !p.work->is_feature(e) && p.work->mesh.is_flip_ok(e)) p.work->mesh.flip(e);
    RegularizationStats stats;
    regularize_connectivity(*p.ctx, static_cast<std::int64_t>(p.work->live_vertex_count()), stats);
    EXPECT_LT(stats.energy_after, stats.energy_before);
    const TriMesh& m = p.work->mesh;
    for (auto e : m.edges())
        if (p.work->is_feature(e)) EXPECT_GE(p.work->edge_curve(e), 0) << "feature edge " << e.idx();
    for (auto v : m.vertices()) {
        if (p.work->type(v) != VertexType::Curve) continue;
        int feature_edges = 0;
        for (auto h : m.voh_range(v)) feature_edges += p.work->is_feature(m.edge_handle(h));
        EXPECT_EQ(feature_edges, 2) << "curve vertex " << v.idx();
    }
}
