#include "esr/tracking/surface_map.h"

#include "esr/core/errors.h"
#include "esr/metrics/metrics.h"

#include <algorithm>
#include <cmath>

namespace esr {

SurfaceMap::SurfaceMap(const TriMesh& original, const Features& features, const PnSurface& pn,
                       std::size_t patch_lifetime, std::uint64_t random_seed, PatchOptions patch_options)
    : original_(original), features_(features), pn_(pn), pool_(original, patch_lifetime, patch_options),
      random_state_(random_seed)
{
    bbox_diagonal_ = esr::bbox_diagonal(original);
    min_twice_area_ = 1e-12 * bbox_diagonal_ * bbox_diagonal_;
}

std::optional<SurfacePoint> SurfaceMap::lift(const WorkMesh& work, const std::array<TriMesh::VertexHandle, 3>& u,
                                             const Bary& b, int start)
{
    ++stats_.lifts;
    const SurfacePoint* s[3] = {&work.surface(u[0]), &work.surface(u[1]), &work.surface(u[2])};
    // same original face: the map is affine there, no patch is needed
    if (s[0]->face == s[1]->face && s[1]->face == s[2]->face) {
        ++stats_.same_face_lifts;
        SurfacePoint out;
        out.face = s[0]->face;
        for (int c = 0; c < 3; ++c) out.bary[c] = b[0] * s[0]->bary[c] + b[1] * s[1]->bary[c] + b[2] * s[2]->bary[c];
        out.bary = clamp_bary(out.bary);
        return out;
    }
    std::array<int, 3> local{};
    const Patch* patch = pool_.find_or_build(s[0]->face, s[1]->face, s[2]->face, local);
    if (!patch) {
        ++stats_.patch_failures;
        return std::nullopt;
    }
    ++stats_.patch_lifts;
    Eigen::Vector2d q = Eigen::Vector2d::Zero();
    for (int m = 0; m < 3; ++m) q += b[m] * patch->uv_of(local[m], s[m]->bary);
    const PatchLocation loc = locate_in_patch(*patch, q, local[std::clamp(start, 0, 2)], random_state_);
    stats_.walk_faces_visited += static_cast<std::size_t>(loc.faces_visited);
    stats_.walks_outside += loc.outside;
    return SurfacePoint{patch->faces[loc.local_face], loc.bary};
}

Bary SurfaceMap::bary_on_edge(TriMesh::FaceHandle f, TriMesh::VertexHandle a, double wa, TriMesh::VertexHandle b,
                              double wb) const
{
    Bary out{0.0, 0.0, 0.0};
    const auto c = face_corners(original_, f);
    for (int i = 0; i < 3; ++i) {
        const auto v = original_.to_vertex_handle(c[i]);
        if (v == a) out[i] = wa;
        if (v == b) out[i] = wb;
    }
    return out;
}

double SurfaceMap::wrap_arc(int curve_id, double s) const
{
    const FeatureCurve& curve = features_.curves[curve_id];
    const double length = curve.length();
    if (curve.closed && length > 0.0) {
        s = std::fmod(s, length);
        if (s < 0.0) s += length;
        return s;
    }
    return std::clamp(s, 0.0, length);
}

SurfacePoint SurfaceMap::point_on_curve(int curve_id, double s) const
{
    const FeatureCurve& curve = features_.curves[curve_id];
    s = wrap_arc(curve_id, s);
    const auto& S = curve.arc_length;
    std::size_t j = static_cast<std::size_t>(std::upper_bound(S.begin(), S.end(), s) - S.begin());
    j = std::clamp<std::size_t>(j, 1, curve.halfedges.size()) - 1;
    const double seg = S[j + 1] - S[j];
    const double t = seg > 0.0 ? std::clamp((s - S[j]) / seg, 0.0, 1.0) : 0.0;
    const auto g = curve.halfedges[j];
    SurfacePoint out;
    out.face = original_.face_handle(g);
    if (!out.face.is_valid()) out.face = original_.opposite_face_handle(g);
    out.bary = bary_on_edge(out.face, original_.from_vertex_handle(g), 1.0 - t, original_.to_vertex_handle(g), t);
    return out;
}

double SurfaceMap::arc_offset(const WorkMesh& work, TriMesh::VertexHandle v, TriMesh::VertexHandle u) const
{
    const int c = work.curve(v);
    const FeatureCurve& curve = features_.curves[c];
    const bool on_curve = work.type(u) == VertexType::Curve && work.curve(u) == c;
    const bool at_end = work.origin(u) == original_.from_vertex_handle(curve.halfedges.front()).idx() ||
                        work.origin(u) == original_.to_vertex_handle(curve.halfedges.back()).idx();
    if (!on_curve && !at_end) return 0.0;  // not a neighbour along this curve: no motion
    const double sv = work.arc(v);
    return shorter_way(c, arc_on_curve(work, u, c, sv) - sv);
}

double SurfaceMap::shorter_way(int curve_id, double d) const
{
    const FeatureCurve& curve = features_.curves[curve_id];
    if (!curve.closed) return d;
    const double L = curve.length();
    if (d > 0.5 * L) d -= L;
    if (d < -0.5 * L) d += L;
    return d;
}

double SurfaceMap::curve_chord_gap(int curve_id, double sa, double sb, const Vec3& xa, const Vec3& xb) const
{
    const FeatureCurve& curve = features_.curves[curve_id];
    const auto& S = curve.arc_length;
    const std::size_t n = curve.halfedges.size();  // curve points 0..n (n = 0 again if closed)
    const double lo = std::min(sa, sb), hi = std::max(sa, sb);
    const Vec3 d = xb - xa;
    const double dd = d.sqrnorm();
    auto gap_to = [&](const Vec3& x) {
        const double t = dd > 0.0 ? std::clamp(((x - xa) | d) / dd, 0.0, 1.0) : 0.0;
        return (x - (xa + t * d)).norm();
    };
    auto point = [&](std::size_t j) {
        return original_.point(j < n ? original_.from_vertex_handle(curve.halfedges[j]) : original_.to_vertex_handle(curve.halfedges[n - 1]));
    };
    // the points strictly inside (lo, hi), found by bisection (a curve may have thousands of
    // points and this runs for every move of a curve vertex); on a closed curve lo and hi may
    // lie outside [0, L), so each copy of the curve shifted by k L that overlaps is searched
    const double L = curve.length();
    const std::size_t last = curve.closed ? n - 1 : n;  // point n of a closed curve is point 0
    double gap = 0.0;
    auto scan = [&](double from, double to) {  // points with from < S[j] < to
        auto j = static_cast<std::size_t>(std::upper_bound(S.begin(), S.end(), from) - S.begin());
        for (; j <= last && S[j] < to; ++j) gap = std::max(gap, gap_to(point(j)));
    };
    if (!curve.closed || !(L > 0.0)) {
        scan(lo, hi);
    } else if (hi - lo >= L) {
        scan(-1.0, L);  // all of it
    } else {
        for (double k = std::floor(lo / L); k * L < hi; k += 1.0) scan(lo - k * L, hi - k * L);
    }
    return gap;
}

double SurfaceMap::arc_on_curve(const WorkMesh& work, TriMesh::VertexHandle v, int curve_id, double near_arc) const
{
    if (work.type(v) == VertexType::Curve && work.curve(v) == curve_id) return work.arc(v);
    const FeatureCurve& curve = features_.curves[curve_id];
    const int start = original_.from_vertex_handle(curve.halfedges.front()).idx();
    const int end = original_.to_vertex_handle(curve.halfedges.back()).idx();
    const bool at_start = work.origin(v) == start, at_end = work.origin(v) == end;
    if (at_start && at_end) return std::abs(near_arc) <= std::abs(curve.length() - near_arc) ? 0.0 : curve.length();
    return at_end ? curve.length() : 0.0;
}

double SurfaceMap::arc_midpoint(const WorkMesh& work, TriMesh::VertexHandle a, TriMesh::VertexHandle b,
                                int curve_id) const
{
    const FeatureCurve& curve = features_.curves[curve_id];
    const double L = curve.length();
    // anchor on a curve vertex when there is one, so a corner's end is chosen relative to it
    if (!(work.type(a) == VertexType::Curve && work.curve(a) == curve_id)) std::swap(a, b);
    const double sa = arc_on_curve(work, a, curve_id, 0.5 * L);
    const double sb = arc_on_curve(work, b, curve_id, sa);
    return sa + 0.5 * shorter_way(curve_id, sb - sa);
}

void SurfaceMap::side_normals(VertexType type, const SurfacePoint& p, int curve_id, double arc, int origin,
                              std::vector<Vec3>& out) const
{
    out.clear();
    switch (type) {
    case VertexType::Smooth: out.push_back(normal(p)); break;
    case VertexType::Curve: {
        const SurfacePoint here = point_on_curve(curve_id, arc);
        out.push_back(normal(here));
        // the face on the other side of the same original edge
        const FeatureCurve& curve = features_.curves[curve_id];
        const auto& S = curve.arc_length;
        double s = arc;
        if (curve.closed && curve.length() > 0.0) {
            s = std::fmod(s, curve.length());
            if (s < 0.0) s += curve.length();
        }
        s = std::clamp(s, 0.0, curve.length());
        std::size_t j = static_cast<std::size_t>(std::upper_bound(S.begin(), S.end(), s) - S.begin());
        j = std::clamp<std::size_t>(j, 1, curve.halfedges.size()) - 1;
        const auto g = curve.halfedges[j];
        for (TriMesh::FaceHandle f : {original_.face_handle(g), TriMesh::FaceHandle(original_.opposite_face_handle(g))}) {
            if (!f.is_valid() || f == here.face) continue;
            const double seg = S[j + 1] - S[j];
            const double t = seg > 0.0 ? std::clamp((s - S[j]) / seg, 0.0, 1.0) : 0.0;
            out.push_back(pn_.normal(f, bary_on_edge(f, original_.from_vertex_handle(g), 1.0 - t,
                                                     original_.to_vertex_handle(g), t)));
        }
        break;
    }
    case VertexType::Corner: {
        const TriMesh::VertexHandle o(origin);
        for (auto h : original_.vih_range(o))
            if (original_.face_handle(h).is_valid()) out.push_back(features_.corner_normal[h.idx()]);
        if (out.empty()) out.push_back(normal(p));
        break;
    }
    }
}

Vec3 SurfaceMap::normal_facing(const WorkMesh& work, TriMesh::VertexHandle v, const Vec3& face_normal) const
{
    if (work.type(v) == VertexType::Smooth) return work.surface_normal(v);
    return normal_facing(work.type(v), work.surface(v), work.curve(v), work.arc(v), work.origin(v), face_normal);
}

Vec3 SurfaceMap::normal_facing(VertexType type, const SurfacePoint& p, int curve, double arc, int origin,
                               const Vec3& face_normal) const
{
    if (type == VertexType::Smooth) return normal(p);
    thread_local std::vector<Vec3> candidates;
    side_normals(type, p, curve, arc, origin, candidates);
    return closest_normal(candidates.data(), candidates.data() + candidates.size(), face_normal);
}

void SurfaceMap::append_side_normals(const WorkMesh& work, TriMesh::VertexHandle v, std::vector<Vec3>& out) const
{
    if (work.type(v) == VertexType::Smooth) {
        out.push_back(work.surface_normal(v));
        return;
    }
    thread_local std::vector<Vec3> sides;
    side_normals(work.type(v), work.surface(v), work.curve(v), work.arc(v), work.origin(v), sides);
    out.insert(out.end(), sides.begin(), sides.end());
}

Vec3 SurfaceMap::closest_normal(const Vec3* first, const Vec3* last, const Vec3& face_normal)
{
    Vec3 best = *first;
    for (const Vec3* n = first; n != last; ++n)
        if ((*n | face_normal) > (best | face_normal)) best = *n;
    return best;
}

}  // namespace esr
