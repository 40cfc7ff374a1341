#include "esr/surface/density.h"
#include "esr/core/errors.h"
#include "esr/metrics/metrics.h"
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
