#include "esr/surface/pn_triangles.h"

#include "esr/metrics/metrics.h"

#include <algorithm>
#include <cmath>

namespace esr {

std::array<TriMesh::HalfedgeHandle, 3> face_corners(const TriMesh& mesh, TriMesh::FaceHandle f)
{
    const auto h0 = mesh.halfedge_handle(f);
    const auto h1 = mesh.next_halfedge_handle(h0);
    return {h0, h1, mesh.next_halfedge_handle(h1)};
}

Bary clamp_bary(const Bary& b)
{
    Bary c{std::max(b[0], 0.0), std::max(b[1], 0.0), std::max(b[2], 0.0)};
    const double s = c[0] + c[1] + c[2];
    if (!(s > 0.0)) return {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
    return {c[0] / s, c[1] / s, c[2] / s};
}

namespace {

// The order of the edge control points b210 b120 b021 b012 b102 b201: (i, j) is the point near
// corner i towards corner j.
constexpr int kEdgePoint[6][2] = {{0, 1}, {1, 0}, {1, 2}, {2, 1}, {2, 0}, {0, 2}};

}  // namespace

PnSurface::PnSurface(const TriMesh& m, const Features& features, const PnOptions& options, Progress* progress)
    : mesh_(m), corner_normal_(features.corner_normal)
{
    Poller poll(progress);
    const double diagonal = bbox_diagonal(m);
    const double max_tilt_sine = std::sin(options.max_tilt_rad);
    // Straight edges once per edge, face normals once per face (not for each of a face's six
    // control points: the feline's preparation 0.26 -> 0.23 s).
    std::vector<Vec3> face_normals(m.n_faces());
    for (auto f : m.faces()) {
        poll();
        face_normals[f.idx()] = face_normal(m, f);
    }
    std::vector<char> straight_edge(m.n_edges(), 1);
    for (auto e : m.edges()) {
        poll();
        // a sharp edge that is not a crease (below the feature angle, or a pruned fold): the
        // cubic edge curve would bulge far off the mesh, so keep it straight too
        const auto f0 = m.face_handle(m.halfedge_handle(e, 0)), f1 = m.face_handle(m.halfedge_handle(e, 1));
        if (features.is_crease(e) || !f0.is_valid() || !f1.is_valid()) continue;
        straight_edge[e.idx()] = angle_between(face_normals[f0.idx()], face_normals[f1.idx()]) > options.straight_edge_angle_rad;
    }
    // Of each patch only the six tangent offsets are kept (49 bytes a face): its corners and
    // corner normals are M_O's and the features', and b111 and the normal patch's edge normals
    // are cheap to recompute. The ten control points and six normals stored whole were 408
    // bytes a face, 650 MB of the 1.6-million-face feline's 1.9 GB peak (docs/DESIGN.md#pn-surface).
    offset_.assign(m.n_faces(), {0.0, 0.0, 0.0, 0.0, 0.0, 0.0});
    straight_.assign(m.n_faces(), 0);
    for (auto f : m.faces()) {
        poll();
        const auto h = face_corners(m, f);
        const Corners c = corners(f);
        for (int k = 0; k < 6; ++k) {
            const int i = kEdgePoint[k][0], j = kEdgePoint[k][1];
            // The edge from corner i to corner i+1 is the halfedge h[i+1]: the one that ends at
            // the later corner.
            const int later = (i + 1) % 3 == j ? j : i;
            if (straight_edge[m.edge_handle(h[later]).idx()] != 0) {
                straight_[f.idx()] |= static_cast<std::uint8_t>(1u << k);
                continue;
            }
            // w = |P_j - P_i| sin(tilt of N_i against the edge); clamping the tilt bounds the
            // bulge of the edge curve on coarse meshes. It depends on the edge alone, so both
            // faces of the edge still share the same curve (C0).
            const Vec3 d = c.P[j] - c.P[i];
            const double limit = std::min(max_tilt_sine * d.norm(), options.max_bulge_over_diagonal * diagonal);
            offset_[f.idx()][k] = std::clamp(d | c.N[i], -limit, limit);
        }
    }
}

PnSurface::Corners PnSurface::corners(TriMesh::FaceHandle f) const
{
    Corners c;
    const auto h = face_corners(mesh_, f);
    for (int i = 0; i < 3; ++i) {
        c.P[i] = mesh_.point(mesh_.to_vertex_handle(h[i]));
        c.N[i] = corner_normal_[h[i].idx()];
    }
    return c;
}

Vec3 PnSurface::point(TriMesh::FaceHandle f, const Bary& bary) const
{
    // The cubic control points b300 b030 b003 b210 b120 b021 b012 b102 b201 b111 of Vlachos et al.
    const Corners c = corners(f);
    const auto& w = offset_[f.idx()];
    const unsigned straight = straight_[f.idx()];
    Vec3 b[10];
    b[0] = c.P[0];
    b[1] = c.P[1];
    b[2] = c.P[2];
    for (int k = 0; k < 6; ++k) {
        const int i = kEdgePoint[k][0], j = kEdgePoint[k][1];
        b[3 + k] = (straight >> k) & 1u ? (2.0 * c.P[i] + c.P[j]) / 3.0 : (2.0 * c.P[i] + c.P[j] - w[k] * c.N[i]) / 3.0;
    }
    const Vec3 E = (b[3] + b[4] + b[5] + b[6] + b[7] + b[8]) / 6.0;
    const Vec3 V = (c.P[0] + c.P[1] + c.P[2]) / 3.0;
    b[9] = E + 0.5 * (E - V);  // b111
    const double u = bary[0], v = bary[1], t = bary[2];
    return b[0] * (u * u * u) + b[1] * (v * v * v) + b[2] * (t * t * t) +
           b[3] * (3 * u * u * v) + b[4] * (3 * u * v * v) + b[8] * (3 * u * u * t) +
           b[5] * (3 * v * v * t) + b[7] * (3 * u * t * t) + b[6] * (3 * v * t * t) +
           b[9] * (6 * u * v * t);
}

Vec3 PnSurface::normal(TriMesh::FaceHandle f, const Bary& bary) const
{
    const Corners c = corners(f);
    const Vec3* P = c.P;
    const Vec3* N = c.N;
    auto edge_normal = [&](int i, int j) {
        const Vec3 d = P[j] - P[i];
        const double dd = d | d;
        const double v = dd > 0.0 ? 2.0 * (d | (N[i] + N[j])) / dd : 0.0;
        Vec3 n = N[i] + N[j] - v * d;
        const double len = n.norm();
        return len > 0.0 ? n / len : Vec3(0.0);
    };
    // quadratic normal coefficients n200 n020 n002 (the corner normals) n110 n011 n101
    const Vec3 n110 = edge_normal(0, 1), n011 = edge_normal(1, 2), n101 = edge_normal(2, 0);
    const double u = bary[0], v = bary[1], w = bary[2];
    // The published normal patch (Vlachos et al. 2001): no factor 2 on the mixed terms.
    const Vec3 n = N[0] * (u * u) + N[1] * (v * v) + N[2] * (w * w) + n110 * (u * v) + n011 * (v * w) + n101 * (u * w);
    const double len = n.norm();
    return len < 1e-8 ? face_normal(mesh_, f) : n / len;
}

}  // namespace esr
