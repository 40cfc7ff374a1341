// esr/core/mesh.h: the mesh type and the plain arrays it is built from.
#pragma once

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <array>
#include <cstdint>
#include <vector>

namespace esr {

/// Half-edge triangle mesh with double-precision points. Used for both the original mesh M_O
/// (always const once built) and the working mesh M.
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<OpenMesh::DefaultTraitsDouble>;
using Vec3 = TriMesh::Point;

/// An indexed triangle list as it comes from a caller (numpy arrays) or a file, not yet checked.
struct TriangleSoup {
    std::vector<std::array<double, 3>> vertices;
    std::vector<std::array<std::int64_t, 3>> triangles;
};

/// The valence of v, as OpenMesh's valence() but inline: that one is a library call that
/// checks every handle of its circulator, and the regularizer and the Delaunay passes ask for
/// valences millions of times (6-9 % of a run in profiles). 0 for an isolated vertex.
inline int valence(const TriMesh& m, TriMesh::VertexHandle v)
{
    const auto start = m.halfedge_handle(v);
    if (!start.is_valid()) return 0;
    const int bound = static_cast<int>(m.n_halfedges());
    int n = 0;
    auto h = start;
    do {
        ++n;
        h = m.cw_rotated_halfedge_handle(h);
    } while (h != start && n < bound);
    return n;
}

/// d_opt of paper §5 (Eq. 5): the valence of a regular vertex, 6 inside and 4 on the boundary.
inline int optimal_valence(bool on_boundary) { return on_boundary ? 4 : 6; }
inline int optimal_valence(const TriMesh& m, TriMesh::VertexHandle v) { return optimal_valence(m.is_boundary(v)); }

/// The halfedge from v to w, invalid if they are not joined: OpenMesh's find_halfedge() inline.
inline TriMesh::HalfedgeHandle find_halfedge(const TriMesh& m, TriMesh::VertexHandle v, TriMesh::VertexHandle w)
{
    const auto start = m.halfedge_handle(v);
    if (!start.is_valid()) return TriMesh::HalfedgeHandle();
    const int bound = static_cast<int>(m.n_halfedges());
    int n = 0;
    auto h = start;
    do {
        if (m.to_vertex_handle(h) == w) return h;
        h = m.cw_rotated_halfedge_handle(h);
    } while (h != start && ++n < bound);
    return TriMesh::HalfedgeHandle();
}

/// True if v is joined to w by an edge.
inline bool joined(const TriMesh& m, TriMesh::VertexHandle v, TriMesh::VertexHandle w)
{
    return find_halfedge(m, v, w).is_valid();
}

/// OpenMesh's TriConnectivity::is_collapse_ok() for triangle meshes, inline and without the
/// status tags it writes (so it is const): collapsing h (from(h) into to(h)) keeps the mesh a
/// manifold. The link condition: the two ends share no neighbour but the tips of h's faces;
/// neither face may have both other edges on the boundary; an interior edge may not join two
/// boundary vertices.
inline bool collapse_ok(const TriMesh& m, TriMesh::HalfedgeHandle h)
{
    const auto o = m.opposite_halfedge_handle(h);
    const auto v0 = m.to_vertex_handle(o), v1 = m.to_vertex_handle(h);
    if (m.status(m.edge_handle(h)).deleted() || m.status(v0).deleted() || m.status(v1).deleted()) return false;
    TriMesh::VertexHandle vl, vr;  // the tips of the faces left and right of h
    for (const auto g : {h, o}) {
        if (!m.face_handle(g).is_valid()) continue;
        const auto g1 = m.next_halfedge_handle(g), g2 = m.next_halfedge_handle(g1);
        if (m.status(m.to_vertex_handle(g1)).deleted()) return false;
        if (m.is_boundary(m.opposite_halfedge_handle(g1)) && m.is_boundary(m.opposite_halfedge_handle(g2)))
            return false;
        (g == h ? vl : vr) = m.to_vertex_handle(g1);
    }
    if (vl.is_valid() && vl == vr) return false;
    if (m.is_boundary(v0) && m.is_boundary(v1) && !m.is_boundary(h) && !m.is_boundary(o)) return false;
    // no common neighbour but the tips
    const int bound = static_cast<int>(m.n_halfedges());
    const auto start = m.halfedge_handle(v0);
    auto g = start;
    int n = 0;
    do {
        const auto w = m.to_vertex_handle(g);
        if (w != vl && w != vr && joined(m, v1, w)) return false;
        g = m.cw_rotated_halfedge_handle(g);
    } while (g != start && ++n < bound);
    return true;
}

/// OpenMesh's is_flip_ok() inline: an interior edge whose opposite vertices differ and are not
/// joined yet.
inline bool flip_ok(const TriMesh& m, TriMesh::EdgeHandle e)
{
    const auto h = m.halfedge_handle(e, 0), o = m.halfedge_handle(e, 1);
    if (!m.face_handle(h).is_valid() || !m.face_handle(o).is_valid()) return false;
    const auto c = m.to_vertex_handle(m.next_halfedge_handle(h));
    const auto d = m.to_vertex_handle(m.next_halfedge_handle(o));
    return c != d && !joined(m, c, d);
}

/// Flips e for one with flip_ok(m, e): quad (a, b, c, d), faces (a, b, c) and (b, a, d) become
/// (c, a, d) and (d, b, c), with the same handles as OpenMesh's flip(). Debian builds OpenMesh
/// with assertions, so its flip() runs is_flip_ok() and handle checks every time, after the
/// caller has checked: this one took the cow's calling thread 5.9 % fewer instructions.
inline void flip_edge(TriMesh& m, TriMesh::EdgeHandle e)
{
    const auto h = m.halfedge_handle(e, 0), o = m.halfedge_handle(e, 1);  // h: a -> b, o: b -> a
    const auto h1 = m.next_halfedge_handle(h), h2 = m.next_halfedge_handle(h1);  // b -> c, c -> a
    const auto o1 = m.next_halfedge_handle(o), o2 = m.next_halfedge_handle(o1);  // a -> d, d -> b
    const auto a = m.to_vertex_handle(o), b = m.to_vertex_handle(h);
    const auto c = m.to_vertex_handle(h1), d = m.to_vertex_handle(o1);
    const auto fh = m.face_handle(h), fo = m.face_handle(o);
    // h becomes d -> c in face (d, c, a) = (c, a, d); o becomes c -> d in face (c, d, b) = (d, b, c)
    m.set_vertex_handle(h, c);
    m.set_vertex_handle(o, d);
    m.set_next_halfedge_handle(h, h2);   // d -> c, c -> a
    m.set_next_halfedge_handle(h2, o1);  // c -> a, a -> d
    m.set_next_halfedge_handle(o1, h);   // a -> d, d -> c
    m.set_next_halfedge_handle(o, o2);   // c -> d, d -> b
    m.set_next_halfedge_handle(o2, h1);  // d -> b, b -> c
    m.set_next_halfedge_handle(h1, o);   // b -> c, c -> d
    m.set_face_handle(o1, fh);
    m.set_face_handle(h1, fo);
    m.set_halfedge_handle(fh, h);
    m.set_halfedge_handle(fo, o);
    // a and b lose the edge: an outgoing halfedge that was it moves to the next one around
    if (m.halfedge_handle(b) == o) m.set_halfedge_handle(b, h1);
    if (m.halfedge_handle(a) == h) m.set_halfedge_handle(a, o1);
}

}  // namespace esr
