// End to end on meshes built in code (ALGORITHM.md §20): topology kept, counts reached,
// features kept, good triangles, determinism, cancellation.
#include "esr/pipeline/area_remeshing.h"
#include "esr/surface/features.h"
#include "esr/metrics/metrics.h"
#include "esr/pipeline/regularization.h"
#include "esr/pipeline/remesh.h"
#include "esr/pipeline/vertex_count.h"
#include "fixtures.h"
#include "pipeline_fixture.h"

#include <gtest/gtest.h>

#include <cstdio>

#include <cmath>

using namespace esr;
using namespace esr::test;

namespace {
RemeshOptions with_target(std::int64_t n)
{
    RemeshOptions o;
    o.target_vertex_count = n;
    return o;
}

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

void expect_same_topology(const TriMesh& a, const TriMesh& b)
{
    const Topology ta = measure_topology(a), tb = measure_topology(b);
    EXPECT_EQ(ta.components, tb.components);
    EXPECT_EQ(ta.boundary_loops, tb.boundary_loops);
    EXPECT_EQ(ta.genus, tb.genus);
}
}  // namespace

TEST(Remesh, SphereReachesTheCountWithGoodTriangles)
{
    const TriMesh sphere = mesh_of(icosphere(3));  // 642 vertices
    for (std::int64_t target : {300, 1500}) {
        SCOPED_TRACE(target);
        const RemeshResult r = remesh(sphere, with_target(target));
        expect_same_topology(sphere, r.mesh);
        EXPECT_NEAR(static_cast<double>(r.mesh.n_vertices()), static_cast<double>(target), 0.01 * target);
        const MeshQuality q = measure_quality(r.mesh);
        // measured 23-35 deg, 49.9-52 deg, 8-13 % (bounds leave a margin)
        EXPECT_GE(q.min_angle_deg, 20.0);
        EXPECT_GE(q.mean_min_angle_deg, 48.0);
        EXPECT_LE(q.irregular_vertex_percent, 16.0);
        for (auto v : r.mesh.vertices()) EXPECT_NEAR(r.mesh.point(v).norm(), 1.0, 5e-3);
    }
}

TEST(Remesh, DiskKeepsItsBoundaryAndCorners)
{
    const TriMesh disk = mesh_of(grid(8, 8));
    const RemeshResult r = remesh(disk, with_target(150));
    expect_same_topology(disk, r.mesh);
    // the four corners of the square are kept, every boundary vertex is on the square
    int corners = 0;
    for (auto v : r.mesh.vertices()) {
        const Vec3& x = r.mesh.point(v);
        EXPECT_NEAR(x[2], 0.0, 1e-12);
        if (r.mesh.is_boundary(v)) {
            const double d = std::min({std::abs(x[0]), std::abs(x[0] - 1), std::abs(x[1]), std::abs(x[1] - 1)});
            EXPECT_LT(d, 1e-12);
            corners += (std::abs(x[0]) < 1e-12 || std::abs(x[0] - 1) < 1e-12) &&
                       (std::abs(x[1]) < 1e-12 || std::abs(x[1] - 1) < 1e-12);
        }
    }
    EXPECT_EQ(corners, 4);
    EXPECT_GE(measure_quality(r.mesh).mean_min_angle_deg, 45.0);
}

TEST(Remesh, TheCornerAngleOptionDecidesWhichBoundaryTurnsAreCorners)
{
    const TriMesh disk = mesh_of(grid(8, 8));
    const auto corners_at = [&](double degrees) {
        RemeshOptions o;
        o.corner_angle_rad = degrees * kRadiansPerDegree;
        return detect_features(disk, feature_options(o, disk)).corner_count;
    };
    EXPECT_EQ(corners_at(45.0), 4u);   // the square's 90-degree turns
    EXPECT_EQ(corners_at(100.0), 2u);  // only the two corners with a single face stay
}

TEST(Remesh, CubeKeepsCreasesAndCorners)
{
    const TriMesh cube = mesh_of(cube_grid(4));
    const RemeshResult r = remesh(cube, with_target(400));
    expect_same_topology(cube, r.mesh);
    int corners = 0;
    for (auto v : r.mesh.vertices()) {
        const Vec3& x = r.mesh.point(v);
        int on = 0;
        for (int i = 0; i < 3; ++i) on += std::abs(x[i]) < 1e-12 || std::abs(x[i] - 1) < 1e-12;
        EXPECT_GE(on, 1) << "vertex off the cube";
        corners += on == 3;
    }
    EXPECT_EQ(corners, 8);
    // every edge whose faces meet at 90 degrees lies on a cube edge
    for (auto e : r.mesh.edges()) {
        const auto f0 = r.mesh.face_handle(r.mesh.halfedge_handle(e, 0));
        const auto f1 = r.mesh.face_handle(r.mesh.halfedge_handle(e, 1));
        const double c = face_normal(r.mesh, f0) | face_normal(r.mesh, f1);
        if (c > 0.5) continue;
        for (auto v : {r.mesh.from_vertex_handle(r.mesh.halfedge_handle(e, 0)), r.mesh.to_vertex_handle(r.mesh.halfedge_handle(e, 0))}) {
            const Vec3& x = r.mesh.point(v);
            int on = 0;
            for (int i = 0; i < 3; ++i) on += std::abs(x[i]) < 1e-12 || std::abs(x[i] - 1) < 1e-12;
            EXPECT_GE(on, 2);
        }
    }
}

TEST(Remesh, TorusKeepsItsGenus)
{
    const TriMesh t = mesh_of(torus(30, 12));
    const RemeshResult r = remesh(t, with_target(500));
    expect_same_topology(t, r.mesh);
    EXPECT_EQ(measure_topology(r.mesh).genus, 1);
    EXPECT_GE(measure_quality(r.mesh).mean_min_angle_deg, 45.0);
}

TEST(Remesh, LoneTetrahedronAndSeveralComponentsRemeshCleanly)
{
    const RemeshResult tet = remesh(mesh_of(tetrahedron()), with_target(60));
    expect_same_topology(mesh_of(tetrahedron()), tet.mesh);
    EXPECT_GE(tet.mesh.n_vertices(), 30u);

    TriangleSoup both = icosphere(2);
    const TriangleSoup small = icosphere(1);
    const auto offset = static_cast<std::int64_t>(both.vertices.size());
    for (const auto& p : small.vertices) both.vertices.push_back({1e-3 * p[0] + 5, 1e-3 * p[1], 1e-3 * p[2]});
    for (const auto& f : small.triangles) both.triangles.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
    const TriMesh two = mesh_of(both);
    const RemeshResult r = remesh(two, with_target(300));
    expect_same_topology(two, r.mesh);
}

TEST(Remesh, EqualSeedsGiveEqualResults)
{
    const TriMesh m = mesh_of(icosphere(3));
    const RemeshResult a = remesh(m, with_target(700));
    const RemeshResult b = remesh(m, with_target(700));
    ASSERT_EQ(a.mesh.n_vertices(), b.mesh.n_vertices());
    for (auto v : a.mesh.vertices()) EXPECT_EQ(a.mesh.point(v), b.mesh.point(v));
}

TEST(Remesh, CancellationStopsWithCancelled)
{
    struct StopAtStage2 : Progress {
        bool cancel_requested() override { return stage_ == Stage::AreaRemeshing; }
        void stage_begin(Stage s) override { stage_ = s; }
        Stage stage_ = Stage::Preparation;
    } stop;
    EXPECT_THROW(remesh(mesh_of(icosphere(3)), with_target(700), {}, {}, &stop), Cancelled);
}

TEST(Remesh, PreparationPollsForCancellationAsItGoes)
{
    // On 1.6 million faces preparation took 6 s, and it polled only at its end: a cancel
    // waited that long. Its steps now poll every few hundred elements.
    struct CountPolls : Progress {
        bool cancel_requested() override
        {
            polls_in_preparation += stage_ == Stage::Preparation;
            return false;
        }
        void stage_begin(Stage s) override { stage_ = s; }
        Stage stage_ = Stage::Preparation;
        int polls_in_preparation = 0;
    } count;
    remesh(mesh_of(icosphere(5)), with_target(2000), {}, {}, &count);  // 20,480 faces
    EXPECT_GT(count.polls_in_preparation, 100);

    struct StopAtOnce : Progress {
        bool cancel_requested() override { return ++polls > 0; }
        int polls = 0;
    } stop;
    try {
        remesh(mesh_of(icosphere(5)), with_target(2000), {}, {}, &stop);
        ADD_FAILURE() << "not cancelled";
    } catch (const Cancelled& e) {
        EXPECT_NE(std::string(e.what()).find("preparation"), std::string::npos) << e.what();
    }
    EXPECT_EQ(stop.polls, 1);
}

TEST(Remesh, CancellationInsideAParallelPassStopsEveryLane)
{
    // the second poll of stage 2 comes from inside lane 0 of its first relocation pass (every
    // 64 vertices), while lane 1 runs on its own thread: Cancelled must reach the caller
    struct StopInsideALane : Progress {
        bool cancel_requested() override { return stage_ == Stage::AreaRemeshing && ++polls_ == 2; }
        void stage_begin(Stage s) override { stage_ = s; }
        Stage stage_ = Stage::Preparation;
        int polls_ = 0;
    } stop;
    EXPECT_THROW(remesh(mesh_of(icosphere(5)), with_target(10000), {}, {}, &stop), Cancelled);
    EXPECT_EQ(stop.polls_, 2);
}

TEST(Remesh, BadOptionsAndTargetsAreInvalidInput)
{
    const TriMesh m = mesh_of(icosphere(1));
    RemeshOptions o = with_target(100);
    o.area_steps = 0;
    EXPECT_THROW(remesh(m, o), InvalidInputError);
    EXPECT_THROW(remesh(m, with_target(std::int64_t(1) << 40)), InvalidInputError);
}

TEST(Remesh, InputTooLargeForTheMachineIsRefusedBeforeWork)
{
    // 1 kB a face: 20 million faces on an 8 GB machine would swap or be killed (Blender with it)
    EXPECT_NO_THROW(check_memory(1600000, 50000, 8e9));
    try {
        check_memory(20000000, 50000, 8e9);
        ADD_FAILURE() << "not refused";
    } catch (const InvalidInputError& e) {
        EXPECT_NE(std::string(e.what()).find("20000000 faces needs about 20.1 GB, more than this machine's 8.0 GB"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_THROW(check_memory(1000, std::int64_t(1) << 40, 8e9), InvalidInputError);
}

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

TEST(AreaRemeshing, RelocationLanesAreIndependentAndCoverEveryMovableVertex)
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

TEST(AreaRemeshing, DelaunayPassEndsWithNoFlipLeftAndTheSameWithoutThreads)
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
        p.ctx->use_threads = threaded == 1;
        EXPECT_GT(delaunay_flip_pass(*p.ctx), 20u);
        const TriMesh& m = p.work->mesh;
        int left = 0;
        for (auto e : m.edges()) left += p.ops->flip(e, true, 1e-3) == OpRefusal::None;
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

TEST(AreaRemeshing, ThreadsChangeNothing)
{
    // the same passes with the lanes in parallel and one after the other: equal to the bit
    TriMesh input = mesh_of(icosphere(4));
    std::vector<Vec3> result[2];
    for (int threaded = 0; threaded < 2; ++threaded) {
        Pipeline p(input);
        SurfaceMap lane(p.original, p.features, *p.pn, 2 * p.original.n_faces() + 1, 7);
        p.ctx->lane_maps.push_back(&lane);
        p.ctx->use_threads = threaded == 1;
        area_based_remeshing(*p.ctx, 2, 2, Stage::AreaRemeshing);
        angle_based_smoothing(*p.ctx, 2, false, 0.0);
        EXPECT_GT(p.ctx->moves.moved, 4 * p.work->mesh.n_vertices());
        for (auto v : p.work->mesh.vertices()) result[threaded].push_back(p.work->mesh.point(v));
    }
    ASSERT_EQ(result[0].size(), result[1].size());
    for (std::size_t i = 0; i < result[0].size(); ++i) EXPECT_EQ(result[0][i], result[1][i]) << "vertex " << i;
}

TEST(AreaRemeshing, ImproveSliversRaisesTheSmallestAngleOnAFlatGrid)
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
    ASSERT_LT(before, 10.0 * M_PI / 180.0);
    EXPECT_GT(improve_slivers(*p.ctx, 20.0 * M_PI / 180.0, 3, 0.0), 0u);
    EXPECT_GT(smallest(), before + 10.0 * M_PI / 180.0);
    for (auto v : p.work->mesh.vertices()) EXPECT_NEAR(p.work->mesh.point(v)[2], 0.0, 1e-12);
}

TEST(AreaRemeshing, ValenceThreeVerticesAreCollapsed)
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

TEST(AreaRemeshing, EqualizesTriangleAreasOnAFlatSquare)
{
    // a grid with jittered interior vertices: area equalization lowers the spread of areas
    TriangleSoup s = grid(10, 10);
    for (std::size_t i = 0; i < s.vertices.size(); ++i) {
        auto& p = s.vertices[i];
        if (p[0] > 0 && p[0] < 1 && p[1] > 0 && p[1] < 1) {
            p[0] += 0.03 * std::sin(12.9898 * i);
            p[1] += 0.03 * std::cos(78.233 * i);
        }
    }
    Pipeline p(mesh_of(s));
    auto spread = [&] {
        double sum = 0, sq = 0;
        std::size_t n = 0;
        for (auto f : p.work->mesh.faces()) {
            const double a = p.work->mesh.calc_face_area(f);
            sum += a;
            sq += a * a;
            ++n;
        }
        const double mean = sum / n;
        return std::sqrt(sq / n - mean * mean) / mean;
    };
    const double before = spread();
    area_based_remeshing(*p.ctx, 5, 2, Stage::AreaRemeshing);
    EXPECT_LT(spread(), 0.7 * before);
}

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
