// The star map and the relocation primitive: vertices move freely and stay exactly on M_O.
#include "esr/pipeline/local_ops.h"
#include "esr/io/mesh_io.h"
#include "esr/metrics/metrics.h"
#include "esr/pipeline/relocation.h"
#include "esr/metrics/triangle_tree.h"
#include "fixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <random>

using namespace esr;
using namespace esr::test;

namespace {

constexpr double kOnSurfaceTol = 1e-9;  // x(v) vs PN_f(b), relative to the bbox diagonal

// Everything the tracking needs, built from one mesh.
struct Reference {
    TriMesh original;
    Features features;
    std::unique_ptr<PnSurface> pn;
    std::unique_ptr<SurfaceMap> map;
    std::unique_ptr<WorkMesh> work;

    explicit Reference(TriMesh mesh, std::size_t lifetime = 0) : original(std::move(mesh))
    {
        features = detect_features(original, FeatureOptions{});
        pn = std::make_unique<PnSurface>(original, features);
        map = std::make_unique<SurfaceMap>(original, features, *pn,
                                           lifetime ? lifetime : original.n_faces() / 5 + 1, 7);
        work = std::make_unique<WorkMesh>(original, features, *pn);
    }
};

// Every vertex of M is at PN_f(b) of the face it reports, with valid barycentrics.
void expect_on_surface(const Reference& r)
{
    const double tol = kOnSurfaceTol * r.map->bbox_diagonal();
    for (auto v : r.work->mesh.vertices()) {
        const SurfacePoint& sp = r.work->surface(v);
        ASSERT_TRUE(sp.face.is_valid());
        ASSERT_LT(sp.face.idx(), static_cast<int>(r.original.n_faces()));
        EXPECT_NEAR(sp.bary[0] + sp.bary[1] + sp.bary[2], 1.0, 1e-12);
        for (double b : sp.bary) EXPECT_GE(b, 0.0);
        EXPECT_LE((r.work->mesh.point(v) - r.map->position(sp)).norm(), tol) << "vertex " << v.idx();
    }
}

// Random moves of every movable vertex, `passes` times; returns the move statistics.
MoveStats random_moves(Reference& r, int passes, double step_ratio, std::uint32_t seed,
                       const MoveOptions& options = {})
{
    MoveStats stats;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI), size(0.0, step_ratio);
    StarMap star;
    for (int pass = 0; pass < passes; ++pass)
        for (auto v : r.work->mesh.vertices()) {
            if (!build_star_map(*r.work, v, star)) continue;
            const double a = angle(rng), s = size(rng) * star.mean_radius;
            move_vertex(*r.work, *r.map, star, Eigen::Vector2d(s * std::cos(a), s * std::sin(a)), options, stats);
        }
    return stats;
}

// A 6 x 6 grid with ridges along y (z = 0.15 sin 6x), and fidelity thresholds so tight that
// moves across the ridges fail them.
TriangleSoup bumpy_grid()
{
    TriangleSoup s = grid(6, 6);
    for (auto& p : s.vertices) p[2] = 0.15 * std::sin(6.0 * p[0]);
    return s;
}

MoveOptions tight_fidelity()
{
    MoveOptions o;
    o.fidelity = FidelityThresholds::from_angles(0.02, 0.03);
    return o;
}

// The largest fidelity error of the faces around v.
double star_face_error(const LocalOps& ops, const TriMesh& m, TriMesh::VertexHandle v)
{
    double e = 0.0;
    for (auto f : m.vf_range(v)) e = std::max(e, ops.face_error(f));
    return e;
}

}  // namespace

TEST(StarMap, KeepsLengthsAndScalesAnglesToTwoPi)
{
    const Reference r(mesh_of(icosphere(2)));
    StarMap star;
    for (auto v : r.work->mesh.vertices()) {
        ASSERT_TRUE(build_star_map(*r.work, v, star));
        const int k = static_cast<int>(star.ring.size());
        EXPECT_EQ(k, static_cast<int>(r.work->mesh.valence(v)));
        for (int j = 0; j < k; ++j) {
            EXPECT_NEAR(star.p[j].norm(), (r.work->mesh.point(star.ring[j]) - r.work->mesh.point(v)).norm(), 1e-12);
            EXPECT_GT(orient2d(Eigen::Vector2d::Zero(), star.p[j], star.p[star.next(j)]), 0.0);
        }
        EXPECT_EQ(star.phi[0], 0.0);
    }
}

TEST(StarMap, PlanarStarIsARigidMotion)
{
    const Reference r(mesh_of(grid(4, 4)));
    StarMap star;
    const auto v = TriMesh::VertexHandle(12);  // interior, valence 6
    ASSERT_TRUE(build_star_map(*r.work, v, star));
    for (std::size_t i = 0; i < star.ring.size(); ++i)
        for (std::size_t j = 0; j < star.ring.size(); ++j)
            EXPECT_NEAR((star.p[i] - star.p[j]).norm(),
                        (r.work->mesh.point(star.ring[i]) - r.work->mesh.point(star.ring[j])).norm(), 1e-12);
}

TEST(StarMap, CurveAndCornerVertices)
{
    const Reference r(mesh_of(cube_grid(3)));
    StarMap star;
    for (auto v : r.work->mesh.vertices()) {
        const bool built = build_star_map(*r.work, v, star);
        switch (r.work->type(v)) {
        case VertexType::Corner: EXPECT_FALSE(built); break;
        case VertexType::Curve:
            ASSERT_TRUE(built);
            EXPECT_NEAR(star.phi[star.curve_forward], 0.0, 1e-15);
            EXPECT_NEAR(star.phi[star.curve_backward], M_PI, 1e-12);
            break;
        case VertexType::Smooth: EXPECT_TRUE(built); break;
        }
    }
}

TEST(StarMap, BoundaryFanSpansPi)
{
    const Reference r(mesh_of(grid(4, 4)));
    StarMap star;
    const auto v = TriMesh::VertexHandle(2);  // on the bottom edge
    ASSERT_EQ(r.work->type(v), VertexType::Curve);
    ASSERT_TRUE(build_star_map(*r.work, v, star));
    EXPECT_FALSE(star.closed);
    EXPECT_NEAR(star.phi.back(), M_PI, 1e-12);
}

TEST(Relocation, MoveOnAFlatGridStaysOnThePlaneAndKeepsDistances)
{
    Reference r(mesh_of(grid(4, 4)));
    StarMap star;
    const auto v = TriMesh::VertexHandle(12);
    ASSERT_TRUE(build_star_map(*r.work, v, star));
    MoveStats stats;
    const Eigen::Vector2d target(0.03, -0.05);
    ASSERT_EQ(move_vertex(*r.work, *r.map, star, target, MoveOptions{}, stats), MoveRefusal::None);
    const Vec3 x = r.work->mesh.point(v);
    EXPECT_NEAR(x[2], 0.0, 1e-15);
    // the flat star map is an isometry, and the lift is affine inside each original face
    for (std::size_t j = 0; j < star.ring.size(); ++j)
        EXPECT_NEAR((x - r.work->mesh.point(star.ring[j])).norm(), (target - star.p[j]).norm(), 1e-9);
    expect_on_surface(r);
}

TEST(Relocation, FoldingMovesAreRefusedAndCounted)
{
    Reference r(mesh_of(grid(4, 4)));
    StarMap star;
    const auto v = TriMesh::VertexHandle(12);
    ASSERT_TRUE(build_star_map(*r.work, v, star));
    const Vec3 before = r.work->mesh.point(v);
    MoveStats stats;
    MoveOptions no_backoff;
    no_backoff.max_halvings = 0;
    EXPECT_EQ(move_vertex(*r.work, *r.map, star, Eigen::Vector2d(5.0, 0.0), no_backoff, stats),
              MoveRefusal::OutsideKernel);
    EXPECT_EQ(stats.outside_kernel, 1u);
    EXPECT_EQ(r.work->mesh.point(v), before);
    // with the back-off (the target halved into the kernel) the same target is reached part of the way
    EXPECT_EQ(move_vertex(*r.work, *r.map, star, Eigen::Vector2d(1.0, 0.0), MoveOptions{}, stats), MoveRefusal::None);
    EXPECT_EQ(stats.backed_off, 1u);
}

TEST(Relocation, InadmissibleMovesAreRefused)
{
    // A bumpy surface with tight thresholds: moving a vertex across a ridge breaks E_smth.
    Reference r(mesh_of(bumpy_grid()));
    const MoveOptions tight = tight_fidelity();
    StarMap star;
    MoveStats stats;
    for (auto v : r.work->mesh.vertices()) {
        if (!build_star_map(*r.work, v, star)) continue;
        move_vertex(*r.work, *r.map, star, Eigen::Vector2d(0.3 * star.mean_radius, 0.0), tight, stats);
    }
    EXPECT_GT(stats.inadmissible, 0u);
    expect_on_surface(r);
}

TEST(Relocation, KeepMinAngleAboveAFloor)
{
    // Vertex 12 of the flat 4 x 4 grid: its star's smallest angle is 45 deg, and every step
    // lowers it (a small one a little, a long one a lot).
    Reference r(mesh_of(grid(4, 4)));
    const auto v = TriMesh::VertexHandle(12);
    auto star_min = [&] {
        double low = M_PI;
        for (auto f : r.work->mesh.vf_range(v)) {
            Vec3 x[3];
            int i = 0;
            for (auto w : r.work->mesh.fv_range(f)) x[i++] = r.work->mesh.point(w);
            low = std::min(low, min_triangle_angle(x[0], x[1], x[2]));
        }
        return low;
    };
    StarMap star;
    ASSERT_TRUE(build_star_map(*r.work, v, star));
    ASSERT_NEAR(star_min(), M_PI / 4.0, 1e-9);
    MoveOptions strict;
    strict.keep_min_angle = true;
    strict.refused_step_halvings = 0;
    MoveOptions floor = strict;
    floor.min_angle_floor_rad = 40.0 * M_PI / 180.0;
    MoveStats stats;
    const Eigen::Vector2d small(0.03 * star.mean_radius, 0.01 * star.mean_radius);
    const Eigen::Vector2d large(0.3 * star.mean_radius, 0.1 * star.mean_radius);
    EXPECT_EQ(move_vertex(*r.work, *r.map, star, small, strict, stats), MoveRefusal::NoGain);
    EXPECT_EQ(move_vertex(*r.work, *r.map, star, large, floor, stats), MoveRefusal::NoGain);
    EXPECT_NEAR(star_min(), M_PI / 4.0, 1e-9);  // refused moves change nothing
    EXPECT_EQ(move_vertex(*r.work, *r.map, star, small, floor, stats), MoveRefusal::None);
    EXPECT_LT(star_min(), M_PI / 4.0 - 1e-3);
    EXPECT_GE(star_min(), floor.min_angle_floor_rad);
}

TEST(Relocation, NoWorseMovesPassWhereTheStarAlreadyFails)
{
    // The bumpy grid at tight thresholds: most stars fail the fidelity test as they are, so no
    // move passes it; with the second try (its gap check out of the way) a move passes when no
    // face gets a worse error than the star's worst had, and never otherwise.
    Reference r(mesh_of(bumpy_grid()));
    const MoveOptions tight = tight_fidelity();
    MoveOptions relaxed = tight;
    relaxed.relaxed_gap_fraction = 1e9;
    LocalOps ops(*r.work, *r.map, tight.fidelity);
    auto worst_error = [&](TriMesh::VertexHandle v) { return star_face_error(ops, r.work->mesh, v); };
    StarMap star;
    MoveStats strict_stats, relaxed_stats;
    std::size_t passed = 0;
    for (auto v : r.work->mesh.vertices()) {
        if (!build_star_map(*r.work, v, star)) continue;
        const Eigen::Vector2d goal(0.0, 0.2 * star.mean_radius);  // along the ridges
        ASSERT_NE(move_vertex(*r.work, *r.map, star, goal, tight, strict_stats), MoveRefusal::None);
        const double before = worst_error(v);
        if (move_vertex(*r.work, *r.map, star, goal, relaxed, relaxed_stats) != MoveRefusal::None) continue;
        ++passed;
        EXPECT_GT(before, 1.0) << "vertex " << v.idx();
        EXPECT_LE(worst_error(v), before * (1.0 + 1e-9)) << "vertex " << v.idx();
    }
    EXPECT_EQ(strict_stats.moved, 0u);
    EXPECT_GT(passed, 0u);
    EXPECT_GT(relaxed_stats.inadmissible, 0u);  // the worse ones are still refused
    expect_on_surface(r);

    // With no room for the gap, a second try is kept only if the star's gap does not grow.
    Reference q(mesh_of(bumpy_grid()));
    relaxed.relaxed_gap_fraction = 1e-12;
    std::size_t kept = 0;
    for (auto v : q.work->mesh.vertices()) {
        if (!build_star_map(*q.work, v, star)) continue;
        const double before = star_gap(*q.work, *q.map, v);
        if (move_vertex(*q.work, *q.map, star, Eigen::Vector2d(0.0, 0.2 * star.mean_radius), relaxed,
                        relaxed_stats) != MoveRefusal::None)
            continue;
        ++kept;
        EXPECT_LE(star_gap(*q.work, *q.map, v), before * (1.0 + 1e-9)) << "vertex " << v.idx();
    }
    EXPECT_LT(kept, passed);
    expect_on_surface(q);
}

// Moves every vertex of a fresh bumpy grid by `step` (in units of its star's mean radius) under
// `options`; for each move that passes, calls check(v, before, after) with the star's worst face
// error before and after it.
template <class Check>
void move_each_vertex(const MoveOptions& options, const Eigen::Vector2d& step, Check check)
{
    Reference r(mesh_of(bumpy_grid()));
    LocalOps ops(*r.work, *r.map, options.fidelity);
    StarMap star;
    MoveStats stats;
    for (auto v : r.work->mesh.vertices()) {
        if (!build_star_map(*r.work, v, star)) continue;
        const double before = star_face_error(ops, r.work->mesh, v);
        if (move_vertex(*r.work, *r.map, star, step * star.mean_radius, options, stats) != MoveRefusal::None) continue;
        check(v, before, star_face_error(ops, r.work->mesh, v));
    }
    expect_on_surface(r);
}

TEST(Relocation, AWorseningToleranceLetsFailingStarsGetALittleWorse)
{
    // The same second try with MoveOptions::no_worse_tolerance: more moves pass than without,
    // and none leaves a face worse than (1 + tolerance) x the star's worst before (or than 1 +
    // tolerance where the star was admissible).
    std::size_t passed[2] = {0, 0};
    const double tolerances[2] = {0.0, 0.3};
    for (int i = 0; i < 2; ++i) {
        MoveOptions relaxed = tight_fidelity();
        relaxed.relaxed_gap_fraction = 1e9;
        relaxed.no_worse_tolerance = tolerances[i];
        move_each_vertex(relaxed, Eigen::Vector2d(0.0, 0.2), [&](TriMesh::VertexHandle v, double before, double after) {
            ++passed[i];
            EXPECT_LE(after, std::max(before, 1.0) * (1.0 + tolerances[i]) * (1.0 + 1e-9)) << "vertex " << v.idx();
        });
    }
    EXPECT_GT(passed[1], passed[0]);
}

TEST(Relocation, AWorseningToleranceLetsAdmissibleStarsGetALittleWorse)
{
    // At looser thresholds most of the bumpy grid's stars are admissible, and a long step across
    // the ridges makes one of their faces a little inadmissible: without a tolerance no such
    // move passes, with one some do (the thin parts of camel and feline), each within 1 + it.
    std::size_t worsened[2] = {0, 0};
    const double tolerances[2] = {0.0, 0.3};
    for (int i = 0; i < 2; ++i) {
        MoveOptions relaxed;
        relaxed.fidelity = FidelityThresholds::from_angles(0.4, 0.6);
        relaxed.relaxed_gap_fraction = 1e9;
        relaxed.no_worse_tolerance = tolerances[i];
        move_each_vertex(relaxed, Eigen::Vector2d(0.6, 0.0), [&](TriMesh::VertexHandle v, double before, double after) {
            EXPECT_LE(after, std::max(before, 1.0) * (1.0 + tolerances[i]) * (1.0 + 1e-9)) << "vertex " << v.idx();
            if (before <= 1.0 && after > 1.0) ++worsened[i];
        });
    }
    EXPECT_EQ(worsened[0], 0u);
    EXPECT_GT(worsened[1], 0u);
}

TEST(Relocation, ThousandsOfRandomMovesStayOnTheSphere)
{
    Reference r(mesh_of(icosphere(3)));
    const MoveStats stats = random_moves(r, 10, 0.5, 1);
    EXPECT_GT(stats.moved, 5000u);
    expect_on_surface(r);
    // and the PN surface is within its approximation error of the true sphere
    for (auto v : r.work->mesh.vertices()) EXPECT_NEAR(r.work->mesh.point(v).norm(), 1.0, 2e-3);
    EXPECT_GT(r.map->stats().patch_lifts, 0u);
    EXPECT_EQ(r.map->stats().patch_failures, 0u);
    EXPECT_TRUE(r.map->pool().lists_consistent());
}

TEST(Relocation, CurveVerticesStayOnTheirCurve)
{
    Reference r(mesh_of(cube_grid(5)));
    const MoveStats stats = random_moves(r, 10, 0.6, 2);
    EXPECT_GT(stats.moved, 1000u);
    expect_on_surface(r);
    std::size_t curve_vertices = 0;
    for (auto v : r.work->mesh.vertices()) {
        const Vec3& x = r.work->mesh.point(v);
        // a vertex on a cube edge has two coordinates in {0, 1}
        int on_faces = 0;
        for (int i = 0; i < 3; ++i) on_faces += std::abs(x[i]) < 1e-12 || std::abs(x[i] - 1.0) < 1e-12;
        if (r.work->type(v) == VertexType::Curve) {
            ++curve_vertices;
            EXPECT_GE(on_faces, 2) << "curve vertex " << v.idx() << " left its edge: " << x;
        } else if (r.work->type(v) == VertexType::Smooth) {
            EXPECT_GE(on_faces, 1) << "smooth vertex " << v.idx() << " left the cube";
        }
    }
    EXPECT_EQ(curve_vertices, 12u * 4u);
}

TEST(Relocation, BoundaryVerticesSlideAlongTheBoundary)
{
    Reference r(mesh_of(grid(6, 6)));
    random_moves(r, 10, 0.6, 3);
    expect_on_surface(r);
    for (auto v : r.work->mesh.vertices()) {
        if (r.work->type(v) != VertexType::Curve) continue;
        const Vec3& x = r.work->mesh.point(v);
        const double to_edge = std::min({std::abs(x[0]), std::abs(x[0] - 1), std::abs(x[1]), std::abs(x[1] - 1)});
        EXPECT_LT(to_edge, 1e-12);
    }
}

TEST(Relocation, TrackingOnTheCow)
{
    const std::string path = std::string(ESR_MODELS_DIR) + "/cow.off";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "no models";
    Reference r(read_mesh(path).mesh);
    // The cow's slivers make many of its own faces inadmissible at 20/30 degrees (the pipeline
    // refines them first); loose thresholds here let the test exercise the tracking itself.
    MoveOptions loose;
    loose.fidelity = FidelityThresholds::from_angles(1.2, 1.5);
    const MoveStats stats = random_moves(r, 5, 0.4, 4, loose);
    EXPECT_GT(stats.moved, 10000u);
    EXPECT_EQ(stats.patch_failed, 0u);
    expect_on_surface(r);
    // the PN surface stays near the flat original: no vertex drifts away from M_O
    const TriangleTree tree(r.original);
    for (auto v : r.work->mesh.vertices()) {
        const auto& x = r.work->mesh.point(v);
        const double d = std::sqrt(tree.nearest(Eigen::Vector3d(x[0], x[1], x[2])).squared_distance);
        EXPECT_LT(d, 5e-3 * r.map->bbox_diagonal()) << "vertex " << v.idx();
    }
    EXPECT_TRUE(r.map->pool().lists_consistent());
}

TEST(Relocation, CurveChordGapIsTheSagittaOfTheSkippedBoundaryVertices)
{
    // A 12-gon disk: one closed boundary curve of 12 edges (turns of 30 deg, no corners).
    Reference r(mesh_of(fan(12)));
    ASSERT_EQ(r.features.curves.size(), 1u);
    const FeatureCurve& curve = r.features.curves[0];
    const double edge = curve.arc_length[1], L = curve.length();
    auto point_at = [&](double s) { return r.map->position(r.map->point_on_curve(0, s)); };
    // the chord over two edges skips one boundary vertex at distance 1 - cos 30 deg from it
    const double sagitta = 1.0 - std::cos(M_PI / 6.0);
    for (double s0 : {0.0, 3.0 * edge, L - edge}) {  // the last one crosses the curve's start
        const double s1 = s0 + 2.0 * edge;
        EXPECT_NEAR(r.map->curve_chord_gap(0, s0, s1, point_at(s0), point_at(s1)), sagitta, 1e-9) << s0;
        // the same arc with its ends swapped
        EXPECT_NEAR(r.map->curve_chord_gap(0, s1, s0, point_at(s1), point_at(s0)), sagitta, 1e-9) << s0;
    }
    // within one edge nothing is skipped
    EXPECT_EQ(r.map->curve_chord_gap(0, 0.2 * edge, 0.9 * edge, point_at(0.2 * edge), point_at(0.9 * edge)), 0.0);
}

namespace {

// A star of k neighbours at `radius`, evenly spaced: the centre is its every target.
StarMap regular_star(int k, double radius = 1.0)
{
    StarMap s;
    for (int j = 0; j < k; ++j) {
        const double phi = 2 * M_PI * j / k;
        s.ring.push_back(TriMesh::VertexHandle(j));
        s.phi.push_back(phi);
        s.radius.push_back(radius);
        s.p.emplace_back(radius * std::cos(phi), radius * std::sin(phi));
    }
    s.mean_radius = radius;
    return s;
}

}  // namespace

TEST(RelocationTargets, RegularStarsAreFixedPoints)
{
    for (int k : {3, 5, 6, 7}) {
        const StarMap s = regular_star(k);
        Eigen::Vector2d t;
        ASSERT_TRUE(area_target(s, std::vector<double>(k, 1.0 / k), t));
        EXPECT_NEAR(t.norm(), 0.0, 1e-12);
        ASSERT_TRUE(angle_target(s, t));
        EXPECT_NEAR(t.norm(), 0.0, 1e-12);
        ASSERT_TRUE(centroid_target(s, t));
        EXPECT_NEAR(t.norm(), 0.0, 1e-12);
    }
}

TEST(RelocationTargets, CentroidTargetIsTheAreaWeightedCentroid)
{
    // the fan's triangles from any inner point decompose the star polygon, so their centroids
    // weighted by area average to the polygon's centroid: a regular hexagon's centre, wherever
    // the point sits
    StarMap s = regular_star(6);
    const Eigen::Vector2d offset(0.2, 0.1);
    for (auto& p : s.p) p -= offset;
    Eigen::Vector2d t;
    ASSERT_TRUE(centroid_target(s, t));
    EXPECT_NEAR((t + offset).norm(), 0.0, 1e-12);
    // curve vertices move along the x-axis only
    s.curve_forward = 0;
    s.curve_backward = 3;
    ASSERT_TRUE(centroid_target(s, t));
    EXPECT_EQ(t.y(), 0.0);
}

TEST(RelocationTargets, BestAngleTargetRaisesTheSumOfSmallestAngles)
{
    // the regular hexagon's centre is optimal: nothing beats it
    StarMap s = regular_star(6);
    Eigen::Vector2d t;
    EXPECT_FALSE(best_angle_target(s, t));
    // seen from an off-centre point, the target is closer to the centre and its star triangles'
    // smallest angles add up to more
    const Eigen::Vector2d offset(0.2, 0.1);
    for (auto& p : s.p) p -= offset;
    ASSERT_TRUE(best_angle_target(s, t));
    EXPECT_LT((t + offset).norm(), offset.norm());
    auto sum_at = [&](const Eigen::Vector2d& c) {
        double sum = 0.0;
        for (int j = 0; j < 6; ++j) {
            const Eigen::Vector2d& p = s.p[j];
            const Eigen::Vector2d& q = s.p[(j + 1) % 6];
            sum += min_triangle_angle(Vec3(c.x(), c.y(), 0), Vec3(p.x(), p.y(), 0), Vec3(q.x(), q.y(), 0));
        }
        return sum;
    };
    EXPECT_GT(sum_at(t), sum_at(Eigen::Vector2d::Zero()) + 1e-3);
    // curve vertices move along the x-axis only
    s.curve_forward = 0;
    s.curve_backward = 3;
    ASSERT_TRUE(best_angle_target(s, t));
    EXPECT_EQ(t.y(), 0.0);
}

TEST(RelocationTargets, AreaTargetOfATriangleIsTheBarycentricPoint)
{
    // k = 3: A_i / A is a barycentric weight, that of the vertex opposite edge (p_i, p_i+1)
    const StarMap s = regular_star(3);
    const std::vector<double> mu{0.5, 0.3, 0.2};
    Eigen::Vector2d t;
    ASSERT_TRUE(area_target(s, mu, t));
    const Eigen::Vector2d expected = mu[0] * s.p[2] + mu[1] * s.p[0] + mu[2] * s.p[1];
    EXPECT_NEAR((t - expected).norm(), 0.0, 1e-12);
}

TEST(RelocationTargets, AngleTargetPullsADisplacedCentreBack)
{
    // a regular hexagon seen from an off-centre point: the target is closer to the centre
    StarMap s = regular_star(6);
    const Eigen::Vector2d offset(0.2, 0.1);
    for (auto& p : s.p) p -= offset;  // the centre sits at offset in the hexagon's frame
    Eigen::Vector2d t;
    ASSERT_TRUE(angle_target(s, t));
    EXPECT_LT((t + offset).norm(), offset.norm());
    ASSERT_TRUE(area_target(s, std::vector<double>(6, 1.0 / 6), t));
    EXPECT_NEAR((t + offset).norm(), 0.0, 1e-12);  // uniform areas: exactly the centre
}

TEST(RelocationTargets, BestAngleTargetIsTheBestOfEveryNearbyPoint)
{
    // best_angle_target gives up on candidates that cannot win; the point it picks must still be
    // the first best of all of them, each scored in full, to the bit
    Reference r(mesh_of(jittered_grid(12, 0.03)));
    StarMap star;
    int compared = 0, found = 0;
    for (auto v : r.work->mesh.vertices()) {
        if (!build_star_map(*r.work, v, star)) continue;
        auto score = [&](const Eigen::Vector2d& c) {
            double smallest, sum;
            return star_angles(star, c, smallest, sum) ? sum : -1.0;
        };
        double best = score(Eigen::Vector2d::Zero()) + 1e-3;
        bool expected_found = false;
        Eigen::Vector2d expected(0.0, 0.0);
        for_each_nearby_point(star, {0.05, 0.15}, 6, [&](const Eigen::Vector2d& c) {
            const double s = score(c);
            if (s > best) {
                best = s;
                expected = c;
                expected_found = true;
            }
        });
        Eigen::Vector2d target(0.0, 0.0);
        ASSERT_EQ(best_angle_target(star, target), expected_found) << "vertex " << v.idx();
        if (expected_found) EXPECT_EQ(target, expected) << "vertex " << v.idx();
        ++compared;
        found += expected_found;
    }
    EXPECT_GT(compared, 100);
    EXPECT_GT(found, 20);  // the jitter leaves most stars improvable
}
