#include "esr/pipeline/local_ops.h"
#include "esr/metrics/metrics.h"
#include "fixtures.h"
#include "pipeline_fixture.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace esr;
using namespace esr::test;

namespace {

// Every vertex on the PN surface of the face it reports; every face of M consistent.
void check_invariants(const Pipeline& p)
{
    const double tol = 1e-9 * p.map->bbox_diagonal();
    for (auto v : p.work->mesh.vertices())
        EXPECT_LE((p.work->mesh.point(v) - p.map->position(p.work->surface(v))).norm(), tol) << "vertex " << v.idx();
    for (auto f : p.work->mesh.faces()) EXPECT_EQ(p.work->mesh.valence(f), 3u);
}

// A flat quad (a, b, c, d) split along a-b: long and thin when `stretch` > 1.
TriangleSoup diamond(double stretch)
{
    return {{{0, 0, 0}, {2 * stretch, 0, 0}, {stretch, 0.4, 0}, {stretch, -0.4, 0}}, {{0, 1, 2}, {1, 0, 3}}};
}

TriMesh::EdgeHandle edge_between(const TriMesh& m, int a, int b)
{
    return m.edge_handle(m.find_halfedge(TriMesh::VertexHandle(a), TriMesh::VertexHandle(b)));
}

}  // namespace

TEST(Topology, ValenceAndFlipOkAgreeWithOpenMesh)
{
    // on a grid (boundary, corners of valence 2 and 3) with some edges flipped, and a fan
    for (TriMesh m : {mesh_of(grid(6, 5)), mesh_of(fan(7)), mesh_of(icosphere(1))}) {
        m.request_vertex_status();  // is_collapse_ok tags vertices
        m.request_edge_status();
        int flipped = 0;
        for (auto e : m.edges())
            if (e.idx() % 3 == 0 && m.is_flip_ok(e) && flipped++ < 10) m.flip(e);
        for (auto v : m.vertices()) EXPECT_EQ(valence(m, v), static_cast<int>(m.valence(v)));
        for (auto e : m.edges()) EXPECT_EQ(flip_ok(m, e), m.is_flip_ok(e)) << "edge " << e.idx();
        for (auto h : m.halfedges()) {
            EXPECT_EQ(collapse_ok(m, h), m.is_collapse_ok(h)) << "halfedge " << h.idx();
            const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
            EXPECT_EQ(find_halfedge(m, a, b), h);
        }
    }
}

TEST(Topology, FlipEdgeLeavesTheConnectivityOpenMeshFlipLeaves)
{
    // every flippable edge of a grid (boundary and corner vertices), a fan and a sphere, once
    // each, flipped on two copies by OpenMesh and by flip_edge; then every handle compared
    int flips = 0;
    for (const TriMesh& start : {mesh_of(grid(5, 4)), mesh_of(fan(7)), mesh_of(icosphere(1))}) {
        TriMesh theirs = start, ours = start;
        for (auto e : start.edges()) {
            if (!flip_ok(theirs, e)) continue;
            // every other flip with both ends' outgoing halfedges on e (interior ends may point
            // anywhere), so that the flip must move them
            const auto h = theirs.halfedge_handle(e, 0), o = theirs.halfedge_handle(e, 1);
            const auto a = theirs.from_vertex_handle(h), b = theirs.to_vertex_handle(h);
            if (flips % 2 == 0 && !theirs.is_boundary(a) && !theirs.is_boundary(b))
                for (TriMesh* m : {&theirs, &ours}) {
                    m->set_halfedge_handle(a, h);
                    m->set_halfedge_handle(b, o);
                }
            theirs.flip(e);
            flip_edge(ours, e);
            ++flips;
            for (auto h : theirs.halfedges()) {
                ASSERT_EQ(ours.to_vertex_handle(h), theirs.to_vertex_handle(h)) << "halfedge " << h.idx();
                ASSERT_EQ(ours.next_halfedge_handle(h), theirs.next_halfedge_handle(h)) << "halfedge " << h.idx();
                ASSERT_EQ(ours.prev_halfedge_handle(h), theirs.prev_halfedge_handle(h)) << "halfedge " << h.idx();
                ASSERT_EQ(ours.face_handle(h), theirs.face_handle(h)) << "halfedge " << h.idx();
            }
            for (auto f : theirs.faces()) ASSERT_EQ(ours.halfedge_handle(f), theirs.halfedge_handle(f));
            for (auto v : theirs.vertices()) ASSERT_EQ(ours.halfedge_handle(v), theirs.halfedge_handle(v));
        }
        for (auto v : ours.vertices()) EXPECT_EQ(valence(ours, v), static_cast<int>(ours.valence(v)));
    }
    EXPECT_GT(flips, 30);
}

TEST(Topology, CollapseOkAgreesWithOpenMeshWhileCollapsing)
{
    // collapse a sphere and a grid down, edge after edge, checking every halfedge on the way:
    // this passes through valence-3 vertices, tetrahedra-like caps and boundary corners
    for (TriMesh m : {mesh_of(icosphere(2)), mesh_of(grid(5, 4))}) {
        m.request_vertex_status();
        m.request_edge_status();
        m.request_face_status();
        int collapses = 0, checked = 0;
        for (int step = 0; step < 400; ++step) {
            TriMesh::HalfedgeHandle pick;
            for (auto h : m.halfedges()) {
                if (m.status(m.edge_handle(h)).deleted()) continue;
                ++checked;
                const bool ours = collapse_ok(m, h);
                ASSERT_EQ(ours, m.is_collapse_ok(h)) << "halfedge " << h.idx() << " at step " << step;
                if (ours && !pick.is_valid() && (h.idx() * 7 + step) % 5 == 0) pick = h;
            }
            if (!pick.is_valid()) break;
            m.collapse(pick);
            ++collapses;
        }
        EXPECT_GT(collapses, 20);
        EXPECT_GT(checked, 2000);
    }
}

TEST(LocalOps, DelaunayFlipImprovesTheMinimumAngleOrIsRefused)
{
    {
        Pipeline p(mesh_of(diamond(2.0)));  // the diagonal a-b is long: flipping to c-d helps
        // the boundary edges are features, but the diagonal is not
        EXPECT_EQ(p.ops->flip(edge_between(p.work->mesh, 0, 1), FlipRule::RaisesMinAngle), OpRefusal::None);
        EXPECT_TRUE(p.work->mesh.find_halfedge(TriMesh::VertexHandle(2), TriMesh::VertexHandle(3)).is_valid());
        check_invariants(p);
    }
    {
        Pipeline p(mesh_of(diamond(0.2)));  // a-b is already the short diagonal
        EXPECT_EQ(p.ops->flip(edge_between(p.work->mesh, 0, 1), FlipRule::RaisesMinAngle), OpRefusal::NoGain);
    }
    {
        // b is a reflex corner of the quad a, d, b, c: the edge c-d would leave it
        const TriangleSoup s{{{0, 0, 0}, {1, 0, 0}, {0.5, 0.3, 0}, {2, -0.1, 0}}, {{0, 1, 2}, {1, 0, 3}}};
        Pipeline p(mesh_of(s));
        EXPECT_EQ(p.ops->flip(edge_between(p.work->mesh, 0, 1), FlipRule::AnyAngles), OpRefusal::Geometry);
    }
    {
        TriangleSoup s = grid(1, 1);  // a unit square: both diagonals give the same angles
        Pipeline p(mesh_of(s));
        EXPECT_EQ(p.ops->flip(edge_between(p.work->mesh, 0, 3), FlipRule::RaisesMinAngle), OpRefusal::NoGain);
        EXPECT_EQ(p.ops->stats().flips.no_gain, 1u);
    }
}

TEST(LocalOps, FeatureAndBoundaryEdgesAreNeverFlipped)
{
    Pipeline p(mesh_of(cube_grid(2)));
    for (auto e : p.work->mesh.edges())
        if (p.work->is_feature(e)) {
            EXPECT_EQ(p.ops->flip(e, FlipRule::AnyAngles), OpRefusal::Feature);
        }
}

TEST(LocalOps, SplitOfAnInteriorEdgePutsTheNewVertexOnTheSurface)
{
    Pipeline p(mesh_of(icosphere(2)));
    const std::size_t before = p.work->mesh.n_vertices();
    TriMesh::VertexHandle v;
    ASSERT_EQ(p.ops->split(TriMesh::EdgeHandle(10), &v), OpRefusal::None);
    EXPECT_EQ(p.work->mesh.n_vertices(), before + 1);
    EXPECT_EQ(p.work->mesh.valence(v), 4u);
    EXPECT_NEAR(p.work->mesh.point(v).norm(), 1.0, 5e-3);  // on the PN sphere, not the chord
    check_invariants(p);
}

TEST(LocalOps, SplittingAFeatureEdgeLeavesExactlyTwoFeatureHalves)
{
    Pipeline p(mesh_of(cube_grid(2)));
    TriMesh::EdgeHandle crease;
    for (auto e : p.work->mesh.edges())
        if (p.work->is_feature(e)) crease = e;
    const std::size_t features_before = [&] {
        std::size_t n = 0;
        for (auto e : p.work->mesh.edges()) n += p.work->is_feature(e);
        return n;
    }();
    TriMesh::VertexHandle v;
    ASSERT_EQ(p.ops->split(crease, &v), OpRefusal::None);
    EXPECT_EQ(p.work->type(v), VertexType::Curve);
    std::size_t feature_spokes = 0, features_after = 0;
    for (auto h : p.work->mesh.voh_range(v)) feature_spokes += p.work->is_feature(p.work->mesh.edge_handle(h));
    for (auto e : p.work->mesh.edges()) features_after += p.work->is_feature(e);
    EXPECT_EQ(feature_spokes, 2u);
    EXPECT_EQ(features_after, features_before + 1);
    // the new vertex is on the cube's edge: two coordinates are 0 or 1
    const Vec3& x = p.work->mesh.point(v);
    int on = 0;
    for (int i = 0; i < 3; ++i) on += std::abs(x[i]) < 1e-12 || std::abs(x[i] - 1) < 1e-12;
    EXPECT_GE(on, 2);
    check_invariants(p);
}

TEST(LocalOps, CollapseFollowsTheLinkConditionAndValenceFormula)
{
    {
        Pipeline p(mesh_of(tetrahedron()));
        for (auto h : p.work->mesh.halfedges()) EXPECT_NE(p.ops->check_collapse(h), OpRefusal::None);
    }
    Pipeline p(mesh_of(icosphere(2)));
    // an edge between two valence-6 vertices: the merged vertex has 6 + 6 - 4 = 8
    TriMesh::HalfedgeHandle h;
    for (auto g : p.work->mesh.halfedges())
        if (p.work->mesh.valence(p.work->mesh.from_vertex_handle(g)) == 6 &&
            p.work->mesh.valence(p.work->mesh.to_vertex_handle(g)) == 6) {
            h = g;
            break;
        }
    ASSERT_TRUE(h.is_valid());
    const auto kept = p.work->mesh.to_vertex_handle(h);
    ASSERT_EQ(p.ops->collapse(h), OpRefusal::None);
    EXPECT_EQ(p.work->mesh.valence(kept), 8u);
    EXPECT_EQ(p.work->live_vertex_count(), 161u);
    check_invariants(p);
}

TEST(LocalOps, CornersAreNeverRemovedAndCurvesOnlyAlongThemselves)
{
    Pipeline p(mesh_of(cube_grid(3)));
    for (auto h : p.work->mesh.halfedges()) {
        const auto a = p.work->mesh.from_vertex_handle(h);
        const auto e = p.work->mesh.edge_handle(h);
        const OpRefusal r = p.ops->check_collapse(h);
        if (p.work->type(a) == VertexType::Corner) {
            EXPECT_EQ(r, OpRefusal::Feature);
        }
        if (p.work->type(a) == VertexType::Curve && !p.work->is_feature(e)) {
            EXPECT_EQ(r, OpRefusal::Feature);
        }
    }
}

TEST(LocalOps, ATinyEdgeCollapsesWhereItsNeedlesFailTheFidelityTest)
{
    // A seam of a scan: next to vertex b, one neighbour a sits 3e-4 above it (along the normal)
    // and another, c, 2e-4 beside it. The needles between them stand across the surface and
    // tilt the vertex normals, so collapsing c-b either way fails E_smth by the usual rules.
    TriangleSoup soup = icosphere(2);
    const int b = 0;
    std::vector<int> ring;
    for (const auto& f : soup.triangles)
        for (int i = 0; i < 3; ++i)
            if (f[i] == b) ring.push_back(static_cast<int>(f[(i + 1) % 3]));
    ASSERT_GE(ring.size(), 2u);
    const int a = ring[0], c = ring[1];
    const auto& x = soup.vertices[b];
    const auto& y = soup.vertices[c];
    const double len = std::sqrt((y[0] - x[0]) * (y[0] - x[0]) + (y[1] - x[1]) * (y[1] - x[1]) + (y[2] - x[2]) * (y[2] - x[2]));
    std::array<double, 3> xa{}, xc{};
    for (int k = 0; k < 3; ++k) {
        xa[k] = x[k] * (1.0 + 3e-4);
        xc[k] = x[k] + 2e-4 * (y[k] - x[k]) / len;
    }
    soup.vertices[a] = xa;
    soup.vertices[c] = xc;
    Pipeline p(mesh_of(soup));
    TriMesh& m = p.work->mesh;
    const auto h = m.find_halfedge(TriMesh::VertexHandle(c), TriMesh::VertexHandle(b));
    ASSERT_TRUE(h.is_valid());
    // the collapse is only topology and fold-over: both directions pass, and one is applied
    EXPECT_EQ(p.ops->check_collapse(h), OpRefusal::None);
    EXPECT_EQ(p.ops->check_collapse(m.opposite_halfedge_handle(h)), OpRefusal::None);
    ASSERT_EQ(p.ops->collapse_edge(m.edge_handle(h)), OpRefusal::None);
    EXPECT_EQ(p.work->live_vertex_count(), soup.vertices.size() - 1);
    check_invariants(p);
}
