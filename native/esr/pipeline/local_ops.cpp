#include "esr/pipeline/local_ops.h"

#include "esr/core/errors.h"
#include "esr/metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace esr {

void OpCounts::count(OpRefusal r)
{
    switch (r) {
    case OpRefusal::None: ++applied; break;
    case OpRefusal::Topology: ++topology; break;
    case OpRefusal::Feature: ++feature; break;
    case OpRefusal::Geometry: ++geometry; break;
    case OpRefusal::NoGain: ++no_gain; break;
    case OpRefusal::PatchFailed: ++patch_failed; break;
    case OpRefusal::Inadmissible: ++inadmissible; break;
    }
}

namespace {

Vec3 unit_normal(const Vec3& a, const Vec3& b, const Vec3& c)
{
    Vec3 n = (b - a) % (c - a);
    const double len = n.norm();
    return len > 0.0 ? n / len : Vec3(0.0);
}

}  // namespace

bool LocalOps::face_admissible(TriMesh::VertexHandle a, const Vec3& xa, TriMesh::VertexHandle b, const Vec3& xb,
                               TriMesh::VertexHandle c, const Vec3& xc, double old_error) const
{
    FaceSample f;
    f.x[0] = xa;
    f.x[1] = xb;
    f.x[2] = xc;
    const Vec3 nf = unit_normal(xa, xb, xc);
    f.n[0] = map_.normal_facing(work_, a, nf);
    f.n[1] = map_.normal_facing(work_, b, nf);
    f.n[2] = map_.normal_facing(work_, c, nf);
    if (is_admissible(f, fidelity_, map_.min_twice_area())) return true;
    return old_error > 1.0 && fidelity_error(f, fidelity_) <= old_error;
}

bool LocalOps::bridge_ok(TriMesh::VertexHandle p, const Vec3& xp, TriMesh::VertexHandle q, const Vec3& xq,
                         TriMesh::VertexHandle apex) const
{
    if (work_.type(p) == VertexType::Smooth || work_.type(q) == VertexType::Smooth) return true;
    return edge_near_surface(p, xp, q, xq, apex);
}

bool LocalOps::edge_near_surface(TriMesh::VertexHandle p, const Vec3& xp, TriMesh::VertexHandle q, const Vec3& xq,
                                 TriMesh::VertexHandle apex) const
{
    const auto mid = map_.lift(work_, {p, q, apex}, {0.5, 0.5, 0.0}, 0);
    if (!mid) return false;
    const double gap = (map_.position(*mid) - 0.5 * (xp + xq)).norm();
    return gap <= 0.5 * (xq - xp).norm() * std::tan(0.25 * fidelity_.theta_distance_rad);
}

bool LocalOps::faces_surface(TriMesh::VertexHandle a, const Vec3& xa, TriMesh::VertexHandle b, const Vec3& xb,
                             TriMesh::VertexHandle c, const Vec3& xc) const
{
    const Vec3 nf = unit_normal(xa, xb, xc);
    for (auto v : {a, b, c})
        if (!((map_.normal_facing(work_, v, nf) | nf) > 0.0)) return false;
    return true;
}

// ---------------------------------------------------------------------------------------------
// flip

bool flip_raises_min_angle(const TriMesh& m, TriMesh::EdgeHandle e, double min_gain_rad, double* before_tan)
{
    const auto h = m.halfedge_handle(e, 0), o = m.halfedge_handle(e, 1);
    const Vec3& xa = m.point(m.from_vertex_handle(h));
    const Vec3& xb = m.point(m.to_vertex_handle(h));
    const Vec3& xc = m.point(m.to_vertex_handle(m.next_halfedge_handle(h)));
    const Vec3& xd = m.point(m.to_vertex_handle(m.next_halfedge_handle(o)));
    // compared by tan first: most flips asked for fail here (no atan2)
    const double before = std::min(min_angle_tan(xa, xb, xc), min_angle_tan(xb, xa, xd));
    const double after = std::min(min_angle_tan(xc, xa, xd), min_angle_tan(xd, xb, xc));
    if (before_tan) *before_tan = before;
    return after > before && fast_atan2(after, 1.0) > fast_atan2(before, 1.0) + min_gain_rad;
}

OpRefusal LocalOps::flip(TriMesh::EdgeHandle e, FlipRule rule, FaceRule faces)
{
    const bool repair = faces == FaceRule::Repair;
    TriMesh& m = work_.mesh;
    auto refuse = [&](OpRefusal r) {
        stats_.flips.count(r);
        return r;
    };
    // topology: not boundary, c != d, edge c-d not present (this excludes valence-3 ends)
    if (!flip_ok(m, e)) return refuse(OpRefusal::Topology);
    if (work_.is_feature(e)) return refuse(OpRefusal::Feature);
    const auto h = m.halfedge_handle(e, 0), o = m.halfedge_handle(e, 1);
    const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
    const auto c = m.to_vertex_handle(m.next_halfedge_handle(h));
    const auto d = m.to_vertex_handle(m.next_halfedge_handle(o));
    const Vec3 &xa = m.point(a), &xb = m.point(b), &xc = m.point(c), &xd = m.point(d);

    // geometry: the hinge map (a at 0, b on the x-axis, c above, d below) must be a strictly
    // convex quad, else the new edge would leave the surface
    const double ab = (xb - xa).norm();
    if (!(ab > 0.0)) return refuse(OpRefusal::Geometry);
    auto hinge = [&](const Vec3& x, double side) {
        const Vec3 r = x - xa;
        const double along = (r | (xb - xa)) / ab;
        const double across = std::sqrt(std::max(r.sqrnorm() - along * along, 0.0));
        return Eigen::Vector2d(along, side * across);
    };
    const Eigen::Vector2d pa(0.0, 0.0), pb(ab, 0.0), pc = hinge(xc, 1.0), pd = hinge(xd, -1.0);
    const double tol = 1e-9 * ab * ab;
    if (!(orient2d(pd, pb, pc) > tol && orient2d(pc, pa, pd) > tol)) return refuse(OpRefusal::Geometry);

    // the Delaunay rule: the smallest angle must grow
    if (rule == FlipRule::RaisesMinAngle && !flip_raises_min_angle(m, e, min_gain_rad_)) return refuse(OpRefusal::NoGain);

    // no fold-over against the faces they replace (area-weighted, so that a degenerate cap,
    // whose own normal means nothing, does not block its repair), then fidelity
    const Vec3 old_n = ((xb - xa) % (xc - xa)) + ((xa - xb) % (xd - xb));
    if (!((unit_normal(xc, xa, xd) | old_n) > 0.0) || !((unit_normal(xd, xb, xc) | old_n) > 0.0))
        return refuse(OpRefusal::Geometry);
    // Flips must give admissible faces: letting every flip be merely "no worse" (as collapses
    // may) raised the Hausdorff error (docs/DESIGN.md#no-worse-rules); only the repair of caps may.
    const double old_error = repair ? std::max(face_error(m.face_handle(h)), face_error(m.face_handle(o))) : 1.0;
    bool faithful = face_admissible(c, xc, a, xa, d, xd, old_error) && face_admissible(d, xd, b, xb, c, xc, old_error);
    if (!faithful && repair) {
        // A cap or needle: its corner normals say little (at a cone tip they differ a lot over
        // tiny faces), so judge the replacement by what they stand for, the distance of the new
        // edge from the surface, and by both new faces facing the surface at their corners.
        faithful = faces_surface(c, xc, a, xa, d, xd) && faces_surface(d, xd, b, xb, c, xc) &&
                   edge_near_surface(c, xc, d, xd, a);
    }
    if (!faithful || !bridge_ok(c, xc, d, xd, a)) return refuse(OpRefusal::Inadmissible);

    flip_edge(m, e);
    return refuse(OpRefusal::None);
}

// ---------------------------------------------------------------------------------------------
// split

double LocalOps::face_error(TriMesh::FaceHandle f) const
{
    const TriMesh& m = work_.mesh;
    FaceSample s;
    TriMesh::VertexHandle v[3];
    int i = 0;
    for (auto x : m.fv_range(f)) v[i++] = x;
    for (int k = 0; k < 3; ++k) s.x[k] = m.point(v[k]);
    const Vec3 nf = unit_normal(s.x[0], s.x[1], s.x[2]);
    for (int k = 0; k < 3; ++k) s.n[k] = map_.normal_facing(work_, v[k], nf);
    return fidelity_error(s, fidelity_);
}

bool LocalOps::face_is_admissible(TriMesh::FaceHandle f) const
{
    const TriMesh& m = work_.mesh;
    TriMesh::VertexHandle v[3];
    int i = 0;
    for (auto x : m.fv_range(f)) v[i++] = x;
    return face_admissible(v[0], m.point(v[0]), v[1], m.point(v[1]), v[2], m.point(v[2]));
}

OpRefusal LocalOps::split(TriMesh::EdgeHandle e, TriMesh::VertexHandle* created, std::optional<double> max_error)
{
    TriMesh& m = work_.mesh;
    auto refuse = [&](OpRefusal r) {
        stats_.splits.count(r);
        return r;
    };
    // orient h so that its face exists (a boundary edge has one face)
    auto h = m.halfedge_handle(e, 0);
    if (!m.face_handle(h).is_valid()) h = m.halfedge_handle(e, 1);
    const auto o = m.opposite_halfedge_handle(h);
    const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
    const auto c = m.to_vertex_handle(m.next_halfedge_handle(h));
    const bool has_d = m.face_handle(o).is_valid();
    const auto d = has_d ? m.to_vertex_handle(m.next_halfedge_handle(o)) : TriMesh::VertexHandle();
    const bool feature = work_.is_feature(e);
    const int curve = work_.edge_curve(e);

    // the new vertex on the surface
    SurfacePoint sp;
    double arc = 0.0;
    if (feature) {
        if (curve < 0) return refuse(OpRefusal::Feature);
        arc = map_.wrap_arc(curve, map_.arc_midpoint(work_, a, b, curve));
        sp = map_.point_on_curve(curve, arc);
    } else {
        const auto lifted = map_.lift(work_, {a, b, c}, {0.5, 0.5, 0.0}, 0);
        if (!lifted) return refuse(OpRefusal::PatchFailed);
        sp = *lifted;
        // the new vertex in the island of the smooth vertices around it, not across a
        // constraint curve between chords of M (docs/DESIGN.md#constraint-curves)
        for (const auto w : {a, b, c, d})
            if (w.is_valid() && work_.type(w) == VertexType::Smooth &&
                !map_.features().same_island(work_.surface(w).face, sp.face))
                return refuse(OpRefusal::Feature);
    }
    const Vec3 x = map_.position(sp);
    const VertexType type = feature ? VertexType::Curve : VertexType::Smooth;

    // geometry and fidelity of the would-be faces (a,m,c), (m,b,c), (b,m,d), (m,a,d)
    const Vec3 &xa = m.point(a), &xb = m.point(b), &xc = m.point(c);
    auto admissible = [&](const Vec3& x0, TriMesh::VertexHandle v1, const Vec3& x1, TriMesh::VertexHandle v2,
                          const Vec3& x2) {
        // the new vertex at corner 0, then two existing vertices
        FaceSample f;
        f.x[0] = x0;
        f.x[1] = x1;
        f.x[2] = x2;
        const Vec3 nf = unit_normal(x0, x1, x2);
        f.n[0] = map_.normal_facing(type, sp, curve, arc, -1, nf);
        f.n[1] = map_.normal_facing(work_, v1, nf);
        f.n[2] = map_.normal_facing(work_, v2, nf);
        if (max_error) return fidelity_error(f, fidelity_) < *max_error;
        return is_admissible(f, fidelity_, map_.min_twice_area());
    };
    const Vec3 n_left = unit_normal(xa, xb, xc);
    if (!((unit_normal(x, xc, xa) | n_left) > 0.0) || !((unit_normal(x, xb, xc) | n_left) > 0.0))
        return refuse(OpRefusal::Geometry);
    if (!admissible(x, c, xc, a, xa) || !admissible(x, b, xb, c, xc)) return refuse(OpRefusal::Inadmissible);
    if (has_d) {
        const Vec3& xd = m.point(d);
        const Vec3 n_right = unit_normal(xb, xa, xd);
        if (!((unit_normal(x, xd, xb) | n_right) > 0.0) || !((unit_normal(x, xa, xd) | n_right) > 0.0))
            return refuse(OpRefusal::Geometry);
        if (!admissible(x, d, xd, b, xb) || !admissible(x, a, xa, d, xd))
            return refuse(OpRefusal::Inadmissible);
    }

    // topology: OpenMesh leaves the new elements' properties undefined, so set every one
    const auto v = m.add_vertex(x);
    m.split(e, v);
    work_.set_surface(v, sp, map_.normal(sp));
    work_.set_type(v, type);
    work_.set_curve_position(v, feature ? curve : -1, arc);
    work_.set_origin(v, -1);
    for (auto g : m.voh_range(v)) {
        const auto to = m.to_vertex_handle(g);
        const bool half = to == a || to == b;  // the two halves of e; the others cross it
        work_.set_feature(m.edge_handle(g), half && feature);
        work_.set_edge_curve(m.edge_handle(g), half && feature ? curve : -1);
    }
    if (created) *created = v;
    return refuse(OpRefusal::None);
}

// ---------------------------------------------------------------------------------------------
// collapse

// Topology (the link condition, OpenMesh's boundary rules, the valences that result) and the
// feature rules of collapse(h) (docs/DESIGN.md#local-operations).
OpRefusal LocalOps::check_collapse_connectivity(TriMesh::HalfedgeHandle h) const
{
    const TriMesh& m = work_.mesh;
    const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
    const auto e = m.edge_handle(h);
    // topology: the link condition and OpenMesh's boundary rules
    if (!collapse_ok(m, h)) return OpRefusal::Topology;
    const auto o = m.opposite_halfedge_handle(h);
    const bool boundary_edge = m.is_boundary(e);
    const TriMesh::VertexHandle c =
        m.face_handle(h).is_valid() ? m.to_vertex_handle(m.next_halfedge_handle(h)) : TriMesh::VertexHandle();
    const TriMesh::VertexHandle d =
        m.face_handle(o).is_valid() ? m.to_vertex_handle(m.next_halfedge_handle(o)) : TriMesh::VertexHandle();
    // resulting valences: interior >= 3, boundary >= 2
    auto min_valence = [&](TriMesh::VertexHandle v) { return m.is_boundary(v) ? 2 : 3; };
    const int merged = valence(m, a) + valence(m, b) - (boundary_edge ? 3 : 4);
    if (merged < min_valence(b)) return OpRefusal::Topology;
    for (auto x : {c, d})
        if (x.is_valid() && valence(m, x) - 1 < min_valence(x)) return OpRefusal::Topology;

    // feature rules: a corner never goes, a curve vertex only along its own curve
    const VertexType ta = work_.type(a), tb = work_.type(b);
    if (ta == VertexType::Corner) return OpRefusal::Feature;
    if (ta == VertexType::Curve) {
        if (!work_.is_feature(e) || work_.edge_curve(e) != work_.curve(a)) return OpRefusal::Feature;
    } else if (work_.is_feature(e)) {
        return OpRefusal::Feature;  // a smooth vertex has no feature edge: never expected
    }
    if (ta != VertexType::Smooth && tb != VertexType::Smooth && !work_.is_feature(e)) return OpRefusal::Feature;
    // a's edges to c and d merge with b's: two feature edges must not become one
    for (auto x : {c, d}) {
        if (!x.is_valid()) continue;
        const auto ea = m.edge_handle(find_halfedge(m, a, x));
        const auto eb = m.edge_handle(find_halfedge(m, b, x));
        if (work_.is_feature(ea) && work_.is_feature(eb)) return OpRefusal::Feature;
    }
    return OpRefusal::None;
}

// Geometry and fidelity of collapse(h): every face that had a = from(h) and keeps existing, now
// with b = to(h).
OpRefusal LocalOps::check_collapse_faces(TriMesh::HalfedgeHandle h, double* min_angle, FaceRule faces) const
{
    const bool repair = faces == FaceRule::Repair;
    const TriMesh& m = work_.mesh;
    const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
    const auto o = m.opposite_halfedge_handle(h);
    const Vec3 xb = m.point(b);
    // An edge far shorter than a's others joins two vertices that are one point of the surface
    // (seams of scans and CAD exports): the collapse moves M by at most its length, and the
    // normals of the needles around it say nothing, so only topology and fold-over decide.
    // (docs/DESIGN.md#tiny-edges)
    int tiny_state = -1;  // computed when a test would refuse
    auto tiny = [&] {
        if (tiny_state < 0) {
            double others = 0.0;
            int n = 0;
            for (auto w : m.vv_range(a))
                if (w != b) {
                    others += (m.point(w) - m.point(a)).norm();
                    ++n;
                }
            tiny_state = n > 0 && (xb - m.point(a)).norm() < tiny_edge_ratio_ * others / n;
        }
        return tiny_state == 1;
    };
    double smallest = M_PI;
    // the worst fidelity error around a, computed only if a new face fails the test
    double old_error = -1.0;
    auto worst_old_error = [&] {
        if (old_error < 0.0) {
            old_error = 1.0;
            for (auto f : m.vf_range(a)) old_error = std::max(old_error, face_error(f));
        }
        return old_error;
    };
    for (auto g : m.voh_range(a)) {
        const auto f = m.face_handle(g);
        if (!f.is_valid() || f == m.face_handle(h) || f == m.face_handle(o)) continue;
        const auto p = m.to_vertex_handle(g);
        const auto q = m.to_vertex_handle(m.next_halfedge_handle(g));
        const Vec3 &xp = m.point(p), &xq = m.point(q);
        if (!((unit_normal(xb, xp, xq) | unit_normal(m.point(a), xp, xq)) > 0.0)) return OpRefusal::Geometry;
        // no face may end up with three feature edges (its edge p-q first: it is rarely one, and
        // the others need walks around b)
        const auto ep = find_halfedge(m, b, p);
        if (work_.is_feature(m.edge_handle(m.next_halfedge_handle(g)))) {
            const auto eq = find_halfedge(m, q, b);
            const bool fp = work_.is_feature(m.edge_handle(g)) || (ep.is_valid() && work_.is_feature(m.edge_handle(ep)));
            const bool fq = (eq.is_valid() && work_.is_feature(m.edge_handle(eq))) ||
                            work_.is_feature(m.edge_handle(m.prev_halfedge_handle(g)));
            if (fp && fq) return OpRefusal::Feature;
        }
        if (!face_admissible(b, xb, p, xp, q, xq) && !face_admissible(b, xb, p, xp, q, xq, worst_old_error()) &&
            !(repair && faces_surface(b, xb, p, xp, q, xq) && edge_near_surface(b, xb, p, xp, q) &&
              edge_near_surface(b, xb, q, xq, p)) &&
            !tiny())
            return OpRefusal::Inadmissible;
        // a's edge to p becomes b's: it may now bridge between two feature vertices
        if (!ep.is_valid() && !work_.is_feature(m.edge_handle(g)) && !bridge_ok(b, xb, p, xp, q) &&
            !tiny())
            return OpRefusal::Inadmissible;
        smallest = std::min(smallest, min_triangle_angle(xb, xp, xq));
    }
    if (min_angle) *min_angle = smallest;
    return OpRefusal::None;
}

OpRefusal LocalOps::check_collapse(TriMesh::HalfedgeHandle h, double* min_angle, FaceRule faces) const
{
    const OpRefusal r = check_collapse_connectivity(h);
    return r != OpRefusal::None ? r : check_collapse_faces(h, min_angle, faces);
}

OpRefusal LocalOps::collapse(TriMesh::HalfedgeHandle h, FaceRule faces)
{
    const OpRefusal r = check_collapse(h, nullptr, faces);
    if (r != OpRefusal::None) {
        stats_.collapses.count(r);
        return r;
    }
    apply_collapse(h);
    return OpRefusal::None;
}

void LocalOps::apply_collapse(TriMesh::HalfedgeHandle h)
{
    TriMesh& m = work_.mesh;
    const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
    const auto o = m.opposite_halfedge_handle(h);
    // the edges a-x and b-x (x = c, d) merge into one: it is a feature if either was
    struct Merge {
        TriMesh::VertexHandle x;
        bool feature;
        int curve;
    };
    std::vector<Merge> merges;
    for (auto g : {h, o}) {
        if (!m.face_handle(g).is_valid()) continue;
        const auto x = m.to_vertex_handle(m.next_halfedge_handle(g));
        const auto ea = m.edge_handle(find_halfedge(m, a, x));
        const auto eb = m.edge_handle(find_halfedge(m, b, x));
        const bool fa = work_.is_feature(ea), fb = work_.is_feature(eb);
        merges.push_back({x, fa || fb, fa ? work_.edge_curve(ea) : work_.edge_curve(eb)});
    }
    m.collapse(h);
    for (const Merge& g : merges) {
        const auto he = find_halfedge(m, b, g.x);
        ESR_CHECK(he.is_valid(), "collapse lost the edge to vertex " << g.x.idx());
        work_.set_feature(m.edge_handle(he), g.feature);
        work_.set_edge_curve(m.edge_handle(he), g.feature ? g.curve : -1);
    }
    stats_.collapses.count(OpRefusal::None);
}

OpRefusal LocalOps::collapse_edge(TriMesh::EdgeHandle e, FaceRule faces)
{
    TriMesh& m = work_.mesh;
    const auto h0 = m.halfedge_handle(e, 0), h1 = m.halfedge_handle(e, 1);
    double angle0 = -1.0, angle1 = -1.0;
    const OpRefusal r0 = check_collapse(h0, &angle0, faces);
    const OpRefusal r1 = check_collapse(h1, &angle1, faces);
    if (r0 != OpRefusal::None && r1 != OpRefusal::None) {
        stats_.collapses.count(r0);
        return r0;
    }
    const auto h = r1 != OpRefusal::None || (r0 == OpRefusal::None && angle0 >= angle1) ? h0 : h1;
    apply_collapse(h);  // checked above
    return OpRefusal::None;
}

}  // namespace esr
