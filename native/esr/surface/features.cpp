#include "esr/surface/features.h"

#include "esr/core/angles.h"
#include "esr/core/errors.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace esr {

std::vector<int> face_islands(const TriMesh& mesh, const std::vector<char>& is_constraint_edge)
{
    std::vector<int> island(mesh.n_faces(), -1);
    std::vector<TriMesh::FaceHandle> stack;
    int next = 0;
    for (const auto seed : mesh.faces()) {
        if (island[seed.idx()] >= 0) continue;
        island[seed.idx()] = next;
        stack.assign(1, seed);
        while (!stack.empty()) {  // each face is pushed once: bounded by the face count
            const auto f = stack.back();
            stack.pop_back();
            for (const auto h : mesh.fh_range(f)) {
                const auto e = mesh.edge_handle(h);
                if (!is_constraint_edge.empty() && is_constraint_edge[e.idx()]) continue;
                const auto g = mesh.opposite_face_handle(h);
                if (!g.is_valid() || island[g.idx()] >= 0) continue;
                island[g.idx()] = next;
                stack.push_back(g);
            }
        }
        ++next;
    }
    return island;
}

Vec3 face_normal(const TriMesh& mesh, TriMesh::FaceHandle f)
{
    const auto h = mesh.halfedge_handle(f);
    const Vec3& a = mesh.point(mesh.from_vertex_handle(h));
    const Vec3& b = mesh.point(mesh.to_vertex_handle(h));
    const Vec3& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
    Vec3 n = (b - a) % (c - a);
    const double len = n.norm();
    return len > 0.0 ? n / len : Vec3(0.0);
}

double corner_angle(const TriMesh& mesh, TriMesh::HalfedgeHandle h)
{
    const Vec3& v = mesh.point(mesh.to_vertex_handle(h));
    const Vec3 a = mesh.point(mesh.from_vertex_handle(h)) - v;
    const Vec3 b = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h))) - v;
    return angle_between(a, b);
}

double angle_sum(const TriMesh& mesh, TriMesh::VertexHandle v)
{
    double total = 0.0;
    for (auto h : mesh.vih_range(v))
        if (mesh.face_handle(h).is_valid()) total += corner_angle(mesh, h);
    return total;
}

double angle_deficit(const TriMesh& mesh, TriMesh::VertexHandle v) { return 2.0 * M_PI - angle_sum(mesh, v); }

namespace {

// The feature edges at v in counter-clockwise order, as outgoing halfedges.
int count_feature_edges(const TriMesh& m, const std::vector<char>& feature, TriMesh::VertexHandle v)
{
    int n = 0;
    for (auto h : m.voh_range(v)) n += feature[m.edge_handle(h).idx()] != 0;
    return n;
}

// Angle-weighted sector normals at v: walk the outgoing halfedges counter-clockwise starting at a
// feature edge; the faces between two consecutive feature edges form one sector.
void sector_normals(const TriMesh& m, const std::vector<char>& feature, const std::vector<Vec3>& fn,
                    TriMesh::VertexHandle v, std::vector<Vec3>& corner_normal)
{
    TriMesh::HalfedgeHandle start;
    for (auto h : m.voh_range(v))
        if (feature[m.edge_handle(h).idx()]) {
            start = h;
            break;
        }
    if (!start.is_valid()) start = m.halfedge_handle(v);  // smooth vertex: one sector all round
    if (!start.is_valid()) return;                       // isolated vertex

    std::vector<TriMesh::HalfedgeHandle> sector;  // corner halfedges (pointing to v)
    Vec3 sum(0.0);
    auto close_sector = [&] {
        const double len = sum.norm();
        Vec3 n = len > 0.0 ? sum / len : Vec3(0.0);
        if (len == 0.0 && !sector.empty()) n = fn[m.face_handle(sector.front()).idx()];
        for (auto c : sector) corner_normal[c.idx()] = n;
        sector.clear();
        sum = Vec3(0.0);
    };
    auto h = start;
    const std::size_t n_out = valence(m, v);
    for (std::size_t step = 0; step <= n_out; ++step) {
        if (m.face_handle(h).is_valid()) {
            // The face on the left of outgoing h; its corner at v is prev(h).
            const auto corner = m.prev_halfedge_handle(h);
            sector.push_back(corner);
            sum += corner_angle(m, corner) * fn[m.face_handle(h).idx()];
        }
        h = m.ccw_rotated_halfedge_handle(h);
        if (h == start) break;
        if (feature[m.edge_handle(h).idx()]) close_sector();
    }
    close_sector();
}

// Walking a chain of feature edges: the (last) feature halfedge out of `at` other than the edge
// the walk came in by; invalid at a dead end.
TriMesh::HalfedgeHandle next_feature_halfedge(const TriMesh& m, const std::vector<char>& feature,
                                              TriMesh::VertexHandle at, TriMesh::EdgeHandle came)
{
    TriMesh::HalfedgeHandle next;
    for (auto h : m.voh_range(at))
        if (feature[m.edge_handle(h).idx()] && m.edge_handle(h) != came) next = h;
    return next;
}

// Removes detected feature chains that start at a dangling end (a vertex with one feature edge)
// and reach a junction or another end within `max_edges` edges. Boundary edges stay.
void drop_noise_chains(const TriMesh& m, std::vector<char>& feature, int max_edges)
{
    if (max_edges <= 0) return;
    for (std::size_t round = 0; round < m.n_edges(); ++round) {
        std::size_t removed = 0;
        for (auto v : m.vertices()) {
            if (count_feature_edges(m, feature, v) != 1) continue;
            std::vector<TriMesh::EdgeHandle> chain;
            TriMesh::VertexHandle at = v;
            TriMesh::EdgeHandle came;
            bool boundary = false;
            for (int step = 0; step <= max_edges; ++step) {
                const auto next = next_feature_halfedge(m, feature, at, came);
                if (!next.is_valid()) break;
                came = m.edge_handle(next);
                boundary = boundary || m.is_boundary(came);
                chain.push_back(came);
                at = m.to_vertex_handle(next);
                if (count_feature_edges(m, feature, at) != 2) break;
            }
            if (boundary || chain.empty() || static_cast<int>(chain.size()) > max_edges) continue;
            for (auto e : chain) feature[e.idx()] = 0;
            removed += chain.size();
        }
        if (removed == 0) break;
    }
}

// Removes detected creases that touch no other crease, chains from a free end (one feature edge)
// through vertices with two to another free end, and closed loops of such vertices, when they
// are shorter than min_length. Each walk stops at that length. Boundary edges stay.
std::size_t drop_short_isolated_creases(const TriMesh& m, std::vector<char>& feature, double min_length)
{
    if (!(min_length > 0.0)) return 0;
    std::size_t removed = 0;
    std::vector<TriMesh::EdgeHandle> chain;
    for (auto v : m.vertices()) {
        const int start_edges = count_feature_edges(m, feature, v);
        if (start_edges != 1 && start_edges != 2) continue;
        chain.clear();
        TriMesh::VertexHandle at = v;
        TriMesh::EdgeHandle came;
        bool boundary = false, isolated = false;
        double length = 0.0;
        for (std::size_t step = 0; step < m.n_edges() && length < min_length; ++step) {
            const auto next = next_feature_halfedge(m, feature, at, came);
            if (!next.is_valid()) break;
            came = m.edge_handle(next);
            boundary = boundary || m.is_boundary(came);
            chain.push_back(came);
            length += m.calc_edge_length(came);
            at = m.to_vertex_handle(next);
            if (start_edges == 2 && at == v) {  // back at the start: a closed loop
                isolated = true;
                break;
            }
            const int n = count_feature_edges(m, feature, at);
            if (n != 2) {
                isolated = n == 1 && start_edges == 1;  // reached another free end
                break;
            }
        }
        if (boundary || !isolated || !(length < min_length)) continue;
        for (auto e : chain) feature[e.idx()] = 0;
        removed += chain.size();
    }
    return removed;
}

// A face whose two feature edges meet at an angle under max_angle is a wedge between two
// creases that no remesh keeping both can widen: the edge of the lower dihedral angle stops
// being a feature (docs/DESIGN.md#wedges). Returns the number dropped.
std::size_t drop_wedges(const TriMesh& m, std::vector<char>& feature, const std::vector<Vec3>& fn, double max_angle)
{
    auto dihedral = [&](TriMesh::EdgeHandle e) {
        const auto f0 = m.face_handle(m.halfedge_handle(e, 0)), f1 = m.face_handle(m.halfedge_handle(e, 1));
        return f0.is_valid() && f1.is_valid() ? angle_between(fn[f0.idx()], fn[f1.idx()]) : M_PI;
    };
    std::size_t dropped = 0;
    for (auto f : m.faces()) {
        for (auto h : m.fh_range(f)) {
            // h and next(h) meet at to(h); the face's angle there is between -h and next(h)
            const auto g = m.next_halfedge_handle(h);
            const auto e1 = m.edge_handle(h), e2 = m.edge_handle(g);
            if (!feature[e1.idx()] || !feature[e2.idx()] || m.is_boundary(e1) || m.is_boundary(e2)) continue;
            const Vec3& x = m.point(m.to_vertex_handle(h));
            const double angle = angle_between(m.point(m.from_vertex_handle(h)) - x, m.point(m.to_vertex_handle(g)) - x);
            if (angle >= max_angle) continue;
            feature[(dihedral(e1) < dihedral(e2) ? e1 : e2).idx()] = 0;
            ++dropped;
            break;
        }
    }
    return dropped;
}

// Cone tips closer than `spacing` to a corner kept before them (the other corners first, then
// the tips by falling deficit) become smooth again: two fixed vertices a fraction of a result
// edge apart make every face on their edge a needle (the feline's claws have tips 0.12 and 0.24
// result edges apart: faces of 11-14 deg on every seed). Returns the number demoted.
std::size_t thin_cone_tips(const TriMesh& m, std::vector<std::pair<double, TriMesh::VertexHandle>> tips,
                           double spacing, std::vector<VertexType>& type)
{
    if (!(spacing > 0.0) || tips.empty()) return 0;
    // a grid of cells `spacing` wide: a kept corner within `spacing` is in one of 27 cells
    auto cell = [&](const Vec3& x) {
        return std::array<long long, 3>{static_cast<long long>(std::floor(x[0] / spacing)),
                                        static_cast<long long>(std::floor(x[1] / spacing)),
                                        static_cast<long long>(std::floor(x[2] / spacing))};
    };
    std::map<std::array<long long, 3>, std::vector<TriMesh::VertexHandle>> kept;
    std::vector<char> is_tip(m.n_vertices(), 0);
    for (const auto& t : tips) is_tip[t.second.idx()] = 1;
    for (auto v : m.vertices())
        if (type[v.idx()] == VertexType::Corner && !is_tip[v.idx()]) kept[cell(m.point(v))].push_back(v);
    std::sort(tips.begin(), tips.end(), [](const auto& a, const auto& b) {
        return a.first > b.first || (a.first == b.first && a.second.idx() < b.second.idx());
    });
    std::size_t demoted = 0;
    for (const auto& [deficit, v] : tips) {
        const Vec3& x = m.point(v);
        const auto c = cell(x);
        bool near = false;
        for (long long dx = -1; dx <= 1 && !near; ++dx)
            for (long long dy = -1; dy <= 1 && !near; ++dy)
                for (long long dz = -1; dz <= 1 && !near; ++dz) {
                    const auto it = kept.find({c[0] + dx, c[1] + dy, c[2] + dz});
                    if (it == kept.end()) continue;
                    for (auto w : it->second)
                        if ((m.point(w) - x).norm() < spacing) near = true;
                }
        if (near) {
            type[v.idx()] = VertexType::Smooth;
            ++demoted;
        } else {
            kept[c].push_back(v);
        }
    }
    return demoted;
}

// The edge joining vertices a and b, or InvalidInputError naming the pair as `what`.
TriMesh::EdgeHandle edge_of(const TriMesh& m, int a, int b, const char* what)
{
    const int n = static_cast<int>(m.n_vertices());
    if (a < 0 || b < 0 || a >= n || b >= n)
        throw InvalidInputError(std::string(what) + " (" + std::to_string(a) + ", " + std::to_string(b) +
                                ") refers to a vertex out of range [0, " + std::to_string(n) + ")");
    const auto h = find_halfedge(m, TriMesh::VertexHandle(a), TriMesh::VertexHandle(b));
    if (!h.is_valid())
        throw InvalidInputError(std::string(what) + " (" + std::to_string(a) + ", " + std::to_string(b) +
                                ") is not an edge of the mesh");
    return m.edge_handle(h);
}

// Feature edges: boundary edges, edges whose faces' normals differ by more than the feature angle
// (less noise chains, short isolated creases and wedges), and the caller's marked edges: the
// creases. Then the caller's constraint edges, which are features but not creases.
void find_feature_edges(const TriMesh& m, const std::vector<Vec3>& fn, const FeatureOptions& options,
                        const std::vector<std::pair<int, int>>& marked_edges,
                        const std::vector<std::pair<int, int>>& constraint_edges, Poller& poll, Features& out)
{
    for (auto e : m.edges()) {
        poll();
        if (m.is_boundary(e)) {
            out.is_feature_edge[e.idx()] = 1;
            continue;
        }
        const auto f0 = m.face_handle(m.halfedge_handle(e, 0));
        const auto f1 = m.face_handle(m.halfedge_handle(e, 1));
        if (angle_between(fn[f0.idx()], fn[f1.idx()]) > options.feature_angle_rad) out.is_feature_edge[e.idx()] = 1;
    }
    poll.now();
    drop_noise_chains(m, out.is_feature_edge, options.max_noise_chain_edges);
    poll.now();
    drop_short_isolated_creases(m, out.is_feature_edge, options.min_isolated_crease_length);
    // creases meeting at tiny angles (folds of organic inputs: cow 2.8 deg, triceratops 2.0)
    if (drop_wedges(m, out.is_feature_edge, fn, options.min_wedge_angle_rad) > 0)
        drop_noise_chains(m, out.is_feature_edge, options.max_noise_chain_edges);
    for (const auto& [a, b] : marked_edges) out.is_feature_edge[edge_of(m, a, b, "marked edge").idx()] = 1;
    out.is_crease_edge = out.is_feature_edge;
    for (const auto& [a, b] : constraint_edges) {
        const auto e = edge_of(m, a, b, "constraint edge");
        out.is_constraint_edge[e.idx()] = 1;
        out.is_feature_edge[e.idx()] = 1;
    }
    for (char f : out.is_feature_edge) out.feature_edge_count += f != 0;
}

// Walks the chain of feature edges that leaves its start by h for at most arc length `span`,
// through vertices with exactly two feature edges, calling visit(vertex) for each vertex
// passed. Returns the point at `span`, or nullopt when the chain ends (at a corner, a junction
// or a dead end) before.
template <class Visit>
std::optional<Vec3> walk_chain(const TriMesh& m, const std::vector<char>& feature, TriMesh::HalfedgeHandle h,
                               double span, Visit&& visit)
{
    double arc = 0.0;
    for (std::size_t step = 0; step < m.n_edges(); ++step) {
        const Vec3& a = m.point(m.from_vertex_handle(h));
        const Vec3& b = m.point(m.to_vertex_handle(h));
        const double length = (b - a).norm();
        if (arc + length >= span) return length > 0.0 ? a + ((span - arc) / length) * (b - a) : b;
        arc += length;
        const auto at = m.to_vertex_handle(h);
        if (count_feature_edges(m, feature, at) != 2) return std::nullopt;
        visit(at);
        const auto next = next_feature_halfedge(m, feature, at, m.edge_handle(h));
        if (!next.is_valid()) return std::nullopt;
        h = next;
    }
    return std::nullopt;
}

// The corners inside constraint curves (docs/DESIGN.md#constraint-curves): a border of a face
// set zig-zags along the input's edges, so its turn at v is taken between the chords to the
// points `span` away along it either way, and of the vertices of one turn only the sharpest is a
// corner (ties to the lower index). Within `span` of a curve's end the chord is too short to
// tell a turn from the zig-zag, and the end is a corner already: no corner there.
void constraint_corners(const TriMesh& m, const FeatureOptions& options, const std::vector<TriMesh::VertexHandle>& inside,
                        Poller& poll, Features& out)
{
    std::vector<double> turn(m.n_vertices(), -1.0);
    for (const auto v : inside) {
        poll();
        std::optional<Vec3> ends[2];
        int k = 0;
        for (auto h : m.voh_range(v))
            if (out.is_feature_edge[m.edge_handle(h).idx()] && k < 2)
                ends[k++] = walk_chain(m, out.is_feature_edge, h, options.constraint_turn_span, [](auto) {});
        const Vec3& x = m.point(v);
        if (ends[0] && ends[1]) turn[v.idx()] = angle_between(x - *ends[0], *ends[1] - x);
    }
    for (const auto v : inside) {
        poll();
        if (!(turn[v.idx()] > options.corner_angle_rad)) continue;
        bool sharpest = true;
        for (auto h : m.voh_range(v))
            if (out.is_feature_edge[m.edge_handle(h).idx()])
                walk_chain(m, out.is_feature_edge, h, options.constraint_turn_span, [&](TriMesh::VertexHandle u) {
                    const double t = turn[u.idx()];
                    if (t > turn[v.idx()] || (t == turn[v.idx()] && u.idx() < v.idx())) sharpest = false;
                });
        if (!sharpest) continue;
        out.vertex_type[v.idx()] = VertexType::Corner;
        ++out.corner_count;
        --out.curve_vertex_count;
    }
}

// True if both feature edges of v (which has two) are constraint edges and neither is a crease.
bool inside_constraint_curve(const TriMesh& m, const Features& out, TriMesh::VertexHandle v)
{
    for (auto h : m.voh_range(v)) {
        const auto e = m.edge_handle(h).idx();
        if (out.is_feature_edge[e] && (!out.is_constraint_edge[e] || out.is_crease_edge[e])) return false;
    }
    return true;
}

// Vertex classes: curve vertices on two feature edges, corners on one or three or more, at sharp
// turns of a curve and at cone tips; the rest smooth.
void classify_vertices(const TriMesh& m, const FeatureOptions& options, Poller& poll, Features& out)
{
    std::vector<TriMesh::VertexHandle> inside_constraints;  // their turns are taken at a span
    std::vector<std::pair<double, TriMesh::VertexHandle>> cone_tips;  // (deficit, vertex)
    poll.now();
    for (auto v : m.vertices()) {
        poll();
        const int n_feature = count_feature_edges(m, out.is_feature_edge, v);
        VertexType type = VertexType::Smooth;
        if (n_feature == 2 && options.constraint_turn_span > 0.0 && inside_constraint_curve(m, out, v)) {
            type = VertexType::Curve;
            inside_constraints.push_back(v);
        } else if (n_feature == 2) {
            type = VertexType::Curve;
            // a sharp turn of the curve makes a corner
            Vec3 ends[2];
            int k = 0;
            for (auto h : m.voh_range(v))
                if (out.is_feature_edge[m.edge_handle(h).idx()]) ends[k++] = m.point(m.to_vertex_handle(h));
            const Vec3& x = m.point(v);
            const bool on_boundary = m.is_boundary(v);
            if ((options.boundary_corners || !on_boundary) &&
                angle_between(x - ends[0], ends[1] - x) > options.corner_angle_rad)
                type = VertexType::Corner;
            // a boundary vertex with a single face is the tip of a spike
            if (m.is_boundary(v) && valence(m, v) == 2) type = VertexType::Corner;
        } else if (n_feature != 0) {
            type = VertexType::Corner;
        } else if (options.cone_deficit_rad > 0.0 && !m.is_boundary(v)) {
            const double deficit = angle_deficit(m, v);
            if (deficit > options.cone_deficit_rad) {
                type = VertexType::Corner;  // the tip of a cone
                cone_tips.emplace_back(deficit, v);
            }
        }
        out.vertex_type[v.idx()] = type;
        out.corner_count += type == VertexType::Corner;
        out.curve_vertex_count += type == VertexType::Curve;
    }

    out.corner_count -= thin_cone_tips(m, cone_tips, options.min_cone_tip_spacing, out.vertex_type);
    constraint_corners(m, options, inside_constraints, poll, out);
}

// Feature curves: chains from a corner to a corner, then closed loops.
void trace_curves(const TriMesh& m, Features& out)
{
    auto walk = [&](TriMesh::HalfedgeHandle h) {
        FeatureCurve curve;
        curve.arc_length.push_back(0.0);
        const int id = static_cast<int>(out.curves.size());
        for (std::size_t step = 0; step < m.n_edges(); ++step) {
            const auto e = m.edge_handle(h);
            if (out.curve_of_edge[e.idx()] >= 0) break;  // back at the start of a loop
            out.curve_of_edge[e.idx()] = id;
            curve.halfedges.push_back(h);
            curve.arc_length.push_back(curve.arc_length.back() + m.calc_edge_length(e));
            const auto v = m.to_vertex_handle(h);
            if (out.vertex_type[v.idx()] != VertexType::Curve) break;  // reached a corner
            TriMesh::HalfedgeHandle next;
            for (auto g : m.voh_range(v))
                if (out.is_feature_edge[m.edge_handle(g).idx()] && m.edge_handle(g) != e) next = g;
            ESR_CHECK(next.is_valid(), "curve vertex " << v.idx() << " has one feature edge");
            h = next;
        }
        curve.closed = m.to_vertex_handle(curve.halfedges.back()) == m.from_vertex_handle(curve.halfedges.front()) &&
                       out.vertex_type[m.from_vertex_handle(curve.halfedges.front()).idx()] == VertexType::Curve;
        out.curves.push_back(std::move(curve));
    };
    for (auto v : m.vertices()) {
        if (out.vertex_type[v.idx()] != VertexType::Corner) continue;
        for (auto h : m.voh_range(v))
            if (out.is_feature_edge[m.edge_handle(h).idx()] && out.curve_of_edge[m.edge_handle(h).idx()] < 0) walk(h);
    }
    for (auto e : m.edges())
        if (out.is_feature_edge[e.idx()] && out.curve_of_edge[e.idx()] < 0) walk(m.halfedge_handle(e, 0));
}

}  // namespace

Features detect_features(const TriMesh& m, const FeatureOptions& options,
                         const std::vector<std::pair<int, int>>& marked_edges, Progress* progress,
                         const std::vector<std::pair<int, int>>& constraint_edges)
{
    Poller poll(progress);
    Features out;
    out.is_feature_edge.assign(m.n_edges(), 0);
    out.is_constraint_edge.assign(m.n_edges(), 0);
    out.vertex_type.assign(m.n_vertices(), VertexType::Smooth);
    out.curve_of_edge.assign(m.n_edges(), -1);
    out.corner_normal.assign(m.n_halfedges(), Vec3(0.0));

    std::vector<Vec3> fn(m.n_faces());
    for (auto f : m.faces()) {
        poll();
        fn[f.idx()] = face_normal(m, f);
    }
    find_feature_edges(m, fn, options, marked_edges, constraint_edges, poll, out);
    classify_vertices(m, options, poll, out);
    // sector normals, bounded by creases only: a constraint edge changes no normal
    for (auto v : m.vertices()) {
        poll();
        sector_normals(m, out.is_crease_edge, fn, v, out.corner_normal);
    }
    trace_curves(m, out);
    if (!constraint_edges.empty()) out.face_island = face_islands(m, out.is_constraint_edge);
    return out;
}

}  // namespace esr
