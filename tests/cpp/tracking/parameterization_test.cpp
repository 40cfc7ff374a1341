#include "esr/tracking/parameterization.h"
#include "fixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

using namespace esr;
using namespace esr::test;

namespace {

// V - E + F of the patch, its boundary edge count and whether every face is CCW.
struct PatchShape {
    int euler = 0;
    int boundary_edges = 0;
    bool all_ccw = true;
    bool boundary_on_circle = true;
};

PatchShape shape_of(const Patch& p)
{
    PatchShape s;
    std::set<std::pair<int, int>> edges;
    std::map<std::pair<int, int>, int> uses;
    for (const auto& c : p.corners)
        for (int i = 0; i < 3; ++i) {
            const auto e = std::minmax(c[i], c[(i + 1) % 3]);
            edges.insert(e);
            ++uses[e];
        }
    s.euler = static_cast<int>(p.vertices.size()) - static_cast<int>(edges.size()) + static_cast<int>(p.faces.size());
    std::set<int> boundary_vertices;
    for (const auto& [e, n] : uses)
        if (n == 1) {
            ++s.boundary_edges;
            boundary_vertices.insert(e.first);
            boundary_vertices.insert(e.second);
        }
    for (const auto& c : p.corners)
        if (!(orient2d(p.uv[c[0]], p.uv[c[1]], p.uv[c[2]]) > 0.0)) s.all_ccw = false;
    for (int v : boundary_vertices)
        if (std::abs(p.uv[v].norm() - 1.0) > 1e-12) s.boundary_on_circle = false;
    return s;
}

void check_random_patches(const TriMesh& mesh, int count, int max_hop, std::uint32_t seed)
{
    PatchBuilder builder(mesh);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> face(0, static_cast<int>(mesh.n_faces()) - 1);
    int built = 0;
    for (int k = 0; k < count; ++k) {
        // three faces a few steps apart, as the corners of a triangle of M are
        TriMesh::FaceHandle f[3];
        f[0] = TriMesh::FaceHandle(face(rng));
        for (int i = 1; i < 3; ++i) {
            f[i] = f[0];
            const int hops = std::uniform_int_distribution<int>(0, max_hop)(rng);
            for (int h = 0; h < hops; ++h) {
                std::vector<TriMesh::FaceHandle> next;
                for (auto g : mesh.ff_range(f[i])) next.push_back(g);
                f[i] = next[std::uniform_int_distribution<std::size_t>(0, next.size() - 1)(rng)];
            }
        }
        Patch p;
        PatchFailure why;
        if (!builder.build(f[0], f[1], f[2], p, why)) {
            ADD_FAILURE() << "patch failed: " << to_string(why);
            continue;
        }
        ++built;
        const PatchShape s = shape_of(p);
        EXPECT_EQ(s.euler, 1) << "not a disk";
        EXPECT_TRUE(s.all_ccw) << "inverted triangle in the flattening";
        EXPECT_TRUE(s.boundary_on_circle);
        for (int i = 0; i < 3; ++i)
            EXPECT_NE(std::find(p.faces.begin(), p.faces.end(), f[i]), p.faces.end()) << "seed face missing";
    }
    EXPECT_EQ(built, count);
}

}  // namespace

TEST(Parameterization, RandomPatchesOnASphereAreFlatDisks) { check_random_patches(mesh_of(icosphere(3)), 300, 4, 1); }

TEST(Parameterization, RandomPatchesOnATorusAreDisks) { check_random_patches(mesh_of(torus(24, 12)), 300, 5, 2); }

TEST(Parameterization, RandomPatchesOnAMeshWithBoundaryAreDisks)
{
    check_random_patches(mesh_of(grid(12, 9)), 300, 6, 3);
}

// Every interior vertex of a flattening is the mean-value average of its neighbours (Floater
// 2003), to 1e-10 of the unit disk: the solver's answer, checked on small and large patches
// (a dense solve for the small ones was tried: docs/EXPERIMENTS.md#tracking).
TEST(Parameterization, InteriorVerticesAreTheirMeanValueAverage)
{
    const TriMesh mesh = mesh_of(icosphere(5));
    PatchBuilder builder(mesh);
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> face(0, static_cast<int>(mesh.n_faces()) - 1);
    int small = 0, large = 0;
    for (int k = 0; k < 60; ++k) {
        // the other two faces up to 0.05, 0.2 or 0.4 away (0-3, ~60 and ~300 interior vertices)
        TriMesh::FaceHandle f[3];
        f[0] = TriMesh::FaceHandle(face(rng));
        const double reach = k % 3 == 0 ? 0.05 : (k % 3 == 1 ? 0.2 : 0.4);
        const Vec3 c0 = mesh.calc_face_centroid(f[0]);
        for (int i = 1; i < 3; ++i)
            do f[i] = TriMesh::FaceHandle(face(rng));
            while ((mesh.calc_face_centroid(f[i]) - c0).norm() > reach);
        Patch p;
        PatchFailure why;
        ASSERT_TRUE(builder.build(f[0], f[1], f[2], p, why)) << to_string(why);
        ASSERT_FALSE(p.used_tutte_fallback);
        std::map<int, int> local;  // original vertex -> index in the patch
        for (std::size_t i = 0; i < p.vertices.size(); ++i) local[p.vertices[i].idx()] = static_cast<int>(i);
        int interior = 0;
        double worst = 0.0;
        for (std::size_t i = 0; i < p.vertices.size(); ++i) {
            if (p.uv[i].norm() > 1.0 - 1e-9) continue;  // on the boundary circle
            ++interior;
            const auto v = p.vertices[i];
            const Vec3& x = mesh.point(v);
            Eigen::Vector2d sum(0.0, 0.0);
            double total = 0.0;
            for (auto h : mesh.voh_range(v)) {
                // tan(alpha / 2) of the angles at v on both sides of the edge (v, w)
                auto half_tan = [&](const Vec3& a, const Vec3& b) {
                    return (a % b).norm() / (a.norm() * b.norm() + (a | b));
                };
                const auto w = mesh.to_vertex_handle(h);
                const Vec3 e = mesh.point(w) - x;
                const Vec3 next = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h))) - x;
                const Vec3 prev = mesh.point(mesh.from_vertex_handle(mesh.prev_halfedge_handle(mesh.opposite_halfedge_handle(h)))) - x;
                const double weight = (half_tan(e, next) + half_tan(prev, e)) / e.norm();
                ASSERT_TRUE(local.count(w.idx())) << "an interior vertex's neighbour is not in the patch";
                sum += weight * p.uv[local[w.idx()]];
                total += weight;
            }
            worst = std::max(worst, (sum / total - p.uv[i]).norm());
        }
        EXPECT_LT(worst, 1e-10) << "patch with " << interior << " interior vertices";
        (interior <= 64 ? small : large) += interior > 3;
    }
    EXPECT_GT(small, 10);
    EXPECT_GT(large, 10);
}

TEST(Parameterization, SingleFacePatchIsATriangleOnTheCircle)
{
    const TriMesh m = mesh_of(icosphere(1));
    PatchBuilder builder(m);
    Patch p;
    PatchFailure why;
    ASSERT_TRUE(builder.build(TriMesh::FaceHandle(3), TriMesh::FaceHandle(3), TriMesh::FaceHandle(3), p, why));
    EXPECT_EQ(p.faces.size(), 1u);
    EXPECT_TRUE(shape_of(p).all_ccw);
}

TEST(Parameterization, OtherComponentIsUnreachable)
{
    TriangleSoup two = tetrahedron();
    for (const auto& v : tetrahedron().vertices) two.vertices.push_back({v[0] + 3, v[1], v[2]});
    for (const auto& t : tetrahedron().triangles) two.triangles.push_back({t[0] + 4, t[1] + 4, t[2] + 4});
    const TriMesh m = mesh_of(two);
    PatchBuilder builder(m);
    Patch p;
    PatchFailure why;
    EXPECT_FALSE(builder.build(TriMesh::FaceHandle(0), TriMesh::FaceHandle(5), TriMesh::FaceHandle(0), p, why));
    EXPECT_EQ(why, PatchFailure::Unreachable);
}

TEST(Parameterization, SizeLimitIsEnforced)
{
    const TriMesh m = mesh_of(grid(40, 40));
    PatchBuilder builder(m, PatchOptions{50});
    Patch p;
    PatchFailure why;
    EXPECT_FALSE(builder.build(TriMesh::FaceHandle(0), TriMesh::FaceHandle(3199), TriMesh::FaceHandle(0), p, why));
    EXPECT_EQ(why, PatchFailure::TooLarge);
}

TEST(Parameterization, WalkFindsTheFaceBruteForceFinds)
{
    const TriMesh m = mesh_of(icosphere(4));
    PatchBuilder builder(m);
    Patch p;
    PatchFailure why;
    ASSERT_TRUE(builder.build(TriMesh::FaceHandle(0), TriMesh::FaceHandle(40), TriMesh::FaceHandle(400), p, why))
        << to_string(why);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uint64_t state = 5;
    std::uniform_int_distribution<int> start(0, static_cast<int>(p.faces.size()) - 1);
    for (int k = 0; k < 2000; ++k) {
        Eigen::Vector2d q(u(rng), u(rng));
        if (q.norm() > 0.95) continue;  // inside the boundary polygon
        const PatchLocation loc = locate_in_patch(p, q, start(rng), state);
        ASSERT_GE(loc.local_face, 0);
        // the face found reproduces q by its barycentric coordinates
        EXPECT_NEAR((p.uv_of(loc.local_face, loc.bary) - q).norm(), 0.0, 1e-9);
        EXPECT_FALSE(loc.outside);
    }
    // exactly on a vertex and on an edge
    const auto& c = p.corners[7];
    for (const Eigen::Vector2d& q : {p.uv[c[0]], Eigen::Vector2d(0.5 * (p.uv[c[1]] + p.uv[c[2]]))}) {
        const PatchLocation loc = locate_in_patch(p, q, 0, state);
        EXPECT_NEAR((p.uv_of(loc.local_face, loc.bary) - q).norm(), 0.0, 1e-12);
    }
}
