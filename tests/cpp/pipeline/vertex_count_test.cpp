// Stage 1, the vertex count (paper §3.4).
#include "esr/pipeline/vertex_count.h"
#include "esr/core/errors.h"
#include "esr/core/units.h"
#include "esr/metrics/metrics.h"
#include "esr/pipeline/remesh.h"
#include "fixtures.h"
#include "pipeline_fixture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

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

TEST(StalledCount, RelaxationStepsGoEvenlyFromTheOptionsToTheLoosestValues)
{
    const RemeshOptions options;  // the paper's 54 and 72 deg
    const Tuning tuning;          // 3 steps up to 90 and 120 deg
    const double smoothness[] = {54.0, 66.0, 78.0, 90.0}, distance[] = {72.0, 88.0, 104.0, 120.0};
    for (int step = 0; step <= 3; ++step) {
        const FidelityThresholds t = relaxed_fidelity(options, tuning, step);
        EXPECT_NEAR(degrees(t.theta_smoothness_rad), smoothness[step], 1e-9) << step;
        EXPECT_NEAR(degrees(t.theta_distance_rad), distance[step], 1e-9) << step;
        EXPECT_NEAR(t.cos_smoothness, std::cos(t.theta_smoothness_rad), 1e-15);
    }
    // thresholds of the options already looser than the loosest step are never tightened
    RemeshOptions loose;
    loose.smoothness_angle_rad = radians(100.0);
    EXPECT_NEAR(degrees(relaxed_fidelity(loose, tuning, 2).theta_smoothness_rad), 100.0, 1e-9);
}

namespace {

// A thin torus (tube radius a tenth of the ring's): decimated far enough that a few edges span
// the tube, every collapse tilts a face past theta_smth against its corners' normals.
const TriMesh& thin_torus()
{
    static const TriMesh torus = mesh_of(esr::test::torus(96, 12, 1.0, 0.1));  // 1152 vertices
    return torus;
}

RemeshResult remesh_thin_torus(std::int64_t target, const Tuning& tuning = {})
{
    RemeshOptions options;
    options.target_vertex_count = target;
    return remesh(thin_torus(), options, {}, {}, nullptr, tuning);
}

// The RemeshError message of the thin torus at `target`, or "" when it is remeshed.
std::string refusal_of_thin_torus(std::int64_t target, const Tuning& tuning)
{
    try {
        remesh_thin_torus(target, tuning);
    } catch (const RemeshError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(StalledCount, AThinTorusReachesItsCountByRelaxingTheFidelityTestAndSaysSo)
{
    const RemeshResult r = remesh_thin_torus(100);
    const auto count = static_cast<std::int64_t>(r.mesh.n_vertices());
    EXPECT_LE(std::llabs(count - 100), 1) << count << " vertices";
    const VertexCountStats& s = r.stats.vertex_count;
    EXPECT_GT(s.stalled_vertices, 101u);  // where the paper's thresholds stopped
    EXPECT_GE(s.fidelity_relaxation_step, 1);
    EXPECT_GT(s.fidelity_relaxed_smoothness_deg, 54.0);
    EXPECT_GT(s.fidelity_relaxed_distance_deg, 72.0);
    EXPECT_EQ(s.stopped_vertices, 0u);
    const Topology before = measure_topology(thin_torus()), after = measure_topology(r.mesh);
    EXPECT_EQ(after.components, before.components);
    EXPECT_EQ(after.genus, before.genus);
    ASSERT_EQ(r.stats.warnings.size(), 1u);
    const std::string& warning = r.stats.warnings[0];
    EXPECT_NE(warning.find("from 54/72 deg to "), std::string::npos) << warning;
    EXPECT_NE(warning.find("stopped at " + std::to_string(s.stalled_vertices) + " vertices"), std::string::npos)
        << warning;
}

TEST(StalledCount, ARunThatReachesItsCountKeepsThePapersThresholdsAndWarnsOfNothing)
{
    const RemeshResult r = remesh_thin_torus(200);
    const VertexCountStats& s = r.stats.vertex_count;
    EXPECT_EQ(s.stalled_vertices, 0u);
    EXPECT_EQ(s.fidelity_relaxation_step, 0);
    EXPECT_EQ(s.fidelity_relaxed_smoothness_deg, 0.0);
    EXPECT_TRUE(r.stats.warnings.empty());
}

TEST(StalledCount, WithoutRelaxationTheRefusalSaysWhereTheCollapsesStoppedAndWhatToAskFor)
{
    Tuning no_relaxation;
    no_relaxation.fidelity_relaxation_steps = 0;
    const std::string what = refusal_of_thin_torus(50, no_relaxation);
    EXPECT_NE(what.find("for a target of 50"), std::string::npos) << what;
    EXPECT_NE(what.find("collapses stopped at "), std::string::npos) << what;
    EXPECT_NE(what.find("under the surface-fidelity test; ask for more vertices"), std::string::npos) << what;
}

TEST(StalledCount, WhenTheLoosestStepIsNotEnoughTheRefusalNamesIt)
{
    Tuning one_step;  // 54/72 deg, then 60/80 deg: not enough for 25 vertices
    one_step.fidelity_relaxation_steps = 1;
    one_step.loosest_smoothness_deg = 60.0;
    one_step.loosest_distance_deg = 80.0;
    const std::string what = refusal_of_thin_torus(25, one_step);
    EXPECT_NE(what.find("for a target of 25"), std::string::npos) << what;
    EXPECT_NE(what.find("with it relaxed to its loosest step, 60/80 deg"), std::string::npos) << what;
}
