// The work mesh M: compacting it after collapses keeps what garbage collection keeps, element for
// element, with every property and status flag.
#include "esr/tracking/work_mesh.h"
#include "fixtures.h"
#include "pipeline_fixture.h"

#include <gtest/gtest.h>

using namespace esr;
using namespace esr::test;

TEST(WorkMesh, CompactKeepsWhatGarbageCollectionKeeps)
{
    Pipeline p(mesh_of(cube_grid(4)));
    WorkMesh& work = *p.work;
    int collapses = 0;
    for (int i = 0; i < static_cast<int>(work.mesh.n_edges()) && collapses < 20; i += 7) {
        const TriMesh::EdgeHandle e(i);
        if (!work.mesh.status(e).deleted() && p.ops->collapse_edge(e) == OpRefusal::None) ++collapses;
    }
    ASSERT_GT(collapses, 5);
    TriMesh expected = work.mesh;  // a copy holds the same properties under the same handles
    expected.garbage_collection();

    work.compact();
    const TriMesh& m = work.mesh;
    ASSERT_EQ(m.n_vertices(), expected.n_vertices());
    ASSERT_EQ(m.n_edges(), expected.n_edges());
    ASSERT_EQ(m.n_faces(), expected.n_faces());
    ASSERT_EQ(m.n_vertices(), work.live_vertex_count());
    for (auto v : m.vertices()) {
        const TriMesh::VertexHandle w(v.idx());
        EXPECT_EQ(m.point(v), expected.point(w));
        EXPECT_FALSE(m.status(v).deleted());
        EXPECT_EQ(m.halfedge_handle(v), expected.halfedge_handle(w));
    }
    // the copy's properties, found by name, under the same numbering as M's
    OpenMesh::VPropHandleT<SurfacePoint> surface;
    OpenMesh::VPropHandleT<VertexType> type;
    OpenMesh::VPropHandleT<Vec3> normal;
    OpenMesh::EPropHandleT<bool> feature;
    OpenMesh::EPropHandleT<int> curve;
    ASSERT_TRUE(expected.get_property_handle(surface, kSurfaceProperty));
    ASSERT_TRUE(expected.get_property_handle(type, kTypeProperty));
    ASSERT_TRUE(expected.get_property_handle(normal, kNormalProperty));
    ASSERT_TRUE(expected.get_property_handle(feature, kFeatureProperty));
    ASSERT_TRUE(expected.get_property_handle(curve, kEdgeCurveProperty));
    int features = 0;
    for (auto v : m.vertices()) {
        const TriMesh::VertexHandle w(v.idx());
        EXPECT_EQ(work.surface(v).face, expected.property(surface, w).face);
        EXPECT_EQ(work.surface(v).bary, expected.property(surface, w).bary);
        EXPECT_EQ(work.type(v), expected.property(type, w));
        EXPECT_EQ(work.surface_normal(v), expected.property(normal, w));
    }
    for (auto e : m.edges()) {
        const TriMesh::EdgeHandle g(e.idx());
        EXPECT_EQ(work.is_feature(e), expected.property(feature, g));
        EXPECT_EQ(work.edge_curve(e), expected.property(curve, g));
        features += work.is_feature(e);
    }
    EXPECT_GT(features, 0);  // the cube's creases: the feature flags are not all default
    for (auto h : m.halfedges()) EXPECT_EQ(m.to_vertex_handle(h).idx(), expected.to_vertex_handle(h).idx());
}
