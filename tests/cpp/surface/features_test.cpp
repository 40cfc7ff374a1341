#include "esr/core/errors.h"
#include "esr/surface/features.h"
#include "esr/io/mesh_io.h"
#include "esr/metrics/metrics.h"
#include "fixtures.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace esr;
using namespace esr::test;

namespace {
std::size_t count_type(const Features& f, VertexType t)
{
    std::size_t n = 0;
    for (auto x : f.vertex_type) n += x == t;
    return n;
}
}  // namespace

TEST(Features, CubeHasTwelveFeatureEdgesAndEightCorners)
{
    const TriMesh cube = mesh_of(esr::test::cube());
    const Features f = detect_features(cube, FeatureOptions{});
    EXPECT_EQ(f.feature_edge_count, 12u);  // the face diagonals are flat
    EXPECT_EQ(f.corner_count, 8u);
    EXPECT_EQ(f.curves.size(), 12u);
    for (const auto& c : f.curves) {
        EXPECT_FALSE(c.closed);
        EXPECT_NEAR(c.length(), 1.0, 1e-12);
    }
}

TEST(Features, CubeGridClassifiesCornersCurvesAndSmoothVertices)
{
    const int n = 4;
    const TriMesh cube = mesh_of(cube_grid(n));
    ASSERT_EQ(measure_topology(cube).genus, 0);
    const Features f = detect_features(cube, FeatureOptions{});
    EXPECT_EQ(f.feature_edge_count, 12u * n);
    EXPECT_EQ(count_type(f, VertexType::Corner), 8u);
    EXPECT_EQ(count_type(f, VertexType::Curve), 12u * (n - 1));
    EXPECT_EQ(count_type(f, VertexType::Smooth), 6u * (n - 1) * (n - 1));
    ASSERT_EQ(f.curves.size(), 12u);
    for (const auto& c : f.curves) {
        EXPECT_EQ(c.halfedges.size(), static_cast<std::size_t>(n));
        EXPECT_NEAR(c.length(), 1.0, 1e-12);
    }
}

TEST(Features, SectorNormalsAreTheSideNormalsAtACrease)
{
    const TriMesh cube = mesh_of(cube_grid(3));
    const Features f = detect_features(cube, FeatureOptions{});
    for (auto v : cube.vertices()) {
        for (auto h : cube.vih_range(v)) {
            if (!cube.face_handle(h).is_valid()) continue;
            const Vec3 expected = face_normal(cube, cube.face_handle(h));  // every side is flat
            EXPECT_NEAR((f.corner_normal[h.idx()] - expected).norm(), 0.0, 1e-12) << "vertex " << v.idx();
        }
    }
}

TEST(Features, IcosphereHasNoFeaturesAndRadialNormals)
{
    const TriMesh sphere = mesh_of(icosphere(3));
    const Features f = detect_features(sphere, FeatureOptions{});
    EXPECT_EQ(f.feature_edge_count, 0u);
    EXPECT_EQ(count_type(f, VertexType::Smooth), sphere.n_vertices());
    for (auto h : sphere.halfedges()) {
        const Vec3 radial = sphere.point(sphere.to_vertex_handle(h)).normalized();
        EXPECT_GT(f.corner_normal[h.idx()] | radial, std::cos(0.01));
    }
}

TEST(Features, FlatDiskHasCurveBoundaryAndCornersWhereItTurns)
{
    const TriMesh disk = mesh_of(grid(4, 3));
    const Features f = detect_features(disk, FeatureOptions{});
    EXPECT_EQ(f.feature_edge_count, 2u * (4 + 3));  // only the boundary
    EXPECT_EQ(count_type(f, VertexType::Corner), 4u);  // the rectangle's 90-degree turns
    EXPECT_EQ(count_type(f, VertexType::Curve), 2u * (4 + 3) - 4u);
    EXPECT_EQ(count_type(f, VertexType::Smooth), 3u * 2u);
    EXPECT_EQ(f.curves.size(), 4u);
}

TEST(Features, BoundaryCornersCanBeTurnedOff)
{
    const TriMesh disk = mesh_of(grid(4, 3));
    FeatureOptions smooth_boundary;
    smooth_boundary.boundary_corners = false;
    const Features f = detect_features(disk, smooth_boundary);
    // the two corners on the diagonal have two faces; the other two have one face (a spike)
    EXPECT_EQ(count_type(f, VertexType::Corner), 2u);
    EXPECT_EQ(f.curves.size(), 2u);
}

// A constraint curve is a curve of the feature machinery but no crease: across the middle of a
// curved sheet it makes curve vertices and corners where it ends, and leaves every normal as it
// was (docs/DESIGN.md#constraint-curves).
TEST(Features, ConstraintEdgesAreCurvesButChangeNoNormal)
{
    TriangleSoup sheet = grid(6, 6);
    for (auto& x : sheet.vertices) x[2] = 0.3 * std::sin(3.0 * x[0]) * std::cos(2.0 * x[1]);
    const TriMesh m = mesh_of(sheet);
    // the grid line x = 1/2 from (3, 1) to (3, 5): vertex (i, j) is 7 j + i
    std::vector<std::pair<int, int>> line;
    for (int j = 1; j < 5; ++j) line.emplace_back(7 * j + 3, 7 * (j + 1) + 3);
    const Features plain = detect_features(m, FeatureOptions{});
    const Features cut = detect_features(m, FeatureOptions{}, {}, nullptr, line);
    EXPECT_EQ(cut.feature_edge_count, plain.feature_edge_count + 4);
    for (const auto& [a, b] : line) {
        const auto e = m.edge_handle(find_halfedge(m, TriMesh::VertexHandle(a), TriMesh::VertexHandle(b)));
        EXPECT_TRUE(cut.is_feature(e));
        EXPECT_TRUE(cut.is_constraint_edge[e.idx()]);
        EXPECT_FALSE(cut.is_crease(e));
    }
    EXPECT_EQ(cut.type(TriMesh::VertexHandle(7 * 1 + 3)), VertexType::Corner);  // the ends
    EXPECT_EQ(cut.type(TriMesh::VertexHandle(7 * 5 + 3)), VertexType::Corner);
    for (int j = 2; j < 5; ++j) EXPECT_EQ(cut.type(TriMesh::VertexHandle(7 * j + 3)), VertexType::Curve);
    EXPECT_EQ(cut.curves.size(), plain.curves.size() + 1);
    ASSERT_EQ(cut.corner_normal.size(), plain.corner_normal.size());
    for (std::size_t h = 0; h < cut.corner_normal.size(); ++h) EXPECT_EQ(cut.corner_normal[h], plain.corner_normal[h]);
    EXPECT_EQ(cut.is_crease_edge, plain.is_feature_edge);
    try {
        detect_features(m, FeatureOptions{}, {}, nullptr, {{0, 24}});
        FAIL() << "no error";
    } catch (const InvalidInputError& e) {
        EXPECT_NE(std::string(e.what()).find("constraint edge (0, 24) is not an edge"), std::string::npos) << e.what();
    }
}

// A constraint curve that zig-zags along the input's edges (a staircase from (1, 1) to (6, 6) on
// an 8 x 8 grid, a right angle at every step) turns at every vertex by its own edges, but not at
// the scale of the result: measured over a span its only corners are its ends.
TEST(Features, ZigZagConstraintCurvesTurnAtTheResultsScale)
{
    const TriMesh m = mesh_of(grid(8, 8));  // vertex (i, j) is 9 j + i, spacing 1/8
    std::vector<std::pair<int, int>> stairs;
    for (int k = 1; k < 6; ++k) {
        stairs.emplace_back(9 * k + k, 9 * k + k + 1);            // (k, k) to (k + 1, k)
        stairs.emplace_back(9 * k + k + 1, 9 * (k + 1) + k + 1);  // to (k + 1, k + 1)
    }
    FeatureOptions edge_rule, span_rule;
    span_rule.constraint_turn_span = 3.0 / 8.0;
    const std::size_t boundary_corners = detect_features(m, edge_rule).corner_count;  // the square's 4
    EXPECT_EQ(detect_features(m, edge_rule, {}, nullptr, stairs).corner_count, boundary_corners + 2 + 9);
    const Features f = detect_features(m, span_rule, {}, nullptr, stairs);
    EXPECT_EQ(f.corner_count, boundary_corners + 2);
    EXPECT_EQ(f.type(TriMesh::VertexHandle(9 * 1 + 1)), VertexType::Corner);
    EXPECT_EQ(f.type(TriMesh::VertexHandle(9 * 6 + 6)), VertexType::Corner);
    EXPECT_EQ(f.type(TriMesh::VertexHandle(9 * 3 + 4)), VertexType::Curve);
}

TEST(Features, ClosedBoundaryWithoutCornersIsOneClosedCurve)
{
    // An open fan is a disk whose boundary is a regular polygon: turns of 360/12 = 30 degrees.
    const TriMesh disk = mesh_of(fan(12));
    const Features f = detect_features(disk, FeatureOptions{});
    EXPECT_EQ(f.corner_count, 0u);
    ASSERT_EQ(f.curves.size(), 1u);
    EXPECT_TRUE(f.curves[0].closed);
    EXPECT_EQ(f.curves[0].halfedges.size(), 12u);
}

TEST(Features, MarkedEdgesAreFeaturesAndBadPairsAreNamed)
{
    const TriMesh disk = mesh_of(grid(4, 4));
    // vertex 6 = (1,1) and 12 = (2,2) share a diagonal edge
    const Features f = detect_features(disk, FeatureOptions{}, {{6, 12}});
    EXPECT_EQ(f.feature_edge_count, 16u + 1u);
    try {
        detect_features(disk, FeatureOptions{}, {{0, 24}});
        FAIL() << "no error";
    } catch (const InvalidInputError& e) {
        EXPECT_NE(std::string(e.what()).find("(0, 24) is not an edge"), std::string::npos) << e.what();
    }
    EXPECT_THROW(detect_features(disk, FeatureOptions{}, {{0, 99}}), InvalidInputError);
}

TEST(Features, DihedralThresholdIsRespected)
{
    // A roof: two planes meeting at 180 - 40 = 140 degrees dihedral (normals 40 degrees apart).
    TriangleSoup s = grid(2, 2);
    const double lift = std::tan(20.0 * M_PI / 180.0) * 0.5;
    for (auto& p : s.vertices) p[2] = lift * (1.0 - std::abs(2.0 * p[0] - 1.0));  // ridge at x = 0.5
    const TriMesh roof = mesh_of(s);
    FeatureOptions strict;
    strict.feature_angle_rad = 30.0 * M_PI / 180.0;
    FeatureOptions loose;
    loose.feature_angle_rad = 50.0 * M_PI / 180.0;
    EXPECT_EQ(detect_features(roof, strict).feature_edge_count, 8u + 2u);  // boundary + ridge
    EXPECT_EQ(detect_features(roof, loose).feature_edge_count, 8u);
}

TEST(Features, OneCreaseOfANarrowWedgeIsDropped)
{
    // a thin face (v, b, a) with 10 deg at v between two creases v-a and v-b (its neighbours
    // stand up steeply); marked edges are never dropped
    TriangleSoup s;
    const double t = std::tan(5.0 * M_PI / 180.0);
    s.vertices = {{0, 0, 0}, {1, t, 0}, {1, -t, 0}, {0.5, 0.4, 0.8}, {0.5, -0.4, 0.8}};
    s.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 4, 2}};
    const TriMesh m = mesh_of(s);
    FeatureOptions o;
    o.max_noise_chain_edges = 0;  // the one-edge creases would be noise otherwise
    auto is_crease = [&](const Features& f, int a, int b) {
        return f.is_feature(m.edge_handle(find_halfedge(m, TriMesh::VertexHandle(a), TriMesh::VertexHandle(b))));
    };
    o.min_wedge_angle_rad = 0.0;
    const Features kept = detect_features(m, o);
    EXPECT_TRUE(is_crease(kept, 0, 1));
    EXPECT_TRUE(is_crease(kept, 0, 2));
    o.min_wedge_angle_rad = 15.0 * M_PI / 180.0;
    const Features dropped = detect_features(m, o);
    EXPECT_NE(is_crease(dropped, 0, 1), is_crease(dropped, 0, 2));  // exactly one stays
    const Features marked = detect_features(m, o, {{0, 1}, {0, 2}});
    EXPECT_TRUE(is_crease(marked, 0, 1));
    EXPECT_TRUE(is_crease(marked, 0, 2));
}

TEST(Features, CreasesTouchingTheBoundaryAreNeverIsolated)
{
    // the roof's ridge runs from boundary to boundary: kept however long the isolated limit
    TriangleSoup s = grid(2, 2);
    const double lift = std::tan(40.0 * M_PI / 180.0) * 0.5;
    for (auto& p : s.vertices) p[2] = lift * (1.0 - std::abs(2.0 * p[0] - 1.0));
    FeatureOptions o;
    o.min_isolated_crease_length = 100.0;
    EXPECT_EQ(detect_features(mesh_of(s), o).feature_edge_count, 8u + 2u);  // boundary + ridge
}

namespace {
// A closed cone: apex, a ring of 16 vertices at height 0 and radius `radius`, and a base
// centre. The apex is a smooth vertex (its lateral edges bend by under 60 deg); the base ring
// is a crease.
TriangleSoup closed_cone(double radius)
{
    TriangleSoup s;
    s.vertices.push_back({0, 0, 1});  // apex
    const int n = 16;
    for (int k = 0; k < n; ++k)
        s.vertices.push_back({radius * std::cos(2 * M_PI * k / n), radius * std::sin(2 * M_PI * k / n), 0});
    s.vertices.push_back({0, 0, 0});  // base centre
    for (int k = 0; k < n; ++k) {
        s.triangles.push_back({0, 1 + k, 1 + (k + 1) % n});
        s.triangles.push_back({n + 1, 1 + (k + 1) % n, 1 + k});
    }
    return s;
}
}  // namespace

TEST(Features, OfTwoConeTipsCloseTogetherOnlyTheSharperStays)
{
    // two sharp cones side by side, their apexes (0 and 18) 0.1 apart, the second a little
    // blunter: with a spacing of 0.2 only the first stays a corner, with 0.05 both do
    TriangleSoup s = closed_cone(0.4);
    TriangleSoup t = closed_cone(0.45);
    const int offset = static_cast<int>(s.vertices.size());
    for (auto p : t.vertices) s.vertices.push_back({p[0] + 0.1, p[1], p[2]});
    for (auto f : t.triangles) s.triangles.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
    const TriMesh m = mesh_of(s);
    ASSERT_GT(angle_deficit(m, TriMesh::VertexHandle(0)), angle_deficit(m, TriMesh::VertexHandle(offset)));
    FeatureOptions o;
    o.min_cone_tip_spacing = 0.05;
    Features f = detect_features(m, o);
    EXPECT_EQ(f.type(TriMesh::VertexHandle(0)), VertexType::Corner);
    EXPECT_EQ(f.type(TriMesh::VertexHandle(offset)), VertexType::Corner);
    const std::size_t both = f.corner_count;
    o.min_cone_tip_spacing = 0.2;
    f = detect_features(m, o);
    EXPECT_EQ(f.type(TriMesh::VertexHandle(0)), VertexType::Corner);
    EXPECT_EQ(f.type(TriMesh::VertexHandle(offset)), VertexType::Smooth);
    EXPECT_EQ(f.corner_count, both - 1);
}

TEST(Features, TheTipOfASharpConeIsACorner)
{
    // radius 0.4 at height 1: apex face angles about 8.9 deg, deficit about 218 deg
    const TriMesh sharp = mesh_of(closed_cone(0.4));
    EXPECT_GT(angle_deficit(sharp, TriMesh::VertexHandle(0)), M_PI);
    const Features f = detect_features(sharp, FeatureOptions{});
    EXPECT_EQ(f.type(TriMesh::VertexHandle(0)), VertexType::Corner);
    EXPECT_EQ(f.type(TriMesh::VertexHandle(17)), VertexType::Smooth);  // the flat base centre
    FeatureOptions off;
    off.cone_deficit_rad = 0.0;
    EXPECT_EQ(detect_features(sharp, off).type(TriMesh::VertexHandle(0)), VertexType::Smooth);
    // radius 4: a blunt cone, deficit about 17 deg, stays smooth
    const TriMesh blunt = mesh_of(closed_cone(4.0));
    EXPECT_LT(angle_deficit(blunt, TriMesh::VertexHandle(0)), 0.5 * M_PI);
    EXPECT_EQ(detect_features(blunt, FeatureOptions{}).type(TriMesh::VertexHandle(0)), VertexType::Smooth);
}
