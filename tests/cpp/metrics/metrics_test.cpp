#include "esr/metrics/metrics.h"
#include "esr/metrics/triangle_tree.h"
#include "fixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace esr;
using namespace esr::test;

namespace {
constexpr double kAngleTol = 1e-9;     // degrees; angles come from atan2 on exact inputs
constexpr double kSampledTol = 1e-12;  // distances between parallel planes are exact per sample
}  // namespace

TEST(Metrics, EquilateralTriangleHasSixtyDegrees)
{
    const MeshQuality q = measure_quality(mesh_of(equilateral_triangle()));
    EXPECT_NEAR(q.min_angle_deg, 60.0, kAngleTol);
    EXPECT_NEAR(q.max_angle_deg, 60.0, kAngleTol);
    EXPECT_NEAR(q.mean_min_angle_deg, 60.0, kAngleTol);
    EXPECT_EQ(q.percent_min_angle_below_30, 0.0);
}

TEST(Metrics, RightIsoscelesTriangleHas45And90)
{
    const MeshQuality q = measure_quality(mesh_of(single_triangle()));
    EXPECT_NEAR(q.min_angle_deg, 45.0, kAngleTol);
    EXPECT_NEAR(q.max_angle_deg, 90.0, kAngleTol);
    EXPECT_NEAR(q.mean_min_angle_deg, 45.0, kAngleTol);
}

TEST(Metrics, MeanMinAngleAndShareBelow30AreOverTriangles)
{
    // A 2x1 rectangle split in two: every triangle has angles atan(1/2), atan(2), 90.
    const MeshQuality q = measure_quality(mesh_of(grid(1, 1, 2.0, 1.0)));
    const double smallest = std::atan(0.5) * 180.0 / M_PI;  // 26.57 deg
    EXPECT_NEAR(q.min_angle_deg, smallest, kAngleTol);
    EXPECT_NEAR(q.mean_min_angle_deg, smallest, kAngleTol);
    EXPECT_EQ(q.percent_min_angle_below_30, 100.0);
}

TEST(Metrics, GridValencesCountedByHand)
{
    // 3x3 quads, 16 vertices. Interior (4): valence 6. Boundary non-corner (8): valence 4.
    // Corners: (0,0) and (3,3) lie on the diagonals, valence 3; the other two valence 2.
    const MeshQuality q = measure_quality(mesh_of(grid(3, 3)));
    EXPECT_EQ(q.vertex_count, 16u);
    EXPECT_EQ(q.boundary_vertex_count, 12u);
    EXPECT_EQ(q.irregular_vertex_count, 4u);
    EXPECT_DOUBLE_EQ(q.irregular_vertex_percent, 25.0);
    ASSERT_EQ(q.valence_histogram.size(), 7u);
    EXPECT_EQ(q.valence_histogram[2], 2u);
    EXPECT_EQ(q.valence_histogram[3], 2u);
    EXPECT_EQ(q.valence_histogram[4], 8u);
    EXPECT_EQ(q.valence_histogram[6], 4u);
}

TEST(Metrics, IcosphereHasTwelveValenceFiveVertices)
{
    for (int level : {0, 2}) {
        const MeshQuality q = measure_quality(mesh_of(icosphere(level)));
        EXPECT_EQ(q.irregular_vertex_count, 12u);
        EXPECT_EQ(q.valence_histogram[5], 12u);
        EXPECT_EQ(q.topology.genus, 0);
        EXPECT_EQ(q.topology.euler_characteristic, 2);
    }
    EXPECT_DOUBLE_EQ(measure_quality(mesh_of(icosphere(2))).irregular_vertex_percent, 100.0 * 12 / 162);
}

TEST(Metrics, RegularTorusIsFullyRegularGenusOne)
{
    const MeshQuality q = measure_quality(mesh_of(torus(12, 8)));
    EXPECT_EQ(q.irregular_vertex_count, 0u);
    EXPECT_EQ(q.topology.euler_characteristic, 0);
    EXPECT_EQ(q.topology.genus, 1);
    EXPECT_EQ(q.topology.components, 1u);
    EXPECT_EQ(q.topology.boundary_loops, 0u);
}

TEST(Metrics, TopologyOfDisksAndComponents)
{
    const Topology disk = measure_topology(mesh_of(grid(4, 3)));
    EXPECT_EQ(disk.components, 1u);
    EXPECT_EQ(disk.boundary_loops, 1u);
    EXPECT_EQ(disk.euler_characteristic, 1);
    EXPECT_EQ(disk.genus, 0);

    // A cube and a disjoint open fan: two components, one boundary loop, chi 2 + 1.
    TriangleSoup both = cube();
    const TriangleSoup f = fan(5);
    const auto offset = static_cast<std::int64_t>(both.vertices.size());
    for (const auto& p : f.vertices) both.vertices.push_back({p[0] + 5, p[1], p[2]});
    for (const auto& t : f.triangles) both.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    const Topology two = measure_topology(mesh_of(both));
    EXPECT_EQ(two.components, 2u);
    EXPECT_EQ(two.boundary_loops, 1u);
    EXPECT_EQ(two.euler_characteristic, 3);
    EXPECT_EQ(two.genus, 0);
}

TEST(Metrics, ClosestPointOnTriangleRegions)
{
    const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    EXPECT_TRUE(closest_point_on_triangle({0.2, 0.2, 1}, a, b, c).isApprox(Eigen::Vector3d(0.2, 0.2, 0)));
    EXPECT_TRUE(closest_point_on_triangle({-1, -1, 0}, a, b, c).isApprox(a));
    EXPECT_TRUE(closest_point_on_triangle({2, -1, 0}, a, b, c).isApprox(b));
    EXPECT_TRUE(closest_point_on_triangle({0.5, -1, 3}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0, 0)));
    EXPECT_TRUE(closest_point_on_triangle({1, 1, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
}

TEST(Metrics, TriangleTreeAgreesWithBruteForce)
{
    const TriMesh sphere = mesh_of(icosphere(3));
    const TriangleTree tree(sphere);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    for (int k = 0; k < 500; ++k) {
        const Eigen::Vector3d q(u(rng), u(rng), u(rng));
        double best = std::numeric_limits<double>::infinity();
        for (auto f : sphere.faces()) {
            auto fv = sphere.cfv_iter(f);
            auto p = [&](TriMesh::VertexHandle v) {
                const auto& x = sphere.point(v);
                return Eigen::Vector3d(x[0], x[1], x[2]);
            };
            const auto a = p(*fv++), b = p(*fv++), c = p(*fv);
            best = std::min(best, (closest_point_on_triangle(q, a, b, c) - q).squaredNorm());
        }
        EXPECT_NEAR(tree.nearest(q).squared_distance, best, 1e-15);
        // A bound that is too small must not change the answer.
        EXPECT_NEAR(tree.nearest(q, 0.25 * best).squared_distance, best, 1e-15);
    }
}

TEST(Metrics, SameSurfaceHasZeroDistance)
{
    const TriMesh m = mesh_of(icosphere(2));
    const SurfaceDistance d = surface_distance(m, m);
    EXPECT_LT(d.hausdorff, 1e-12);
    EXPECT_GE(d.forward_samples, 200000u);
}

TEST(Metrics, PlaneAgainstShiftedPlane)
{
    // Two unit squares 0.1 apart: every sample is exactly 0.1 from the other plane.
    const TriMesh a = mesh_of(grid(4, 4, 1.0, 1.0, 0.0));
    const TriMesh b = mesh_of(grid(7, 5, 1.0, 1.0, 0.1));
    DistanceOptions options;
    options.min_area_samples = 20000;
    const SurfaceDistance d = surface_distance(a, b, options);
    const double diag = std::sqrt(2.0);
    EXPECT_NEAR(d.reference_bbox_diagonal, diag, 1e-15);
    EXPECT_NEAR(d.hausdorff, 0.1 / diag, kSampledTol);
    EXPECT_NEAR(d.rms, 0.1 / diag, kSampledTol);
    EXPECT_NEAR(d.mean, 0.1 / diag, kSampledTol);
}

TEST(Metrics, HausdorffIsTwoSided)
{
    // B covers only half of A: from A the far edge is 0.5 away, from B nothing is.
    const TriMesh a = mesh_of(grid(4, 4, 1.0, 1.0));
    const TriMesh b = mesh_of(grid(2, 4, 0.5, 1.0));
    const SurfaceDistance d = surface_distance(a, b);
    EXPECT_NEAR(d.forward_max, 0.5 / std::sqrt(2.0), 1e-12);
    EXPECT_LT(d.backward_max, 1e-12);
    EXPECT_DOUBLE_EQ(d.hausdorff, d.forward_max);
    // the farthest sample of A is on its far edge, x = 1
    EXPECT_NEAR(d.forward_max_at[0], 1.0, 1e-12);
}

TEST(Angles, FastAtan2IsWithinTwoUlpOfLibm)
{
    // every octant, ratios near 0, 0.66 (the reduction's switch) and 1, and tiny / huge scales
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    double worst_ulp = 0.0;
    for (int i = 0; i < 200000; ++i) {
        double y = unit(rng), x = unit(rng);
        if (i % 5 == 1) y = x * (0.66 + 1e-3 * unit(rng));
        if (i % 5 == 2) y = x * (1.0 + 1e-9 * unit(rng));
        if (i % 5 == 3) y *= 1e-12;
        if (i % 7 == 0) {
            x *= 1e200;
            y *= 1e200;
        }
        const double exact = std::atan2(y, x), fast = fast_atan2(y, x);
        const double ulp = std::nextafter(std::fabs(exact), HUGE_VAL) - std::fabs(exact);
        worst_ulp = std::max(worst_ulp, std::fabs(fast - exact) / ulp);
    }
    EXPECT_LE(worst_ulp, 2.0);
}

TEST(Angles, FastAtan2AgreesAtZerosInfinitiesAndNan)
{
    const double inf = HUGE_VAL;
    const double cases[][2] = {{0.0, 1.0}, {0.0, -1.0}, {-0.0, -1.0}, {1.0, 0.0}, {-1.0, 0.0}, {0.0, 0.0},
                               {0.0, -0.0}, {1.0, 1.0}, {-1.0, -1.0}, {inf, 1.0}, {1.0, inf}, {inf, -inf}};
    for (const auto& c : cases) EXPECT_EQ(fast_atan2(c[0], c[1]), std::atan2(c[0], c[1])) << c[0] << ", " << c[1];
    EXPECT_TRUE(std::isnan(fast_atan2(std::nan(""), 1.0)));
    EXPECT_TRUE(std::isnan(fast_atan2(1.0, std::nan(""))));
}

TEST(Angles, MinTriangleAngleIsTheSmallestOfTheThree)
{
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int i = 0; i < 1000; ++i) {
        const Vec3 a(unit(rng), unit(rng), unit(rng)), b(unit(rng), unit(rng), unit(rng)), c(unit(rng), unit(rng), unit(rng));
        double angles[3];
        triangle_angles(a, b, c, angles);
        EXPECT_NEAR(min_triangle_angle(a, b, c), std::min({angles[0], angles[1], angles[2]}), 1e-12);
        EXPECT_NEAR(angles[0] + angles[1] + angles[2], M_PI, 1e-9);
    }
}
