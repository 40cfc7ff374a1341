// The count promise (esr/pipeline/count_tolerance.h): the fewest vertices a mesh allows, the
// count brought back after repairs, and n-gon-capped cylinders (the shape of Blender's primitive
// and of CAD exports) remeshed at half, once and twice their count.
#include "esr/core/errors.h"
#include "esr/metrics/metrics.h"
#include "esr/pipeline/count_tolerance.h"
#include "esr/pipeline/remesh.h"
#include "esr/pipeline/result_check.h"
#include "fixtures.h"
#include "pipeline_fixture.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

using namespace esr;
using namespace esr::test;

namespace {

std::int64_t fewest_of(const TriangleSoup& soup)
{
    Pipeline p(mesh_of(soup));
    return fewest_vertices(p.original, p.features);
}

}  // namespace

TEST(CountTolerance, FewestVerticesFollowComponentsTopologyAndCorners)
{
    EXPECT_EQ(fewest_of(icosphere(1)), 4);   // a closed genus-0 surface: a tetrahedron
    EXPECT_EQ(fewest_of(torus(30, 12)), 7);  // genus 1: the 7-vertex torus
    EXPECT_EQ(fewest_of(cube_grid(4)), 8);   // its 8 corners are kept
    EXPECT_EQ(fewest_of(grid(4, 4)), 4);     // an open square: one boundary loop, 4 corners
    TriangleSoup two = icosphere(1);
    const TriangleSoup other = icosphere(1);
    const auto offset = static_cast<std::int64_t>(two.vertices.size());
    for (const auto& x : other.vertices) two.vertices.push_back({x[0] + 5, x[1], x[2]});
    for (const auto& f : other.triangles) two.triangles.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
    EXPECT_EQ(fewest_of(two), 8);
}

TEST(CountTolerance, TargetBelowTheFewestIsRefusedWithTheReason)
{
    RemeshOptions options;
    options.target_vertex_count = 6;
    try {
        remesh(mesh_of(cube_grid(4)), options);
        ADD_FAILURE() << "not refused";
    } catch (const InvalidInputError& e) {
        EXPECT_NE(std::string(e.what()).find("target_vertex_count = 6 is too small"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("at least 8 vertices"), std::string::npos) << e.what();
    }
    options.target_vertex_count = 30;
    EXPECT_NO_THROW(remesh(mesh_of(cube_grid(4)), options));
}

TEST(CountTolerance, RestoreBringsBackWhatRepairsTook)
{
    Pipeline p(mesh_of(icosphere(2)));  // 162 vertices: a tolerance of 1
    const std::int64_t target = 162;
    const SizeField size(p.original, *p.density, target);
    VertexCountStats stats;
    // one vertex lost is within the tolerance: nothing is done
    TriMesh& m = p.work->mesh;
    auto collapse_one = [&] {
        for (auto e : m.edges())
            if (p.ops->collapse_edge(e) == OpRefusal::None) return;
        FAIL() << "no collapse";
    };
    collapse_one();
    EXPECT_EQ(restore_vertex_count(*p.ctx, size, target, stats), 0u);
    for (int i = 0; i < 9; ++i) collapse_one();
    ASSERT_EQ(p.work->live_vertex_count(), 152u);
    EXPECT_EQ(restore_vertex_count(*p.ctx, size, target, stats), 10u);
    EXPECT_EQ(p.work->live_vertex_count(), 162u);
    EXPECT_EQ(stats.restore_splits, 10u);
    EXPECT_EQ(stats.restore_collapses, 0u);
    for (auto v : m.vertices()) EXPECT_NEAR(m.point(v).norm(), 1.0, 2e-2);  // on the sphere's PN surface
}

TEST(CountPromise, NgonCylindersComeOutAtTheirCountWithTheirTopologyAndGoodTriangles)
{
    // Before redistribution the 32-gon came out with 27 vertices at its own count of 64 (70 %
    // irregular) and the 100-gon with 45 of 200 (67 %): the repairs after the regularization
    // collapsed the needles that stage 2 could not mend. Bounds: the worst of seeds 1-8 and 42,
    // with a margin; a genus-0 mesh has at least 12 irregular vertices (Euler), 37 % of 32.
    struct Case {
        int segments;
        std::int64_t target;
        double max_irregular_percent, min_angle_deg, min_mean_min_angle_deg;
    };
    const Case cases[] = {{32, 32, 75.0, 12.0, 35.0},  {32, 64, 40.0, 18.0, 37.0},   {32, 128, 35.0, 18.0, 41.0},
                          {100, 100, 35.0, 8.0, 40.0}, {100, 200, 30.0, 12.0, 42.0}, {100, 400, 25.0, 12.0, 43.0}};
    for (const Case& c : cases) {
        SCOPED_TRACE(std::to_string(c.segments) + "-gon cylinder to " + std::to_string(c.target));
        const TriMesh cylinder = mesh_of(ngon_cylinder(c.segments));
        RemeshOptions options;
        options.target_vertex_count = c.target;
        const RemeshResult r = remesh(cylinder, options);
        const auto count = static_cast<std::int64_t>(r.mesh.n_vertices());
        EXPECT_LE(std::llabs(count - c.target), vertex_count_tolerance(c.target, Tuning{}.vertex_count_tolerance)) << count << " vertices";
        EXPECT_TRUE(r.stats.vertex_count.redistributed);
        const Topology before = measure_topology(cylinder), after = measure_topology(r.mesh);
        EXPECT_EQ(after.components, before.components);
        EXPECT_EQ(after.boundary_loops, before.boundary_loops);
        EXPECT_EQ(after.genus, before.genus);
        const MeshQuality q = measure_quality(r.mesh);
        EXPECT_LE(q.irregular_vertex_percent, c.max_irregular_percent);
        EXPECT_GE(q.min_angle_deg, c.min_angle_deg);
        EXPECT_GE(q.mean_min_angle_deg, c.min_mean_min_angle_deg);
    }
}
