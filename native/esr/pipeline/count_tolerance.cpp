#include "esr/pipeline/count_tolerance.h"

#include "esr/core/errors.h"
#include "esr/pipeline/regularization.h"
#include "esr/pipeline/result_check.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

namespace esr {

namespace {

// The fewest vertices of a triangulated closed orientable surface of genus g (Jungerman and
// Ringel 1980): ceil((7 + sqrt(1 + 48 g)) / 2), except 10 for g = 2.
std::int64_t fewest_closed_vertices(std::int64_t genus)
{
    if (genus <= 0) return 4;
    if (genus == 2) return 10;
    return static_cast<std::int64_t>(std::ceil((7.0 + std::sqrt(1.0 + 48.0 * static_cast<double>(genus))) / 2.0));
}

int find_root(std::vector<int>& parent, int x)
{
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
}

// Flips the edges around `vertices` whose flip lowers the valence energy R, while any does.
void lower_valence_energy_around(StageContext& ctx, const std::vector<TriMesh::VertexHandle>& vertices)
{
    TriMesh& m = ctx.work.mesh;
    std::vector<TriMesh::EdgeHandle> edges;
    for (int sweep = 0; sweep < ctx.tuning.restore_flip_sweeps; ++sweep) {
        bool flipped = false;
        for (auto v : vertices) {
            if (m.status(v).deleted()) continue;
            edges.clear();
            for (auto h : m.voh_range(v)) {
                edges.push_back(m.edge_handle(h));
                if (m.face_handle(h).is_valid()) edges.push_back(m.edge_handle(m.next_halfedge_handle(h)));
            }
            for (auto e : edges)
                if (!m.is_boundary(e) && !ctx.work.is_feature(e) && flip_energy_change(ctx.work, e) < 0 &&
                    ctx.ops.flip(e, FlipRule::AnyAngles) == OpRefusal::None)
                    flipped = true;
        }
        if (!flipped) break;
    }
}

}  // namespace

std::int64_t fewest_vertices(const TriMesh& original, const Features& features)
{
    // components by union of each face's corners
    std::vector<int> parent(original.n_vertices());
    std::iota(parent.begin(), parent.end(), 0);
    for (auto f : original.faces()) {
        const auto h = original.halfedge_handle(f);
        const int a = find_root(parent, original.from_vertex_handle(h).idx());
        for (auto v : original.fv_range(f)) parent[find_root(parent, v.idx())] = a;
    }
    struct Component {
        std::int64_t vertices = 0, edges = 0, faces = 0, boundary_halfedges = 0, loops = 0, corners = 0;
    };
    std::vector<Component> parts(original.n_vertices());
    auto part = [&](TriMesh::VertexHandle v) -> Component& { return parts[find_root(parent, v.idx())]; };
    for (auto v : original.vertices()) {
        if (original.is_isolated(v)) continue;
        ++part(v).vertices;
        if (features.type(v) == VertexType::Corner) ++part(v).corners;
    }
    for (auto e : original.edges()) ++part(original.from_vertex_handle(original.halfedge_handle(e, 0))).edges;
    for (auto f : original.faces()) ++part(original.from_vertex_handle(original.halfedge_handle(f))).faces;
    // boundary loops: each boundary halfedge cycle once, walked from its first unvisited halfedge
    std::vector<char> seen(original.n_halfedges(), 0);
    for (auto h : original.halfedges()) {
        if (!original.is_boundary(h) || seen[h.idx()]) continue;
        ++part(original.from_vertex_handle(h)).loops;
        auto g = h;
        for (std::size_t steps = 0; !seen[g.idx()] && steps < original.n_halfedges(); ++steps) {
            seen[g.idx()] = 1;
            g = original.next_halfedge_handle(g);
        }
    }
    std::int64_t total = 0;
    for (const Component& c : parts) {
        if (c.vertices == 0) continue;
        std::int64_t fewest = 3 * c.loops;
        if (c.loops == 0) fewest = fewest_closed_vertices((2 - (c.vertices - c.edges + c.faces)) / 2);
        total += std::max(fewest, c.corners);
    }
    return total;
}

void check_target_reachable(const TriMesh& original, const Features& features, std::int64_t target)
{
    const std::int64_t fewest = fewest_vertices(original, features);
    if (target < fewest)
        throw InvalidInputError("target_vertex_count = " + std::to_string(target) +
                                " is too small for this mesh: its components, each remeshed with its own topology "
                                "and corners, need at least " +
                                std::to_string(fewest) + " vertices");
}

std::size_t restore_vertex_count(StageContext& ctx, const SizeField& size, std::int64_t target, VertexCountStats& stats)
{
    const auto count = [&] { return static_cast<std::int64_t>(ctx.work.live_vertex_count()); };
    if (std::llabs(count() - target) <= vertex_count_tolerance(target, ctx.tuning.vertex_count_tolerance)) return 0;
    VertexCountStats made;
    std::vector<TriMesh::VertexHandle> touched;
    std::size_t done = 0;
    for (int round = 0; round < ctx.tuning.restore_rounds && count() != target; ++round) {
        touched.clear();
        const std::size_t applied = count_round(ctx, size, target - count(), touched, made);
        if (applied == 0) break;
        done += applied;
        std::sort(touched.begin(), touched.end());
        touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
        lower_valence_energy_around(ctx, touched);
    }
    stats.restore_splits += made.splits;
    stats.restore_collapses += made.collapses;
    return done;
}

}  // namespace esr
