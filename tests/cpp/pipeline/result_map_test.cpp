// The result's map onto the input: islands of the input's faces, and the map of a remesh (each
// vertex's reported point is its place on the input, corners agree with vertices, each face's
// source holds its interior).
#include "esr/metrics/metrics.h"
#include "esr/pipeline/remesh.h"
#include "esr/pipeline/result_map.h"
#include "fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

using namespace esr;
using namespace esr::test;

namespace {

// The point with barycentrics b in original face f, on the flat triangle.
Vec3 flat_point(const TriMesh& o, int f, const Bary& b)
{
    const auto c = face_corners(o, TriMesh::FaceHandle(f));
    Vec3 x(0.0);
    for (int i = 0; i < 3; ++i) x += b[i] * o.point(o.to_vertex_handle(c[i]));
    return x;
}

void expect_barycentric(const Bary& b)
{
    EXPECT_NEAR(b[0] + b[1] + b[2], 1.0, 1e-12);
    for (double w : b) EXPECT_GE(w, -1e-12);
}

// Distance from x to triangle f of o (closest point by projection and the three edges).
double distance_to_face(const TriMesh& o, int f, const Vec3& x)
{
    const auto c = face_corners(o, TriMesh::FaceHandle(f));
    const Vec3 a = o.point(o.to_vertex_handle(c[0])), b = o.point(o.to_vertex_handle(c[1])),
               d = o.point(o.to_vertex_handle(c[2]));
    auto segment = [&](const Vec3& p, const Vec3& q) {
        const double t = std::clamp(((x - p) | (q - p)) / (q - p).sqrnorm(), 0.0, 1.0);
        return (x - (p + t * (q - p))).norm();
    };
    double best = std::min({segment(a, b), segment(b, d), segment(d, a)});
    Vec3 n = (b - a) % (d - a);
    n /= n.norm();
    const Vec3 y = x - ((x - a) | n) * n;
    const bool inside = (((b - a) % (y - a)) | n) >= 0 && (((d - b) % (y - b)) | n) >= 0 && (((a - d) % (y - d)) | n) >= 0;
    if (inside) best = std::min(best, std::abs((x - a) | n));
    return best;
}

}  // namespace

TEST(FaceIslands, ConstraintEdgesCutTheGridInTwo)
{
    const TriMesh g = mesh_of(grid(4, 4));  // vertex (i, j) is j * 5 + i
    std::vector<int> none = face_islands(g, {});
    EXPECT_EQ(std::set<int>(none.begin(), none.end()).size(), 1u);
    // the column x = 0.5 from bottom to top
    std::vector<char> cut(g.n_edges(), 0);
    for (int j = 0; j < 4; ++j)
        cut[g.edge_handle(find_halfedge(g, TriMesh::VertexHandle(j * 5 + 2), TriMesh::VertexHandle((j + 1) * 5 + 2))).idx()] = 1;
    const std::vector<int> two = face_islands(g, cut);
    EXPECT_EQ(std::set<int>(two.begin(), two.end()).size(), 2u);
    for (auto f : g.faces()) {
        const double x = g.calc_face_centroid(f)[0];
        EXPECT_EQ(two[f.idx()] == two[0], x < 0.5) << "face " << f.idx();
    }
}

TEST(ResultMap, VerticesLieOnTheirReportedPointsCornersAgree)
{
    const TriMesh sphere = mesh_of(icosphere(3));
    RemeshOptions options;
    options.target_vertex_count = 400;
    const RemeshResult r = remesh(sphere, options);
    const ResultMap& map = r.map;
    ASSERT_EQ(map.vertex_face.size(), r.mesh.n_vertices());
    ASSERT_EQ(map.face_source.size(), r.mesh.n_faces());
    const SurfaceDistance d = surface_distance(sphere, r.mesh);
    const double hausdorff = d.hausdorff * d.reference_bbox_diagonal;
    double gap = 0.0, mean_edge = 0.0;
    for (auto e : r.mesh.edges()) mean_edge += r.mesh.calc_edge_length(e) / static_cast<double>(r.mesh.n_edges());
    for (auto v : r.mesh.vertices()) {
        expect_barycentric(map.vertex_bary[v.idx()]);
        gap = std::max(gap, (flat_point(sphere, map.vertex_face[v.idx()], map.vertex_bary[v.idx()]) - r.mesh.point(v)).norm());
    }
    // the PN sphere bulges off the flat input by the gap; the run's Hausdorff error includes it
    EXPECT_GT(gap, 0.0);
    EXPECT_LE(gap, hausdorff);
    for (auto f : r.mesh.faces()) {
        int k = 0;
        for (auto v : r.mesh.fv_range(f)) {
            EXPECT_EQ(map.corner_face[f.idx()][k], map.vertex_face[v.idx()]);
            for (int j = 0; j < 3; ++j) EXPECT_EQ(map.corner_bary[f.idx()][k][j], map.vertex_bary[v.idx()][j]);
            ++k;
        }
        // the source holds the interior: the centroid is near it (a wrong face would be an edge off)
        EXPECT_LE(distance_to_face(sphere, map.face_source[f.idx()], r.mesh.calc_face_centroid(f)), 0.25 * mean_edge);
    }
}
