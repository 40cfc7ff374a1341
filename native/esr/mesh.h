// esr/mesh.h: the mesh type and the plain arrays it is built from.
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

/// True if v is joined to w by an edge.
inline bool joined(const TriMesh& m, TriMesh::VertexHandle v, TriMesh::VertexHandle w)
{
    const auto start = m.halfedge_handle(v);
    if (!start.is_valid()) return false;
    const int bound = static_cast<int>(m.n_halfedges());
    int n = 0;
    auto h = start;
    do {
        if (m.to_vertex_handle(h) == w) return true;
        h = m.cw_rotated_halfedge_handle(h);
    } while (h != start && ++n < bound);
    return false;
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

}  // namespace esr
