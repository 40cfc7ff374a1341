#include "esr/surface/features.h"
#include "esr/surface/pn_triangles.h"
#include "fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

using namespace esr;
using namespace esr::test;

namespace {
Bary random_bary(std::mt19937& rng)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double a = u(rng), b = u(rng);
    if (a + b > 1.0) {
        a = 1.0 - a;
        b = 1.0 - b;
    }
    return {a, b, 1.0 - a - b};
}

Vec3 flat_point(const TriMesh& m, TriMesh::FaceHandle f, const Bary& b)
{
    const auto c = face_corners(m, f);
    return b[0] * m.point(m.to_vertex_handle(c[0])) + b[1] * m.point(m.to_vertex_handle(c[1])) +
           b[2] * m.point(m.to_vertex_handle(c[2]));
}

// Largest |‖PN(centroid)‖ - 1| and |‖flat centroid‖ - 1| over the faces of an icosphere.
std::pair<double, double> sphere_errors(int level, PnOptions options = {})
{
    const TriMesh s = mesh_of(icosphere(level));
    const Features f = detect_features(s, FeatureOptions{});
    const PnSurface pn(s, f, options);
    double pn_err = 0.0, flat_err = 0.0;
    const Bary centre{1.0 / 3, 1.0 / 3, 1.0 / 3};
    for (auto face : s.faces()) {
        pn_err = std::max(pn_err, std::abs(pn.point(face, centre).norm() - 1.0));
        flat_err = std::max(flat_err, std::abs(flat_point(s, face, centre).norm() - 1.0));
    }
    return {pn_err, flat_err};
}
}  // namespace

TEST(PnTriangles, CornersReproducePointsAndNormals)
{
    const TriMesh s = mesh_of(icosphere(2));
    const Features f = detect_features(s, FeatureOptions{});
    const PnSurface pn(s, f);
    for (auto face : s.faces()) {
        const auto c = face_corners(s, face);
        for (int i = 0; i < 3; ++i) {
            Bary e{0, 0, 0};
            e[i] = 1.0;
            EXPECT_NEAR((pn.point(face, e) - s.point(s.to_vertex_handle(c[i]))).norm(), 0.0, 1e-15);
            EXPECT_NEAR((pn.normal(face, e) - f.corner_normal[c[i].idx()]).norm(), 0.0, 1e-12);
        }
    }
}

TEST(PnTriangles, FlatMeshReproducesItself)
{
    const TriMesh g = mesh_of(grid(5, 4, 2.0, 1.0, 0.25));
    const Features f = detect_features(g, FeatureOptions{});
    const PnSurface pn(g, f);
    std::mt19937 rng(3);
    for (auto face : g.faces())
        for (int k = 0; k < 10; ++k) {
            const Bary b = random_bary(rng);
            EXPECT_NEAR((pn.point(face, b) - flat_point(g, face, b)).norm(), 0.0, 1e-14);
            EXPECT_NEAR((pn.normal(face, b) - Vec3(0, 0, 1)).norm(), 0.0, 1e-14);
        }
}

TEST(PnTriangles, CloserToTheSphereThanFlatFacesAndConverging)
{
    PnOptions unclamped;
    unclamped.max_bulge_over_diagonal = std::numeric_limits<double>::infinity();
    const auto [pn2, flat2] = sphere_errors(2, unclamped);
    const auto [pn3, flat3] = sphere_errors(3, unclamped);
    EXPECT_LT(pn2, 0.1 * flat2);
    EXPECT_LT(pn3, 0.1 * flat3);
    EXPECT_LT(pn3, 0.25 * pn2);  // at least quadratic in the edge length
    // the default bulge clamp acts on this coarse sphere, but it stays closer than flat faces
    const auto [clamped2, flat2_again] = sphere_errors(2);
    EXPECT_LT(clamped2, 0.5 * flat2_again);
    const auto [clamped4, flat4] = sphere_errors(4);
    EXPECT_LT(clamped4, 0.1 * flat4);  // and is inactive once the mesh is fine
}

TEST(PnTriangles, AdjacentFacesAgreeOnTheirSharedEdge)
{
    const TriMesh s = mesh_of(icosphere(2));
    const Features f = detect_features(s, FeatureOptions{});
    const PnSurface pn(s, f);
    for (auto e : s.edges()) {
        const auto h = s.halfedge_handle(e, 0), o = s.halfedge_handle(e, 1);
        const auto a = s.from_vertex_handle(h), b = s.to_vertex_handle(h);
        auto on_edge = [&](TriMesh::FaceHandle face, double t) {
            Bary w{0, 0, 0};
            const auto c = face_corners(s, face);
            for (int i = 0; i < 3; ++i) {
                if (s.to_vertex_handle(c[i]) == a) w[i] = 1.0 - t;
                if (s.to_vertex_handle(c[i]) == b) w[i] = t;
            }
            return pn.point(face, w);
        };
        for (double t : {0.25, 0.5, 0.8})
            EXPECT_NEAR((on_edge(s.face_handle(h), t) - on_edge(s.face_handle(o), t)).norm(), 0.0, 1e-14);
    }
}

TEST(PnTriangles, FeatureEdgesStayStraight)
{
    const TriMesh cube = mesh_of(cube_grid(3));
    const Features f = detect_features(cube, FeatureOptions{});
    const PnSurface pn(cube, f);
    std::mt19937 rng(5);
    // every side is flat and its normals are sector normals: the PN surface is the cube itself
    for (auto face : cube.faces())
        for (int k = 0; k < 5; ++k) {
            const Bary b = random_bary(rng);
            EXPECT_NEAR((pn.point(face, b) - flat_point(cube, face, b)).norm(), 0.0, 1e-14);
        }
}

TEST(PnTriangles, ClampBaryRepairsRounding)
{
    const Bary b = clamp_bary({-1e-12, 0.5, 0.5 + 1e-12});
    EXPECT_EQ(b[0], 0.0);
    EXPECT_NEAR(b[0] + b[1] + b[2], 1.0, 1e-15);
}

// A constraint curve is no crease (docs/DESIGN.md#constraint-curves): the PN surface of a curved
// sheet with one across its middle is the surface without it, point for point and normal for
// normal, where a crease there would straighten the edges along it.
TEST(PnTriangles, ConstraintEdgesLeaveTheSurfaceAsItWas)
{
    TriangleSoup sheet = grid(6, 6);
    for (auto& x : sheet.vertices) x[2] = 0.3 * std::sin(3.0 * x[0]) * std::cos(2.0 * x[1]);
    const TriMesh m = mesh_of(sheet);
    std::vector<std::pair<int, int>> line;  // x = 1/2 from y = 1/6 to 5/6; vertex (i, j) is 7 j + i
    for (int j = 1; j < 5; ++j) line.emplace_back(7 * j + 3, 7 * (j + 1) + 3);
    const Features plain = detect_features(m, FeatureOptions{});
    const Features cut = detect_features(m, FeatureOptions{}, {}, nullptr, line);
    const Features crease = detect_features(m, FeatureOptions{}, line);
    const PnSurface a(m, plain), b(m, cut), c(m, crease);
    double crease_moved = 0.0;
    for (auto f : m.faces())
        for (const Bary& w : {Bary{1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0}, Bary{0.5, 0.5, 0.0}, Bary{0.1, 0.2, 0.7}}) {
            EXPECT_EQ(a.point(f, w), b.point(f, w));
            EXPECT_EQ(a.normal(f, w), b.normal(f, w));
            crease_moved = std::max(crease_moved, (a.point(f, w) - c.point(f, w)).norm());
        }
    EXPECT_GT(crease_moved, 1e-4);  // the test can tell a crease from a constraint
}
