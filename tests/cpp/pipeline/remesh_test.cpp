// The driver end to end on meshes built in code: topology kept, counts reached, features kept,
// good triangles, determinism, cancellation.
#include "esr/metrics/metrics.h"
#include "esr/pipeline/remesh.h"
#include "esr/surface/features.h"
#include "fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

using namespace esr;
using namespace esr::test;

namespace {
RemeshOptions with_target(std::int64_t n)
{
    RemeshOptions o;
    o.target_vertex_count = n;
    return o;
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
        o.corner_angle_rad = radians(degrees);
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

namespace {
// Distance from x to the segment (a, b).
double segment_distance(const Vec3& x, const Vec3& a, const Vec3& b)
{
    const double t = std::clamp(((x - a) | (b - a)) / (b - a).sqrnorm(), 0.0, 1.0);
    return (x - (a + t * (b - a))).norm();
}
}  // namespace

// A constraint loop (docs/DESIGN.md#constraint-curves): the square [0.25, 0.75]^2 on a 12 x 12
// grid. The result has edges along every constraint edge, no face with corners strictly inside
// and strictly outside, the loop's four corners as vertices, and a map whose corners read the
// island of their face.
TEST(Remesh, ConstraintLoopIsKeptAsEdgesAndNoFaceCrossesIt)
{
    const TriMesh g = mesh_of(grid(12, 12));  // vertex (i, j) is 13 j + i
    std::vector<std::pair<int, int>> loop;
    for (int k = 3; k < 9; ++k) {
        loop.emplace_back(13 * 3 + k, 13 * 3 + k + 1);  // bottom
        loop.emplace_back(13 * 9 + k, 13 * 9 + k + 1);  // top
        loop.emplace_back(13 * k + 3, 13 * (k + 1) + 3);  // left
        loop.emplace_back(13 * k + 9, 13 * (k + 1) + 9);  // right
    }
    const RemeshResult r = remesh(g, with_target(300), {}, {}, nullptr, {}, loop);
    const TriMesh& m = r.mesh;
    auto side = [](const Vec3& x) {  // -1 inside, 1 outside, 0 on the loop
        const double d = std::max(std::abs(x[0] - 0.5), std::abs(x[1] - 0.5)) - 0.25;
        return d < -1e-9 ? -1 : (d > 1e-9 ? 1 : 0);
    };
    for (auto f : m.faces()) {
        bool inside = false, outside = false;
        for (auto v : m.fv_range(f)) {
            inside |= side(m.point(v)) < 0;
            outside |= side(m.point(v)) > 0;
        }
        EXPECT_FALSE(inside && outside) << "face " << f.idx() << " crosses the loop";
    }
    for (const auto& [a, b] : loop)
        for (double t : {0.1, 0.5, 0.9}) {
            const Vec3 x = (1.0 - t) * g.point(TriMesh::VertexHandle(a)) + t * g.point(TriMesh::VertexHandle(b));
            double nearest = 1.0;
            for (auto e : m.edges()) {
                const auto h = m.halfedge_handle(e, 0);
                nearest = std::min(nearest, segment_distance(x, m.point(m.from_vertex_handle(h)), m.point(m.to_vertex_handle(h))));
            }
            EXPECT_LT(nearest, 1e-9) << "no result edge along the constraint edge (" << a << ", " << b << ")";
        }
    for (const Vec3 corner : {Vec3(0.25, 0.25, 0), Vec3(0.75, 0.25, 0), Vec3(0.75, 0.75, 0), Vec3(0.25, 0.75, 0)}) {
        double nearest = 1.0;
        for (auto v : m.vertices()) nearest = std::min(nearest, (m.point(v) - corner).norm());
        EXPECT_LT(nearest, 1e-12);
    }
    // the map: each face's corners and source on one island; corners at loop vertices differ by face
    std::vector<char> constraint(g.n_edges(), 0);
    for (const auto& [a, b] : loop)
        constraint[g.edge_handle(find_halfedge(g, TriMesh::VertexHandle(a), TriMesh::VertexHandle(b))).idx()] = 1;
    const std::vector<int> islands = face_islands(g, constraint);
    const int inner_island = islands[2 * (6 * 12 + 6)], outer_island = islands[0];  // cells (6, 6), (0, 0)
    ASSERT_NE(inner_island, outer_island);
    std::size_t differing = 0;
    for (auto f : m.faces()) {
        const int island = islands[r.map.face_source[f.idx()]];
        EXPECT_EQ(island, side(m.calc_face_centroid(f)) < 0 ? inner_island : outer_island) << "face " << f.idx();
        int k = 0;
        for (auto v : m.fv_range(f)) {
            EXPECT_EQ(islands[r.map.corner_face[f.idx()][k]], island) << "face " << f.idx() << " corner " << k;
            differing += r.map.corner_face[f.idx()][k] != r.map.vertex_face[v.idx()];
            ++k;
        }
    }
    EXPECT_GT(differing, 0u);
}
