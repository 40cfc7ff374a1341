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

PnSurface::PnSurface(const TriMesh& m, const Features& features, const PnOptions& options, Progress* progress)
{
    Poller poll(progress);
    // Filled face by face, not value-initialized first: 408 bytes a face, 650 MB for 1.6 million
    // faces, whose first touch (page faults, about 2 s there) then falls in the polled loop.
    patches_.reserve(m.n_faces());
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
    for (auto f : m.faces()) {
        poll();
        const auto h = face_corners(m, f);
        Vec3 P[3], N[3];
        for (int i = 0; i < 3; ++i) {
            P[i] = m.point(m.to_vertex_handle(h[i]));
            N[i] = features.corner_normal[h[i].idx()];
        }
        // The edge from corner i to corner i+1 is the halfedge h[i+1].
        auto straight = [&](int i, int j) {
            const int k = (i + 1) % 3 == j ? j : i;  // the halfedge that ends at the later corner
            return straight_edge[m.edge_handle(h[k]).idx()] != 0;
        };
        // Edge control point near P_i towards P_j.
        auto edge_point = [&](int i, int j) {
            if (straight(i, j)) return (2.0 * P[i] + P[j]) / 3.0;
            // w = |P_j - P_i| sin(tilt of N_i against the edge); clamping the tilt bounds the
            // bulge of the edge curve on coarse meshes. It depends on the edge alone, so both
            // faces of the edge still share the same curve (C0).
            const double limit = std::min(max_tilt_sine * (P[j] - P[i]).norm(), options.max_bulge_over_diagonal * diagonal);
            const double w = std::clamp((P[j] - P[i]) | N[i], -limit, limit);
            return (2.0 * P[i] + P[j] - w * N[i]) / 3.0;
        };
        auto edge_normal = [&](int i, int j) {
            const Vec3 d = P[j] - P[i];
            const double dd = d | d;
            const double v = dd > 0.0 ? 2.0 * (d | (N[i] + N[j])) / dd : 0.0;
            Vec3 n = N[i] + N[j] - v * d;
            const double len = n.norm();
            return len > 0.0 ? n / len : Vec3(0.0);
        };
        if (patches_.size() <= static_cast<std::size_t>(f.idx())) patches_.resize(f.idx() + 1);
        Patch& p = patches_[f.idx()];
        p.b[0] = P[0];
        p.b[1] = P[1];
        p.b[2] = P[2];
        p.b[3] = edge_point(0, 1);  // b210
        p.b[4] = edge_point(1, 0);  // b120
        p.b[5] = edge_point(1, 2);  // b021
        p.b[6] = edge_point(2, 1);  // b012
        p.b[7] = edge_point(2, 0);  // b102
        p.b[8] = edge_point(0, 2);  // b201
        const Vec3 E = (p.b[3] + p.b[4] + p.b[5] + p.b[6] + p.b[7] + p.b[8]) / 6.0;
        const Vec3 V = (P[0] + P[1] + P[2]) / 3.0;
        p.b[9] = E + 0.5 * (E - V);  // b111
        p.n[0] = N[0];
        p.n[1] = N[1];
        p.n[2] = N[2];
        p.n[3] = edge_normal(0, 1);  // n110
        p.n[4] = edge_normal(1, 2);  // n011
        p.n[5] = edge_normal(2, 0);  // n101
        p.flat = face_normals[f.idx()];
    }
    patches_.resize(m.n_faces());  // deleted faces the loop skipped at the end, if any
}

Vec3 PnSurface::point(TriMesh::FaceHandle f, const Bary& bary) const
{
    const Patch& p = patches_[f.idx()];
    const double u = bary[0], v = bary[1], w = bary[2];
    return p.b[0] * (u * u * u) + p.b[1] * (v * v * v) + p.b[2] * (w * w * w) +
           p.b[3] * (3 * u * u * v) + p.b[4] * (3 * u * v * v) + p.b[8] * (3 * u * u * w) +
           p.b[5] * (3 * v * v * w) + p.b[7] * (3 * u * w * w) + p.b[6] * (3 * v * w * w) +
           p.b[9] * (6 * u * v * w);
}

Vec3 PnSurface::normal(TriMesh::FaceHandle f, const Bary& bary) const
{
    const Patch& p = patches_[f.idx()];
    const double u = bary[0], v = bary[1], w = bary[2];
    // The published normal patch (Vlachos et al. 2001): no factor 2 on the mixed terms.
    const Vec3 n = p.n[0] * (u * u) + p.n[1] * (v * v) + p.n[2] * (w * w) + p.n[3] * (u * v) +
                   p.n[4] * (v * w) + p.n[5] * (u * w);
    const double len = n.norm();
    return len < 1e-8 ? p.flat : n / len;
}

}  // namespace esr
