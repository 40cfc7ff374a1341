#include "esr/pipeline/vertex_count.h"

#include "esr/core/angles.h"
#include "esr/core/random.h"
#include "esr/core/units.h"
#include "esr/pipeline/area_remeshing.h"
#include "esr/pipeline/result_check.h"

#include <algorithm>
#include <queue>
#include <sstream>
#include <cmath>
#include <limits>
#include <vector>

namespace esr {

namespace {

// Stage 1's orders are picked by the seed too (docs/DESIGN.md#stage-1-orders): the decimation's
// and the long splits' keys are multiplied by 1 +- Tuning::order_jitter / 2 per edge, a
// reordering among near-equal keys only; the refinement starts at a face the seed picks and goes
// on in face order (neighbouring splits in turn matter there).
double order_jitter(const StageContext& ctx, int element)
{
    return 1.0 + ctx.tuning.order_jitter *
                     (unit_hash(ctx.options.random_seed, static_cast<std::uint64_t>(element) + 0x51ED27ull) - 0.5);
}

}  // namespace

SizeField::SizeField(const TriMesh& original, const Density& density, std::int64_t target)
    : original_(original), density_(density), target_(static_cast<std::size_t>(std::max<std::int64_t>(target, 1)))
{
    // sum over faces of area / Psi = number of target triangles x s
    double weighted_area = 0.0;
    const Bary centre{1.0 / 3, 1.0 / 3, 1.0 / 3};
    for (auto f : original.faces()) weighted_area += original.calc_face_area(f) / density.at(original, f, centre);
    const double faces = 2.0 * static_cast<double>(target_);
    scale_ = weighted_area / faces;
}

double SizeField::target_length(const WorkMesh& work, TriMesh::EdgeHandle e) const
{
    const auto h = work.mesh.halfedge_handle(e, 0);
    const SurfacePoint& a = work.surface(work.mesh.from_vertex_handle(h));
    const SurfacePoint& b = work.surface(work.mesh.to_vertex_handle(h));
    const double psi = 0.5 * (density_.at(original_, a.face, a.bary) + density_.at(original_, b.face, b.bary));
    // an equilateral triangle of side L has area sqrt(3)/4 L^2
    return std::sqrt(4.0 / std::sqrt(3.0) * scale_ * psi);
}

void refine_violating_regions(StageContext& ctx, VertexCountStats& stats)
{
    TriMesh& m = ctx.work.mesh;
    const std::size_t cap = ctx.work.live_vertex_count() / 2;
    // these scans take seconds on a million faces, and a split there up to a few milliseconds
    Poller poll(&ctx.progress, ctx.stage);
    Poller poll_split(&ctx.progress, ctx.stage, 16);
    auto count_inadmissible = [&] {
        std::size_t n = 0;
        for (auto f : m.faces()) {
            poll();
            n += !ctx.ops.face_is_admissible(f);
        }
        return n;
    };
    stats.inadmissible_faces_before = count_inadmissible();
    for (int round = 0; round < 3 && stats.refinement_splits < cap; ++round) {
        std::vector<std::pair<TriMesh::FaceHandle, double>> bad;
        for (auto f : m.faces()) {
            poll();
            if (!ctx.ops.face_is_admissible(f)) bad.emplace_back(f, ctx.ops.face_error(f));
        }
        if (bad.empty()) break;
        // from a face the seed picks, then on in face order: in face order from the first
        // face every seed refined alike
        const auto start = static_cast<std::size_t>(
            unit_hash(ctx.options.random_seed, 0xF00Dull + static_cast<std::uint64_t>(round)) * bad.size());
        std::rotate(bad.begin(), bad.begin() + std::min(start, bad.size()), bad.end());
        std::size_t applied = 0;
        for (const auto& [f, err] : bad) {
            poll_split();
            if (stats.refinement_splits >= cap) break;
            if (m.status(f).deleted()) continue;
            // the longest non-feature edge of the face
            TriMesh::EdgeHandle longest;
            double best = -1.0;
            for (auto h : m.fh_range(f)) {
                const auto e = m.edge_handle(h);
                if (ctx.work.is_feature(e)) continue;
                const double len = m.calc_edge_sqr_length(e);
                if (len > best) {
                    best = len;
                    longest = e;
                }
            }
            if (!longest.is_valid()) continue;
            // every new face must have a lower error than the worse of the faces it replaces
            double worst = err;
            for (auto g : {m.face_handle(m.halfedge_handle(longest, 0)), m.face_handle(m.halfedge_handle(longest, 1))})
                if (g.is_valid()) worst = std::max(worst, ctx.ops.face_error(g));
            if (ctx.ops.split(longest, nullptr, worst) == OpRefusal::None) {
                ++applied;
                ++stats.refinement_splits;
            }
        }
        if (applied == 0) break;
        delaunay_flip_pass(ctx);
    }
    stats.inadmissible_faces_after = count_inadmissible();
}

namespace {

// Removes vertices down to `target` by collapsing the shortest edge relative to the size field
// first. After a collapse the kept vertex's edges (their lengths changed) are queued again, and
// the edges of its link only if they were refused before (a link edge still queued keeps its
// length, so its entry stays right). Every edge has one live entry: the others are stale by
// their stamp. Half-edge collapses keep every vertex where it is on M_O, so no lift is needed;
// stage 2 then redistributes the vertices. Stops at `target` vertices, or when the shortest
// edge left is at least `stop_ratio` x its target length.
void decimate(StageContext& ctx, const SizeField& size, std::int64_t target, double stop_ratio, VertexCountStats& stats)
{
    TriMesh& m = ctx.work.mesh;
    struct Entry {
        double key;  // length / target length
        int edge;
        std::uint32_t stamp;
        bool operator>(const Entry& o) const { return key > o.key || (key == o.key && edge > o.edge); }
    };
    std::vector<std::uint32_t> stamp(m.n_edges(), 0);  // the live entry's stamp; 0: none (refused)
    std::vector<double> live_key(m.n_edges(), 0.0);    // the live entry's key
    auto ratio = [&](TriMesh::EdgeHandle e) {
        return size.length_ratio(ctx.work, e) * order_jitter(ctx, e.idx());
    };
    std::uint32_t clock = 0;
    // The initial heap is built at once from one exactly sized vector (a doubling vector of
    // pushes would hold up to twice the entries); the order of the pops does not depend on how
    // the heap was built, since live entries are ordered by (key, edge) and stale ones skipped.
    std::vector<Entry> initial;
    initial.reserve(m.n_edges());
    Poller poll(&ctx.progress, ctx.stage);
    for (auto e : m.edges()) {
        poll();
        const double key = ratio(e);
        stamp[e.idx()] = ++clock;
        live_key[e.idx()] = key;
        initial.push_back({key, e.idx(), clock});
    }
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue(std::greater<>{}, std::move(initial));
    // An edge whose live entry already has its key is not pushed again: that entry pops where a
    // new one would (equal key and edge), so only the push and the stale pop are saved.
    auto push = [&](TriMesh::EdgeHandle e) {
        const double key = ratio(e);
        if (stamp[e.idx()] != 0 && live_key[e.idx()] == key) return;
        stamp[e.idx()] = ++clock;
        live_key[e.idx()] = key;
        queue.push({key, e.idx(), clock});
    };
    auto live = static_cast<std::int64_t>(ctx.work.live_vertex_count());
    const std::size_t max_pops = 20 * m.n_edges() + 1000;
    std::vector<TriMesh::EdgeHandle> spokes, link;
    for (std::size_t pops = 0; live > target && !queue.empty() && pops < max_pops; ++pops) {
        if ((pops & 63) == 0) ctx.progress.poll(ctx.stage);  // a collapse: up to a millisecond on a million faces
        const Entry top = queue.top();
        if (top.key >= stop_ratio) break;
        queue.pop();
        const TriMesh::EdgeHandle e(top.edge);
        if (m.status(e).deleted() || stamp[e.idx()] != top.stamp) continue;
        stamp[e.idx()] = 0;
        const auto h = m.halfedge_handle(e, 0);
        const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
        if (ctx.ops.collapse_edge(e) != OpRefusal::None) continue;
        --live;
        ++stats.collapses;
        const auto kept = m.status(a).deleted() ? b : a;
        spokes.clear();
        link.clear();
        for (auto g : m.voh_range(kept)) {
            spokes.push_back(m.edge_handle(g));
            if (m.face_handle(g).is_valid()) link.push_back(m.edge_handle(m.next_halfedge_handle(g)));
        }
        for (auto x : spokes) push(x);
        for (auto x : link)
            if (stamp[x.idx()] == 0) push(x);
    }
}

}  // namespace

void collapse_short_edges(StageContext& ctx, const SizeField& size, double min_ratio, VertexCountStats& stats)
{
    decimate(ctx, size, 0, min_ratio, stats);
}

namespace {

// Repair flips around the vertex v a split made, as in the incremental insertion of a point:
// an edge of v's link whose faces hold an angle under Tuning::split_repair_angle_deg is flipped
// if that raises their smallest angle, and the two link edges the flip makes are tried in turn.
// Splitting the spokes of a fan halves its faces' angles at the apex again and again: an n-gon
// cap split to the target length kept faces of 1e-9 deg, which no later stage could move or
// flip (docs/DESIGN.md#uneven-sampling).
void flip_around(StageContext& ctx, TriMesh::VertexHandle v)
{
    TriMesh& m = ctx.work.mesh;
    const double repair_tan = min_angle_tan_bound(radians(ctx.tuning.split_repair_angle_deg));
    const double min_gain = ctx.tuning.delaunay_min_gain_rad;
    std::vector<TriMesh::EdgeHandle> link;
    auto push_link = [&](TriMesh::FaceHandle f) {
        for (auto h : m.fh_range(f))
            if (m.from_vertex_handle(h) != v && m.to_vertex_handle(h) != v) link.push_back(m.edge_handle(h));
    };
    for (auto f : m.vf_range(v)) push_link(f);
    for (int flips = 0; !link.empty() && flips < ctx.tuning.split_repair_flips;) {
        const auto e = link.back();
        link.pop_back();
        if (m.status(e).deleted() || m.is_boundary(e) || !flip_ok(m, e)) continue;
        double before_tan = 0.0;
        if (!flip_raises_min_angle(m, e, min_gain, &before_tan) || before_tan >= repair_tan) continue;
        if (ctx.ops.flip(e, FlipRule::RaisesMinAngle) != OpRefusal::None) continue;
        ++flips;
        // e now joins v to the vertex that was across it
        for (int i = 0; i < 2; ++i) push_link(m.face_handle(m.halfedge_handle(e, i)));
    }
}

}  // namespace

void split_long_edges(StageContext& ctx, const SizeField& size, double max_ratio, VertexCountStats& stats,
                      AfterSplit after)
{
    TriMesh& m = ctx.work.mesh;
    auto ratio = [&](TriMesh::EdgeHandle e) { return size.length_ratio(ctx.work, e); };
    auto key = [&](TriMesh::EdgeHandle e, double r) { return r * order_jitter(ctx, e.idx()); };
    // longest first; an entry is stale when its edge changed (was split)
    std::priority_queue<std::pair<double, int>> queue;
    for (auto e : m.edges()) {
        const double r = ratio(e);
        if (r > max_ratio) queue.push({key(e, r), e.idx()});
    }
    // an input far coarser than the target needs about as many splits as the target has vertices
    const std::size_t max_splits = 4 * std::max<std::size_t>(m.n_vertices(), size.target_vertex_count()) + 1000;
    std::vector<TriMesh::EdgeHandle> around;
    for (std::size_t pops = 0; !queue.empty() && pops < 8 * max_splits && stats.long_splits < max_splits; ++pops) {
        if ((pops & 63) == 0) ctx.progress.poll(ctx.stage);
        const auto [top_key, idx] = queue.top();
        queue.pop();
        const TriMesh::EdgeHandle e(idx);
        if (m.status(e).deleted() || key(e, ratio(e)) != top_key) continue;
        TriMesh::VertexHandle created;
        if (ctx.ops.split(e, &created) != OpRefusal::None) continue;
        ++stats.long_splits;
        if (after == AfterSplit::RepairNeedles) flip_around(ctx, created);
        around.clear();
        for (auto g : m.voh_range(created)) around.push_back(m.edge_handle(g));
        for (auto x : around) {
            const double r = ratio(x);
            if (r > max_ratio) queue.push({key(x, r), x.idx()});
        }
    }
}

std::size_t count_round(StageContext& ctx, const SizeField& size, std::int64_t delta,
                        std::vector<TriMesh::VertexHandle>& touched, VertexCountStats& stats)
{
    TriMesh& m = ctx.work.mesh;
    std::vector<std::pair<double, TriMesh::EdgeHandle>> candidates;
    std::vector<char> lock(m.n_vertices(), 0);
    auto locked = [&](TriMesh::VertexHandle v) { return lock[v.idx()] != 0; };
    // candidates by length relative to the size field: longest first for splits,
    // shortest first for collapses
    for (auto e : m.edges()) {
        const double ratio = size.length_ratio(ctx.work, e);
        candidates.emplace_back(delta > 0 ? -ratio : ratio, e);
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const auto& x, const auto& y) { return x.first < y.first || (x.first == y.first && x.second < y.second); });
    const std::size_t wanted = static_cast<std::size_t>(std::llabs(delta));
    std::size_t applied = 0;
    for (const auto& [key, e] : candidates) {
        if (applied >= wanted) break;
        if (m.status(e).deleted()) continue;
        const auto h = m.halfedge_handle(e, 0);
        const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
        if (delta > 0) {
            // split lock set: the vertices of the two faces of e
            std::vector<TriMesh::VertexHandle> ring{a, b};
            for (auto g : {h, m.halfedge_handle(e, 1)})
                if (m.face_handle(g).is_valid()) ring.push_back(m.to_vertex_handle(m.next_halfedge_handle(g)));
            if (std::any_of(ring.begin(), ring.end(), locked)) continue;
            TriMesh::VertexHandle created;
            if (ctx.ops.split(e, &created) != OpRefusal::None) continue;
            for (auto v : ring) lock[v.idx()] = 1;
            if (lock.size() < m.n_vertices()) lock.resize(m.n_vertices(), 0);
            lock[created.idx()] = 1;
            touched.insert(touched.end(), ring.begin(), ring.end());
            touched.push_back(created);
            ++stats.splits;
        } else {
            // collapse lock set: the closed 1-rings of both ends
            bool busy = locked(a) || locked(b);
            for (auto v : {a, b})
                for (auto w : m.vv_range(v)) busy = busy || locked(w);
            if (busy) continue;
            std::vector<TriMesh::VertexHandle> ring;
            for (auto v : {a, b}) {
                ring.push_back(v);
                for (auto w : m.vv_range(v)) ring.push_back(w);
            }
            if (ctx.ops.collapse_edge(e) != OpRefusal::None) continue;
            for (auto v : ring) lock[v.idx()] = 1;
            touched.insert(touched.end(), ring.begin(), ring.end());
            ++stats.collapses;
        }
        ++applied;
    }
    return applied;
}

void adjust_vertex_count(StageContext& ctx, const SizeField& size, std::int64_t target, VertexCountStats& stats)
{
    if (static_cast<std::int64_t>(ctx.work.live_vertex_count()) > target) {
        decimate(ctx, size, target, std::numeric_limits<double>::infinity(), stats);
        delaunay_flip_pass(ctx);
    }
    constexpr int kMaxRounds = 200;
    // The area step before each round relaxes the whole mesh the first time, and afterwards
    // the neighbourhoods of the last round's operations: elsewhere nothing changed.
    std::vector<TriMesh::VertexHandle> touched;
    bool first = true;
    for (int round = 0; round < kMaxRounds; ++round) {
        const auto live = static_cast<std::int64_t>(ctx.work.live_vertex_count());
        const std::int64_t delta = target - live;
        ctx.progress.checkpoint(Stage::VertexCount, 0.0);
        if (delta == 0) {
            stats.reached = true;
            break;
        }
        if (first) {
            area_based_remeshing(ctx, 1);
            first = false;
        } else {
            std::sort(touched.begin(), touched.end());
            touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
            local_area_step(ctx, touched);
        }
        touched.clear();
        ++stats.rounds;

        // the target is not reachable under the fidelity constraints
        if (count_round(ctx, size, delta, touched, stats) == 0) break;
    }
    stats.reached = static_cast<std::int64_t>(ctx.work.live_vertex_count()) == target;
}

FidelityThresholds relaxed_fidelity(const RemeshOptions& options, const Tuning& tuning, int step)
{
    const int steps = tuning.fidelity_relaxation_steps;
    const double t = steps > 0 ? std::clamp(static_cast<double>(step) / steps, 0.0, 1.0) : 0.0;
    auto towards = [t](double own_rad, double loosest_deg) {
        const double loosest = std::max(own_rad, radians(loosest_deg));
        return own_rad + t * (loosest - own_rad);
    };
    return FidelityThresholds::from_angles(towards(options.smoothness_angle_rad, tuning.loosest_smoothness_deg),
                                           towards(options.distance_angle_rad, tuning.loosest_distance_deg));
}

// A thin part (a tail, a leg, an ear) keeps vertices the fidelity test will not let go: every
// collapse there tilts a face past theta_smth against the normals at its corners (paper §2.2),
// so decimation stops above the target whatever the area steps do (paper §3.4 assumes the
// count is reachable). The smallest relaxation that reaches the count is taken; the count is
// what the caller asked for, and the run says what it cost (RemeshStats::warnings).
void relax_stalled_count(StageContext& ctx, const SizeField& size, std::int64_t target, VertexCountStats& stats)
{
    const std::int64_t allowed =
        std::max<std::int64_t>(1, vertex_count_tolerance(target, ctx.tuning.vertex_count_tolerance));
    auto above = [&] { return static_cast<std::int64_t>(ctx.work.live_vertex_count()) - target > allowed; };
    if (!above()) return;
    stats.stalled_vertices = ctx.work.live_vertex_count();
    for (int step = 1; step <= ctx.tuning.fidelity_relaxation_steps && above(); ++step) {
        const FidelityThresholds relaxed = relaxed_fidelity(ctx.options, ctx.tuning, step);
        ctx.ops.set_fidelity(relaxed);
        ctx.move.fidelity = relaxed;
        stats.fidelity_relaxation_step = step;
        stats.fidelity_relaxed_smoothness_deg = degrees(relaxed.theta_smoothness_rad);
        stats.fidelity_relaxed_distance_deg = degrees(relaxed.theta_distance_rad);
        adjust_vertex_count(ctx, size, target, stats);
    }
    if (!above()) return;
    const TriMesh& m = ctx.work.mesh;
    stats.stopped_vertices = ctx.work.live_vertex_count();
    for (auto v : m.vertices()) {
        if (m.status(v).deleted()) continue;
        stats.stopped_corners += ctx.work.type(v) == VertexType::Corner;
        stats.stopped_curve_vertices += ctx.work.type(v) == VertexType::Curve;
    }
}

namespace {

std::string angle_pair(double smoothness_deg, double distance_deg)
{
    std::ostringstream s;
    s << std::lround(smoothness_deg) << "/" << std::lround(distance_deg) << " deg";
    return s.str();
}

}  // namespace

std::string relaxation_warning(const VertexCountStats& stats, const RemeshOptions& options)
{
    if (stats.fidelity_relaxation_step == 0 || stats.stopped_vertices > 0) return {};
    std::ostringstream s;
    const std::string own = angle_pair(degrees(options.smoothness_angle_rad), degrees(options.distance_angle_rad));
    s << "the vertex count was reached only by relaxing the surface-fidelity test from " << own << " to "
      << angle_pair(stats.fidelity_relaxed_smoothness_deg, stats.fidelity_relaxed_distance_deg) << " (under " << own
      << " the collapses stopped at " << stats.stalled_vertices
      << " vertices): thin parts may be flattened or lost; ask for more vertices to keep them";
    return s.str();
}

std::string count_stop_reason(const VertexCountStats& stats)
{
    if (stats.stopped_vertices == 0) return {};
    std::ostringstream s;
    s << "collapses stopped at " << stats.stalled_vertices << " vertices under the surface-fidelity test";
    if (stats.fidelity_relaxation_step > 0)
        s << " and at " << stats.stopped_vertices << " with it relaxed to its loosest step, "
          << angle_pair(stats.fidelity_relaxed_smoothness_deg, stats.fidelity_relaxed_distance_deg);
    if (stats.stopped_corners + stats.stopped_curve_vertices == 0) {
        s << "; ask for more vertices";
        return s.str();
    }
    s << " (of those, " << stats.stopped_corners << " are corners, which are never removed, and "
      << stats.stopped_curve_vertices << " lie on feature curves); ask for more vertices, or a larger feature angle "
      << "for fewer corners and curves";
    return s.str();
}

}  // namespace esr
