#include "esr/surface/density.h"
#include "esr/core/errors.h"
#include "esr/metrics/metrics.h"
#include "esr/pipeline/relocation.h"
#include "fixtures.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace esr;
using namespace esr::test;

TEST(Density, CurvatureOfSpherePlaneAndCylinder)
{
    const TriMesh sphere = mesh_of(icosphere(4));
    const Curvature ks = discrete_curvature(sphere);
    // Dyn et al. use a third of the incident area: biased by up to ~15% where the icosphere's
    // triangles are uneven, exact on average
    double k_sum = 0, h_sum = 0;
    for (auto v : sphere.vertices()) {
        EXPECT_NEAR(ks.gaussian[v.idx()], 1.0, 0.2);
        EXPECT_NEAR(ks.mean_abs[v.idx()], 1.0, 0.2);
        k_sum += ks.gaussian[v.idx()];
        h_sum += ks.mean_abs[v.idx()];
    }
    EXPECT_NEAR(k_sum / sphere.n_vertices(), 1.0, 0.05);
    EXPECT_NEAR(h_sum / sphere.n_vertices(), 1.0, 0.05);
    const TriMesh plane = mesh_of(grid(6, 6));
    const Curvature kp = discrete_curvature(plane);
    for (auto v : plane.vertices()) {
        EXPECT_NEAR(kp.gaussian[v.idx()], 0.0, 1e-9);
        EXPECT_NEAR(kp.mean_abs[v.idx()], 0.0, 1e-9);
    }
    // a cylinder of radius 0.5: K = 0, |H| = 1 / (2R) = 1 (interior rows only)
    TriangleSoup s = grid(40, 8, 1.0, 1.0);
    for (auto& p : s.vertices) {
        const double a = 2 * M_PI * p[0];
        p = {0.5 * std::cos(a), 0.5 * std::sin(a), p[1]};
    }
    // weld the seam x = 0 with x = 1
    for (auto& t : s.triangles)
        for (auto& i : t)
            if (i % 41 == 40) i -= 40;
    const TriMesh cyl = mesh_of(s);
    const Curvature kc = discrete_curvature(cyl);
    for (auto v : cyl.vertices()) {
        if (cyl.is_boundary(v)) continue;
        EXPECT_NEAR(kc.gaussian[v.idx()], 0.0, 1e-6);
        EXPECT_NEAR(kc.mean_abs[v.idx()], 1.0, 0.02);
    }
}

TEST(Density, UniformWithoutContrastAndPaintedWeightsScaleTheArea)
{
    const TriMesh plane = mesh_of(grid(4, 4));
    const Features f = detect_features(plane, FeatureOptions{});
    const Density uniform(plane, f, DensityOptions{});
    EXPECT_TRUE(uniform.uniform());
    std::vector<double> w(plane.n_vertices(), 0.0);
    w[12] = 1.0;
    w[13] = 0.5;
    DensityOptions o;
    o.painted_density_ratio = 4.0;
    const Density painted(plane, f, o, w);
    EXPECT_FALSE(painted.uniform());
    EXPECT_DOUBLE_EQ(painted.vertex_value(TriMesh::VertexHandle(12)) / painted.vertex_value(TriMesh::VertexHandle(0)), 0.25);
    EXPECT_DOUBLE_EQ(painted.vertex_value(TriMesh::VertexHandle(13)) / painted.vertex_value(TriMesh::VertexHandle(0)), 0.5);
    w[3] = 1.5;
    EXPECT_THROW(Density(plane, f, o, w), InvalidInputError);  // 1.5 is outside [0, 1]
    EXPECT_THROW(Density(plane, f, o, std::vector<double>(3, 0.0)), InvalidInputError);
}

TEST(Density, ContrastMakesCurvedRegionsSmaller)
{
    // an ellipsoid: the tips are more curved than the waist
    TriangleSoup s = icosphere(3);
    for (auto& p : s.vertices) p[0] *= 3.0;
    const TriMesh m = mesh_of(s);
    const Features f = detect_features(m, FeatureOptions{});
    DensityOptions o;
    o.contrast = 1.0;
    const Density d(m, f, o);
    double tip = 0, waist = 0;
    for (auto v : m.vertices()) {
        if (std::abs(m.point(v)[0]) > 2.9) tip = d.vertex_value(v);
        if (std::abs(m.point(v)[0]) < 0.05) waist = d.vertex_value(v);
    }
    EXPECT_LT(tip, 0.5 * waist);
}

namespace {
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
    // k = 3: A_i / A is the barycentric weight of the vertex opposite edge (p_i, p_i+1)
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
