// Regression tests on the models of ../shared/models: every model is read and validated, its
// topology matches models/SOURCES.md, and where the paper's Table 1 lists the original mesh
// our metrics reproduce its numbers.
#include "esr/surface/density.h"
#include "esr/core/errors.h"
#include "esr/io/mesh_io.h"
#include "esr/surface/features.h"
#include "esr/metrics/metrics.h"
#include "esr/pipeline/result_check.h"
#include "esr/pipeline/remesh.h"
#include "esr/surface/pn_triangles.h"
#include "fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

using namespace esr;

namespace {

std::string model_path(const std::string& name) { return std::string(ESR_MODELS_DIR) + "/" + name + ".off"; }

#define REQUIRE_MODEL(name)                                                          \
    do {                                                                             \
        if (!std::filesystem::exists(model_path(name)))                              \
            GTEST_SKIP() << "model " << model_path(name) << " not found";            \
    } while (0)

struct ExpectedTopology {
    const char* name;
    std::size_t vertices, faces, components, boundary_loops;
    std::int64_t euler_characteristic;
};

// From models/SOURCES.md (checked there with an independent script).
const ExpectedTopology kModels[] = {
    {"feline", 49864, 99732, 1, 0, -2},       {"horse", 19851, 39698, 1, 0, 2},
    {"horse48k", 48485, 96966, 1, 0, 2},      {"venus-original", 50002, 100000, 1, 0, 2},
    {"cow", 2904, 5804, 1, 0, 2},             {"triceratops", 2832, 5660, 1, 0, 2},
    {"helmet", 496, 1000, 1, 0, -4},          {"fandisk", 6475, 12946, 1, 0, 2},
    {"elephant", 2775, 5558, 1, 0, -4},       {"camel", 9770, 19536, 1, 0, 2},
    {"mushroom", 2337, 4608, 1, 1, 1},        {"knot1", 3200, 6400, 1, 0, 0},
    {"elephant-with-holes", 2798, 4463, 1, 106, -110},
    {"blobby_3cc", 1820, 3417, 3, 4, 2},      {"anchor", 519, 1050, 1, 0, -6},
    {"rotor", 600, 1200, 1, 0, 0},
};

}  // namespace

TEST(Models, EveryModelIsValidWithTheDocumentedTopology)
{
    for (const auto& m : kModels) {
        SCOPED_TRACE(m.name);
        if (!std::filesystem::exists(model_path(m.name))) GTEST_SKIP() << "models not found";
        const InputMesh in = read_mesh(model_path(m.name));
        EXPECT_TRUE(in.report.warnings.empty()) << in.report.warnings.front();
        const MeshQuality q = measure_quality(in.mesh);
        EXPECT_EQ(q.vertex_count, m.vertices);
        EXPECT_EQ(q.face_count, m.faces);
        EXPECT_EQ(q.topology.components, m.components);
        EXPECT_EQ(q.topology.boundary_loops, m.boundary_loops);
        EXPECT_EQ(q.topology.euler_characteristic, m.euler_characteristic);
    }
}

TEST(Models, GenusOfClosedModels)
{
    REQUIRE_MODEL("feline");
    EXPECT_EQ(measure_topology(read_mesh(model_path("feline")).mesh).genus, 2);
    EXPECT_EQ(measure_topology(read_mesh(model_path("helmet")).mesh).genus, 3);
    EXPECT_EQ(measure_topology(read_mesh(model_path("anchor")).mesh).genus, 4);
    EXPECT_EQ(measure_topology(read_mesh(model_path("cow")).mesh).genus, 0);
    EXPECT_EQ(measure_topology(read_mesh(model_path("elephant-with-holes")).mesh).genus, 3);
}

TEST(Models, OriginalRowsOfTable1AreReproduced)
{
    // Paper, Table 1, "(original)" rows, to the digits printed there.
    REQUIRE_MODEL("feline");
    const MeshQuality feline = measure_quality(read_mesh(model_path("feline")).mesh);
    EXPECT_NEAR(feline.irregular_vertex_percent, 63.8, 0.05);
    EXPECT_NEAR(feline.min_angle_deg, 3.8, 0.05);
    EXPECT_NEAR(feline.mean_min_angle_deg, 40.0, 0.05);
    const MeshQuality helmet = measure_quality(read_mesh(model_path("helmet")).mesh);
    EXPECT_NEAR(helmet.irregular_vertex_percent, 63.9, 0.05);
    EXPECT_NEAR(helmet.min_angle_deg, 2.33, 0.01);  // the paper truncates: 2.3358
    EXPECT_NEAR(helmet.mean_min_angle_deg, 34.5, 0.05);
    // The cow's angles match; its irregular % does not (paper 38.1, this file 53.2 with
    // 1359 of 2904 vertices of valence 6): the paper's count for it is not reproducible.
    const MeshQuality cow = measure_quality(read_mesh(model_path("cow")).mesh);
    EXPECT_NEAR(cow.min_angle_deg, 2.8, 0.05);
    EXPECT_NEAR(cow.mean_min_angle_deg, 30.1, 0.1);
    EXPECT_EQ(cow.valence_histogram[6], 1359u);
}

TEST(Models, ShortIsolatedCreasesAreNotKeptAtThePaperCounts)
{
    // The feline's 56 detected crease edges are folds a few input edges long (a chain of seven
    // across 1.5 result edges, loops of three round single faces): none is kept at its paper
    // count. Fandisk's creases all connect and are all kept.
    REQUIRE_MODEL("feline");
    REQUIRE_MODEL("fandisk");
    RemeshOptions options;
    const TriMesh feline = read_mesh(model_path("feline")).mesh;
    options.target_vertex_count = 10825;
    FeatureOptions fo = feature_options(options, feline);
    EXPECT_EQ(detect_features(feline, fo).feature_edge_count, 0u);
    fo.min_isolated_crease_length = 0.0;
    EXPECT_EQ(detect_features(feline, fo).feature_edge_count, 56u);
    const TriMesh fandisk = read_mesh(model_path("fandisk")).mesh;
    options.target_vertex_count = 5135;
    const Features f = detect_features(fandisk, feature_options(options, fandisk));
    EXPECT_EQ(f.feature_edge_count, 699u);
    EXPECT_EQ(f.corner_count, 25u);
}

TEST(Models, DistanceOfAModelToItselfIsZeroAndToAShiftedCopyIsTheShift)
{
    REQUIRE_MODEL("cow");
    const TriMesh cow = read_mesh(model_path("cow")).mesh;
    EXPECT_LT(surface_distance(cow, cow).hausdorff, 1e-12);
    TriMesh moved = cow;
    const MeshQuality q = measure_quality(cow);
    const double shift = 1e-3 * q.bbox_diagonal;
    for (auto v : moved.vertices()) moved.point(v) += Vec3(0, 0, shift);
    const SurfaceDistance d = surface_distance(cow, moved);
    // A translation by t moves no point farther than t from the other surface.
    EXPECT_LE(d.hausdorff, 1e-3 + 1e-12);
    EXPECT_GT(d.hausdorff, 0.2e-3);
}

// ---------------------------------------------------------------------------------------------
// The remesher on the paper's models at Table 1's vertex counts, and on the open and
// multi-component models. Bounds are the measured quality with a margin; the comparison with
// the paper's own numbers and CGAL's is bench/run_benchmark.py's (README, "Quality").

namespace {

struct RemeshCase {
    const char* name;
    std::int64_t target;
    double max_irregular_percent, min_mean_min_angle_deg, max_hausdorff, min_min_angle_deg;
};

const RemeshCase kRemeshCases[] = {
    // Bounds over the default seed's results, leaving about 2-3 points of irregular share,
    // 1.5 deg of mean min angle and 1.5e-3 of error over the worst of seeds 1-8 where there was
    // room, and a quarter or so of the min angle (which is one face's and spans several degrees
    // over seeds: the horse 6.5-12.7 deg over seeds 1-16, the helmet 14.0-21.4 over seeds 1-24).
    // Default seed when last measured: cow 7.8 % / 50.0 deg mean / 12.8 deg min / 5.3e-3,
    // helmet 5.4 / 52.5 / 20.9 / 6.1, triceratops 10.1 / 49.7 / 10.9 / 5.4, fandisk 5.2 / 51.4 /
    // 20.3 / 3.5 (2.7-3.3 over seeds 1-8), horse 5.2 / 53.3 / 12.7 / 4.4, feline 6.4 / 52.0 /
    // 14.0 / 3.4. Some bounds guard one decision each (docs/DESIGN.md): fandisk's error the
    // bridging-edge test (4.0e-3 without it), its min angle the sliver moves (14.8 deg without
    // them), the cow's min angle the wedge rule (2.8 deg without it).
    {"cow", 4551, 10.0, 47.5, 7.0e-3, 9.5},        {"helmet", 2728, 8.0, 49.0, 8.0e-3, 11.0},
    {"triceratops", 2758, 12.5, 46.0, 8e-3, 8.5},  {"fandisk", 5135, 7.0, 48.0, 3.6e-3, 16.0},
    {"horse", 5695, 7.5, 50.5, 5.5e-3, 9.5},       {"feline", 10825, 8.5, 49.0, 4.5e-3, 9.5},
    {"mushroom", 2337, 6.0, 49.0, 5.5e-3, 20.0},   {"blobby_3cc", 1820, 11.0, 49.0, 5.0e-3, 15.0},
    {"elephant-with-holes", 2798, 38.0, 43.5, 7.5e-3, 8.0},
};

// `original` remeshed to `target` with the default options; the result's topology must be its.
RemeshResult remesh_checking_topology(const TriMesh& original, std::int64_t target)
{
    RemeshOptions options;
    options.target_vertex_count = target;
    RemeshResult r = remesh(original, options);
    const Topology before = measure_topology(original), after = measure_topology(r.mesh);
    EXPECT_EQ(after.components, before.components);
    EXPECT_EQ(after.boundary_loops, before.boundary_loops);
    EXPECT_EQ(after.genus, before.genus);
    return r;
}

}  // namespace

TEST(RemeshModels, TopologyCountQualityAndErrorOnEveryModel)
{
    for (const auto& c : kRemeshCases) {
        SCOPED_TRACE(c.name);
        if (!std::filesystem::exists(model_path(c.name))) GTEST_SKIP() << "models not found";
        const TriMesh original = read_mesh(model_path(c.name)).mesh;
        const RemeshResult r = remesh_checking_topology(original, c.target);
        EXPECT_NEAR(static_cast<double>(r.mesh.n_vertices()), static_cast<double>(c.target), 0.015 * c.target);
        const MeshQuality q = measure_quality(r.mesh);
        EXPECT_LE(q.irregular_vertex_percent, c.max_irregular_percent);
        EXPECT_GE(q.mean_min_angle_deg, c.min_mean_min_angle_deg);
        EXPECT_GE(q.min_angle_deg, c.min_min_angle_deg);
        DistanceOptions fast;
        fast.min_area_samples = 50000;
        EXPECT_LE(surface_distance(original, r.mesh, fast).hausdorff, c.max_hausdorff);
    }
}

// Strong decimation (docs/DESIGN.md#stalled-decimation): at 200 vertices the cow's and the
// elephant's legs, ears and tails stop the collapses under the paper's thresholds (at 379-400
// and 345-363 vertices, seeds 1-3 and 42); relaxed, the count is reached at 1.5 to 4 times
// the error those models have at 500. Error bounds: the worst of those four seeds (cow 0.102,
// elephant 0.060; the default seed 0.056 and 0.039) with a margin.
struct StalledCase {
    const char* name;
    std::int64_t target;
    double max_hausdorff;
};

TEST(RemeshModels, StrongDecimationReachesTheCountByRelaxingTheFidelityTest)
{
    const StalledCase cases[] = {{"cow", 200, 0.11}, {"elephant", 200, 0.075}};
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        if (!std::filesystem::exists(model_path(c.name))) GTEST_SKIP() << "models not found";
        const TriMesh original = read_mesh(model_path(c.name)).mesh;
        const RemeshResult r = remesh_checking_topology(original, c.target);
        EXPECT_NEAR(static_cast<double>(r.mesh.n_vertices()), static_cast<double>(c.target), 0.01 * c.target);
        const VertexCountStats& s = r.stats.vertex_count;
        EXPECT_GT(s.stalled_vertices, static_cast<std::size_t>(c.target) * 3 / 2);
        EXPECT_GE(s.fidelity_relaxation_step, 1);
        EXPECT_EQ(r.stats.warnings.size(), 1u);
        DistanceOptions fast;
        fast.min_area_samples = 50000;
        const double hausdorff = surface_distance(original, r.mesh, fast).hausdorff;
        EXPECT_LE(hausdorff, c.max_hausdorff);
    }
}

TEST(RemeshModels, WithoutRelaxationTheCowsRefusalNamesItsCornersAndCurves)
{
    REQUIRE_MODEL("cow");
    const TriMesh original = read_mesh(model_path("cow")).mesh;
    RemeshOptions options;
    options.target_vertex_count = 200;
    Tuning no_relaxation;
    no_relaxation.fidelity_relaxation_steps = 0;
    try {
        remesh(original, options, {}, {}, nullptr, no_relaxation);
        FAIL() << "the cow reached 200 vertices under the paper's thresholds";
    } catch (const RemeshError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("for a target of 200"), std::string::npos) << what;
        EXPECT_NE(what.find("collapses stopped at "), std::string::npos) << what;
        EXPECT_NE(what.find(" are corners, which are never removed, and "), std::string::npos) << what;
        EXPECT_NE(what.find("a larger feature angle"), std::string::npos) << what;
    }
}

TEST(RemeshModels, FandiskKeepsEveryCorner)
{
    REQUIRE_MODEL("fandisk");
    const TriMesh original = read_mesh(model_path("fandisk")).mesh;
    FeatureOptions fo;
    const Features features = detect_features(original, fo);
    RemeshOptions options;
    options.target_vertex_count = 5135;
    const RemeshResult r = remesh(original, options);
    std::size_t found = 0;
    for (auto v : original.vertices()) {
        if (features.type(v) != VertexType::Corner) continue;
        bool kept = false;
        for (auto w : r.mesh.vertices()) kept = kept || r.mesh.point(w) == original.point(v);
        found += kept;
        EXPECT_TRUE(kept) << "corner " << v.idx() << " lost";
    }
    EXPECT_EQ(found, features.corner_count);
    EXPECT_GE(found, 20u);
}

// Curvature-sensitive sampling (paper §3.3.3 and its Venus rows): with gamma = 1 the cow is
// sampled densely where it is curved. Curvature of an output edge is |K| (angle deficit) at the
// original vertex nearest its midpoint; the mean length of the most curved tenth of the edges
// must be at most 0.6 of the flattest half's.
namespace {

double curved_over_flat_edge_length(const TriMesh& original, const TriMesh& result)
{
    const Curvature curvature = discrete_curvature(original);
    std::vector<std::pair<double, double>> edges;  // (|K| near the midpoint, length)
    for (auto e : result.edges()) {
        const auto h = result.halfedge_handle(e, 0);
        const Vec3 mid = 0.5 * (result.point(result.from_vertex_handle(h)) + result.point(result.to_vertex_handle(h)));
        double best = std::numeric_limits<double>::infinity();
        int nearest = 0;
        for (auto v : original.vertices()) {
            const double d = (original.point(v) - mid).sqrnorm();
            if (d < best) {
                best = d;
                nearest = v.idx();
            }
        }
        edges.emplace_back(std::abs(curvature.gaussian[nearest]), result.calc_edge_length(e));
    }
    std::sort(edges.begin(), edges.end());
    auto mean_length = [&](std::size_t from, std::size_t to) {
        double sum = 0.0;
        for (std::size_t i = from; i < to; ++i) sum += edges[i].second;
        return sum / static_cast<double>(to - from);
    };
    const std::size_t n = edges.size();
    return mean_length(n - n / 10, n) / mean_length(0, n / 2);
}

}  // namespace

TEST(RemeshModels, ContrastOneAdaptsTheCowToCurvature)
{
    REQUIRE_MODEL("cow");
    const TriMesh original = read_mesh(model_path("cow")).mesh;
    RemeshOptions uniform;
    uniform.target_vertex_count = 4551;
    RemeshOptions adaptive = uniform;
    adaptive.density_contrast = 1.0;
    const RemeshResult u = remesh(original, uniform), a = remesh(original, adaptive);
    const double ratio_uniform = curved_over_flat_edge_length(original, u.mesh);
    const double ratio_adaptive = curved_over_flat_edge_length(original, a.mesh);
    EXPECT_LE(ratio_adaptive, 0.6);
    EXPECT_LT(ratio_adaptive, ratio_uniform);
    EXPECT_NEAR(static_cast<double>(a.mesh.n_vertices()), 4551.0, 0.015 * 4551.0);
    std::printf("cow contrast 1: curved/flat edge length %.3f (uniform %.3f)\n", ratio_adaptive, ratio_uniform);
}

// With its cone tips kept as corners (docs/DESIGN.md#cone-tips) the uniform run's worst places
// are no longer where the contrast helps: over seeds 1-16 both errors are about 5.4e-3
// (contrast 5.35, uniform 5.45; per seed 4.4-6.4 and 4.6-6.7), so only "no higher" is asserted,
// as a mean over 16 seeds (four gave 5.79 against 5.09: the error is one point's).
TEST(RemeshModels, ContrastOneDoesNotRaiseTheCowsError)
{
    REQUIRE_MODEL("cow");
    const TriMesh original = read_mesh(model_path("cow")).mesh;
    double uniform_error = 0.0, adaptive_error = 0.0;
    constexpr int kSeeds = 16;
    for (int seed = 1; seed <= kSeeds; ++seed) {
        RemeshOptions uniform;
        uniform.target_vertex_count = 4551;
        uniform.random_seed = static_cast<std::uint64_t>(seed);
        RemeshOptions adaptive = uniform;
        adaptive.density_contrast = 1.0;
        uniform_error += surface_distance(original, remesh(original, uniform).mesh).hausdorff / kSeeds;
        adaptive_error += surface_distance(original, remesh(original, adaptive).mesh).hausdorff / kSeeds;
    }
    std::printf("cow Hausdorff, mean of seeds 1-16: contrast 1 %.2fe-3, uniform %.2fe-3\n", 1e3 * adaptive_error,
                1e3 * uniform_error);
    EXPECT_LT(adaptive_error, 1.05 * uniform_error);
}

// On the helmet with seed 11 a long-edge split and a short-edge collapse undid each other until
// the regularization's budget ran out (22,590 of each, 1.5 s, 18 % irregular). Vertices made by
// the stage's splits are no longer collapsed by it.
TEST(RemeshModels, RegularizationOfTheHelmetEndsBeforeItsBudget)
{
    REQUIRE_MODEL("helmet");
    const TriMesh original = read_mesh(model_path("helmet")).mesh;
    RemeshOptions options;
    options.target_vertex_count = 2728;
    options.random_seed = 11;
    const RemeshResult r = remesh(original, options);
    EXPECT_FALSE(r.stats.regularization.stopped_by_budget);
    EXPECT_LT(r.stats.regularization.long_splits, 1000u);
    EXPECT_LT(r.stats.regularization.short_collapses, 1000u);
    EXPECT_LE(measure_quality(r.mesh).irregular_vertex_percent, 10.0);
}

namespace {
// The cow's faces labelled by the quadrant of their centroid between the planes through the
// bounding-box centre across its two longest axes (4 labels), and the edges between labels.
std::vector<std::pair<int, int>> quadrant_borders(const TriMesh& m, std::vector<int>& label)
{
    Vec3 lo = m.point(TriMesh::VertexHandle(0)), hi = lo;
    for (auto v : m.vertices()) {
        lo.minimize(m.point(v));
        hi.maximize(m.point(v));
    }
    const Vec3 size = hi - lo, centre = (hi + lo) / 2.0;
    int axes[3] = {0, 1, 2};
    std::sort(axes, axes + 3, [&](int a, int b) { return size[a] > size[b]; });
    label.assign(m.n_faces(), 0);
    for (auto f : m.faces()) {
        const Vec3 c = m.calc_face_centroid(f);
        label[f.idx()] = (c[axes[0]] > centre[axes[0]] ? 1 : 0) + (c[axes[1]] > centre[axes[1]] ? 2 : 0);
    }
    std::vector<std::pair<int, int>> borders;
    for (auto e : m.edges()) {
        const auto h = m.halfedge_handle(e, 0);
        const auto f0 = m.face_handle(h), f1 = m.opposite_face_handle(h);
        if (f0.is_valid() && f1.is_valid() && label[f0.idx()] != label[f1.idx()])
            borders.emplace_back(m.from_vertex_handle(h).idx(), m.to_vertex_handle(h).idx());
    }
    return borders;
}
}  // namespace

// Relocation cuts M into a fixed number of slabs, each moved with its own surface map, on
// however many threads there are (docs/DESIGN.md#slabs): the cow's result file is the same
// byte for byte on 1, 2, 3, 8 and 16 threads, in the default two slabs and in eight.
TEST(RemeshModels, TheCowIsTheSameOnAnyNumberOfThreads)
{
    REQUIRE_MODEL("cow");
    const TriMesh original = read_mesh(model_path("cow")).mesh;
    RemeshOptions options;
    options.target_vertex_count = 4551;
    options.random_seed = 1;
    const char* saved = std::getenv("ESR_THREADS");
    const std::string before = saved ? saved : "";
    for (std::size_t slabs : {Tuning{}.relocation_slabs, std::size_t{8}}) {
        Tuning tuning;
        tuning.relocation_slabs = slabs;
        std::vector<std::string> files;
        for (const char* threads : {"1", "2", "3", "8", "16"}) {
            setenv("ESR_THREADS", threads, 1);
            files.push_back(mesh_file_bytes(remesh(original, options, {}, {}, nullptr, tuning).mesh, "cow.off"));
        }
        for (std::size_t i = 1; i < files.size(); ++i)
            EXPECT_TRUE(files[i] == files[0]) << slabs << " slabs, run " << i;
    }
    if (saved) setenv("ESR_THREADS", before.c_str(), 1);
    else unsetenv("ESR_THREADS");
}

// The result's map on the cow (docs/DESIGN.md#result-map): each vertex's reported point on the
// flat input lies within the run's Hausdorff error of the vertex. Then the cow cut by two planes
// into islands (docs/DESIGN.md#constraint-curves): no result face has corners on two of them
// (seed 3 had three such faces before smooth vertices were kept on their islands), and over
// seeds 1-3 the irregular share stays within 1.5 points of the runs without.
TEST(RemeshModels, CowMapAndPlaneCutIslands)
{
    REQUIRE_MODEL("cow");
    const TriMesh original = read_mesh(model_path("cow")).mesh;
    std::vector<int> label;
    const auto borders = quadrant_borders(original, label);
    DistanceOptions fast;
    fast.min_area_samples = 50000;
    double irregular_plain = 0.0, irregular_cut = 0.0;
    for (std::uint64_t seed : {1, 2, 3}) {
        RemeshOptions options;
        options.target_vertex_count = 2904;
        options.random_seed = seed;
        const RemeshResult plain = remesh(original, options);
        const SurfaceDistance d = surface_distance(original, plain.mesh, fast);
        double gap = 0.0;
        for (auto v : plain.mesh.vertices()) {
            const auto c = face_corners(original, TriMesh::FaceHandle(plain.map.vertex_face[v.idx()]));
            Vec3 x(0.0);
            for (int i = 0; i < 3; ++i)
                x += plain.map.vertex_bary[v.idx()][i] * original.point(original.to_vertex_handle(c[i]));
            gap = std::max(gap, (x - plain.mesh.point(v)).norm());
        }
        std::printf("cow seed %d map: largest gap of a reported point to its vertex %.3fe-3, Hausdorff %.3fe-3\n",
                    static_cast<int>(seed), 1e3 * gap / d.reference_bbox_diagonal, 1e3 * d.hausdorff);
        EXPECT_LE(gap, d.hausdorff * d.reference_bbox_diagonal);

        const RemeshResult cut = remesh(original, options, {}, {}, nullptr, {}, borders);
        std::size_t mixed = 0;
        for (auto f : cut.mesh.faces()) {
            const int island = label[cut.map.face_source[f.idx()]];
            for (int k = 0; k < 3; ++k) mixed += label[cut.map.corner_face[f.idx()][k]] != island;
        }
        EXPECT_EQ(mixed, 0u);
        const MeshQuality a = measure_quality(plain.mesh), b = measure_quality(cut.mesh);
        const double error = surface_distance(original, cut.mesh, fast).hausdorff;
        std::printf("cow seed %d plane cuts, %zu constraint edges: irregular %.2f %% (without %.2f), min angle %.2f "
                    "(%.2f), mean min angle %.2f (%.2f), Hausdorff %.2fe-3 (%.2fe-3)\n",
                    static_cast<int>(seed), borders.size(), b.irregular_vertex_percent, a.irregular_vertex_percent,
                    b.min_angle_deg, a.min_angle_deg, b.mean_min_angle_deg, a.mean_min_angle_deg, 1e3 * error,
                    1e3 * d.hausdorff);
        irregular_plain += a.irregular_vertex_percent / 3.0;
        irregular_cut += b.irregular_vertex_percent / 3.0;
        // measured 3.7-3.9 deg: the cuts turn back by 4.6 deg at a vertex of the cow's slivers, a
        // corner any result keeping the islands has a face that thin at
        EXPECT_GE(b.min_angle_deg, 3.0);
        EXPECT_LE(error, 8e-3);  // measured 6.3e-3 and 6.7e-3
    }
    EXPECT_LE(irregular_cut, irregular_plain + 1.5);
}

// ---------------------------------------------------------------------------------------------
// The count promise on a 1000-gon-capped cylinder, built in code (each run takes seconds, so it
// runs with the models). Before redistribution it came out with 10 vertices at its own count of
// 2,000; without the repair flips around the splits in the caps' fans, seed 1 kept faces of
// 1e-9 deg (at 1,000 vertices) and 4e-8 deg (at 2,000). Bounds: the worst of seeds 1-8 and 42
// with a margin (docs/DESIGN.md).

TEST(RemeshCylinder, ThousandGonKeepsTheCountPromise)
{
    struct Case {
        std::int64_t target;
        double max_irregular_percent, min_angle_deg, min_mean_min_angle_deg;
    };
    const Case cases[] = {{1000, 22.0, 15.0, 45.0}, {2000, 15.0, 14.0, 47.0}, {4000, 12.0, 14.0, 48.0}};
    const TriMesh cylinder = test::mesh_of(test::ngon_cylinder(1000));
    for (const Case& c : cases) {
        SCOPED_TRACE(c.target);
        RemeshOptions options;
        options.target_vertex_count = c.target;
        options.random_seed = 1;
        const RemeshResult r = remesh(cylinder, options);
        const auto count = static_cast<std::int64_t>(r.mesh.n_vertices());
        EXPECT_LE(std::llabs(count - c.target), vertex_count_tolerance(c.target, Tuning{}.vertex_count_tolerance)) << count << " vertices";
        EXPECT_EQ(measure_topology(r.mesh).genus, 0);
        EXPECT_EQ(measure_topology(r.mesh).components, 1u);
        const MeshQuality q = measure_quality(r.mesh);
        EXPECT_LE(q.irregular_vertex_percent, c.max_irregular_percent);
        EXPECT_GE(q.min_angle_deg, c.min_angle_deg);
        EXPECT_GE(q.mean_min_angle_deg, c.min_mean_min_angle_deg);
    }
}
