#include "esr/tracking/work_mesh.h"

#include "esr/core/errors.h"

namespace esr {

WorkMesh::WorkMesh(const TriMesh& original, const Features& features, const PnSurface& pn, Progress* progress)
    : mesh(original)
{
    Poller poll(progress);
    poll.now();
    mesh.request_vertex_status();
    mesh.request_edge_status();
    mesh.request_halfedge_status();
    mesh.request_face_status();
    mesh.add_property(surface_, kSurfaceProperty);
    mesh.add_property(normal_, kNormalProperty);
    mesh.add_property(type_, kTypeProperty);
    mesh.add_property(curve_, kCurveProperty);
    mesh.add_property(arc_, kArcProperty);
    mesh.add_property(origin_, kOriginProperty);
    mesh.add_property(feature_, kFeatureProperty);
    mesh.add_property(edge_curve_, kEdgeCurveProperty);

    // Handles of M and M_O agree at the start: M is a copy.
    for (auto v : mesh.vertices()) {
        poll();
        SurfacePoint sp;
        for (auto h : original.vih_range(v))  // a halfedge into v that has a face
            if (original.face_handle(h).is_valid()) {
                sp.face = original.face_handle(h);
                const auto c = face_corners(original, sp.face);
                for (int i = 0; i < 3; ++i) sp.bary[i] = c[i] == h ? 1.0 : 0.0;
                break;
            }
        ESR_CHECK(sp.face.is_valid(), "vertex " << v.idx() << " has no face");
        set_surface(v, sp, pn.normal(sp.face, sp.bary));
        set_type(v, features.type(v));
        set_curve_position(v, -1, 0.0);
        set_origin(v, features.type(v) == VertexType::Corner ? v.idx() : -1);
    }
    for (auto e : mesh.edges()) {
        poll();
        set_feature(e, features.is_feature(e));
        set_edge_curve(e, features.curve_of_edge[e.idx()]);
    }
    for (std::size_t c = 0; c < features.curves.size(); ++c) {
        const FeatureCurve& curve = features.curves[c];
        for (std::size_t j = 0; j < curve.halfedges.size(); ++j) {
            const auto v = original.from_vertex_handle(curve.halfedges[j]);
            if (type(v) == VertexType::Curve) set_curve_position(v, static_cast<int>(c), curve.arc_length[j]);
        }
    }
}

std::size_t WorkMesh::live_vertex_count() const
{
    std::size_t n = 0;
    for (auto v : mesh.vertices()) {
        (void)v;
        ++n;
    }
    return n;
}

void WorkMesh::compact()
{
    mesh.garbage_collection();
    // The copy's arrays hold only the live elements; clean() deallocates M's own before the
    // copy is assigned back (a plain assignment would keep their capacity). Decimating the
    // 1.6-million-face feline to 50,000 vertices left about 0.24 GB of capacity that the later
    // stages' patches could not reuse (docs/DESIGN.md#memory-guard).
    const TriMesh live(mesh);
    mesh.clean();
    mesh = live;
}

}  // namespace esr
