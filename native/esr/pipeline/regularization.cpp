#include "esr/pipeline/regularization.h"

#include "esr/surface/features.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <queue>
#include <vector>

namespace esr {

namespace {

enum class EdgeKind { None = -1, Easy = 0, Long = 1, Short = 2, Drifting = 3 };

// A corner should have at most (its angle sum) / fan_angle_rad faces (thin_corner_fans,
// Tuning::corner_fan_angle_deg).
int corner_face_cap(const TriMesh& m, TriMesh::VertexHandle v, double fan_angle_rad)
{
    return std::max(m.is_boundary(v) ? 1 : 3, static_cast<int>(std::floor(angle_sum(m, v) / fan_angle_rad)));
}

class Regularizer {
public:
    Regularizer(StageContext& ctx, std::int64_t target, RegularizationStats& stats)
        : ctx_(ctx), mesh_(ctx.work.mesh), target_(target), stats_(stats)
    {
    }

    void run();

private:
    // valence defect delta(v) = d(v) - d_opt(v); corners count as regular and are not in R. A
    // vertex is "high" when delta > 0 and "low" when delta < 0 (the paper's white and black, §5).
    bool counted(TriMesh::VertexHandle v) const { return ctx_.work.type(v) != VertexType::Corner; }
    int delta(TriMesh::VertexHandle v) const
    {
        if (!counted(v)) return 0;
        return valence_[v.idx()] - optimal_valence(mesh_, v);
    }
    // from the cached valences
    int flip_energy_change(TriMesh::EdgeHandle e) const
    {
        return esr::flip_energy_change(ctx_.work, e, [this](TriMesh::VertexHandle v) { return valence_[v.idx()]; });
    }
    bool flip_possible(TriMesh::EdgeHandle e) const { return !ctx_.work.is_feature(e) && flip_ok(mesh_, e); }

    EdgeKind classify(TriMesh::EdgeHandle e) const
    {
        if (mesh_.status(e).deleted()) return EdgeKind::None;
        const auto h = mesh_.halfedge_handle(e, 0);
        const auto a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h);
        // the energy first: four cached valences, where flip_possible walks around a vertex
        if (flip_energy_change(e) < 0 && flip_possible(e)) return EdgeKind::Easy;
        const int da = delta(a), db = delta(b);
        // splits and collapses only while they keep |V| within half a percent of the target
        const double slack = ctx_.tuning.regularization_count_slack * static_cast<double>(target_);
        if (da > 0 && db > 0 && static_cast<double>(live_) < static_cast<double>(target_) + slack) return EdgeKind::Long;
        if (da < 0 && db < 0 && static_cast<double>(live_) > static_cast<double>(target_) - slack) return EdgeKind::Short;
        if ((da > 0 && db < 0) || (da < 0 && db > 0)) return EdgeKind::Drifting;
        return EdgeKind::None;
    }
    int priority(EdgeKind k) const
    {
        // long and short tie: the one that moves |V| towards the target first
        const bool above = static_cast<std::int64_t>(live_) > target_;
        switch (k) {
        case EdgeKind::Easy: return 0;
        case EdgeKind::Long: return above ? 2 : 1;
        case EdgeKind::Short: return above ? 1 : 2;
        case EdgeKind::Drifting: return 3;
        case EdgeKind::None: return 4;
        }
        return 4;
    }
    void push(TriMesh::EdgeHandle e)
    {
        const EdgeKind k = classify(e);
        if (k == EdgeKind::None) return;
        queue_.push({priority(k), e.idx()});
    }
    bool tabu(TriMesh::EdgeHandle e) const
    {
        const auto h = mesh_.halfedge_handle(e, 0);
        const auto stamp = version_[mesh_.from_vertex_handle(h).idx()] + version_[mesh_.to_vertex_handle(h).idx()];
        return e.idx() < static_cast<int>(tabu_.size()) && tabu_[e.idx()] == stamp + 1;
    }
    void make_tabu(TriMesh::EdgeHandle e)
    {
        const auto h = mesh_.halfedge_handle(e, 0);
        if (tabu_.size() < mesh_.n_edges()) tabu_.resize(mesh_.n_edges(), 0);
        tabu_[e.idx()] = version_[mesh_.from_vertex_handle(h).idx()] + version_[mesh_.to_vertex_handle(h).idx()] + 1;
    }

    // Every change of M here goes through these four (and split_long_edge's undo, which
    // recounts), so valence_ stays exact: the valences are read millions of times per run (a
    // tenth of its instructions when each was a walk around the vertex).
    OpRefusal flip(TriMesh::EdgeHandle e)
    {
        const auto ends = flip_ends(e);
        const OpRefusal r = ctx_.ops.flip(e, FlipRule::AnyAngles);
        if (r == OpRefusal::None) count_flip(ends);
        return r;
    }
    void unflip(TriMesh::EdgeHandle e)  // a flip back: vertices did not move, so it is valid
    {
        if (!flip_ok(mesh_, e)) return;
        const auto ends = flip_ends(e);
        flip_edge(mesh_, e);
        count_flip(ends);
    }
    // the ends of e, then the vertices opposite it
    std::array<TriMesh::VertexHandle, 4> flip_ends(TriMesh::EdgeHandle e) const
    {
        const auto h = mesh_.halfedge_handle(e, 0), o = mesh_.halfedge_handle(e, 1);
        return {mesh_.from_vertex_handle(h), mesh_.to_vertex_handle(h), mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h)),
                mesh_.to_vertex_handle(mesh_.next_halfedge_handle(o))};
    }
    void count_flip(const std::array<TriMesh::VertexHandle, 4>& ends)
    {
        --valence_[ends[0].idx()];
        --valence_[ends[1].idx()];
        ++valence_[ends[2].idx()];
        ++valence_[ends[3].idx()];
    }
    // after a split or a collapse: v and its neighbours counted again
    void recount_around(TriMesh::VertexHandle v)
    {
        if (valence_.size() < mesh_.n_vertices()) valence_.resize(mesh_.n_vertices(), 0);
        valence_[v.idx()] = valence(mesh_, v);
        for (auto w : mesh_.vv_range(v)) valence_[w.idx()] = valence(mesh_, w);
    }
    OpRefusal split(TriMesh::EdgeHandle e, TriMesh::VertexHandle* created)
    {
        const OpRefusal r = ctx_.ops.split(e, created);
        if (r == OpRefusal::None) recount_around(*created);
        return r;
    }
    // the vertex kept, invalid if refused
    TriMesh::VertexHandle collapse(TriMesh::EdgeHandle e)
    {
        const auto h = mesh_.halfedge_handle(e, 0);
        const auto a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h);
        if (ctx_.ops.collapse_edge(e) != OpRefusal::None) return TriMesh::VertexHandle();
        const auto kept = mesh_.status(a).deleted() ? b : a;
        recount_around(kept);
        return kept;
    }

    // After an operation around `seeds`: bump versions in the 2-ring (lifting tabus) and
    // re-classify the edges of the 2-ring. The paper (§5.2) also smooths the touched region once
    // by angles after each operation, lest the error condition block the next ones; without it
    // the queue found other ways down and the stage takes half the time
    // (docs/DESIGN.md#no-smoothing-after-each-operation).
    void after_change(const std::vector<TriMesh::VertexHandle>& seeds);
    // every edge with an end in `vs`, once each, in handle order
    std::vector<TriMesh::EdgeHandle> edges_around(const std::vector<TriMesh::VertexHandle>& vs) const
    {
        std::vector<TriMesh::EdgeHandle> edges;
        for (auto v : vs)
            for (auto h : mesh_.voh_range(v)) edges.push_back(mesh_.edge_handle(h));
        std::sort(edges.begin(), edges.end());
        edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
        return edges;
    }
    void easy_flips_around(TriMesh::VertexHandle v, std::vector<TriMesh::EdgeHandle>* flipped_edges);
    int collapse_energy_change(TriMesh::EdgeHandle e) const;
    int local_energy(const std::vector<TriMesh::VertexHandle>& vs) const;
    bool split_long_edge(TriMesh::EdgeHandle e, int energy, std::vector<TriMesh::VertexHandle>& touched);
    bool flip_search(const std::vector<TriMesh::VertexHandle>& around, int energy, int depth,
                     std::vector<TriMesh::VertexHandle>& touched);
    bool finish_walk(const std::vector<TriMesh::VertexHandle>& near, int energy,
                     std::vector<TriMesh::VertexHandle>& touched);
    bool drift(TriMesh::EdgeHandle e);
    bool drift_side(TriMesh::VertexHandle high, TriMesh::VertexHandle low, TriMesh::VertexHandle apex,
                    std::vector<TriMesh::VertexHandle>& touched, int energy0 = 0, std::size_t step_limit = 0);
    bool isolated(TriMesh::VertexHandle v) const;
    bool move_isolated(TriMesh::VertexHandle v);
    std::size_t move_isolated_vertices();
    void drain_queue(std::size_t start_count);

    StageContext& ctx_;
    TriMesh& mesh_;
    std::int64_t target_;
    RegularizationStats& stats_;
    std::size_t live_ = 0;
    std::size_t spent_ = 0;  // accepted operations, against the budget
    std::vector<int> valence_;  // of every vertex, by flip, unflip, split and collapse
    std::vector<std::uint64_t> version_;
    std::vector<std::uint64_t> tabu_;
    int search_budget_ = 0;         // flips flip_search may still try
    std::vector<char> split_here_;  // 1: made by a long-edge split of drain_queue
    bool split_here(TriMesh::VertexHandle v) const
    {
        return v.idx() < static_cast<int>(split_here_.size()) && split_here_[v.idx()];
    }
    std::priority_queue<std::pair<int, int>, std::vector<std::pair<int, int>>, std::greater<>> queue_;
};

void Regularizer::after_change(const std::vector<TriMesh::VertexHandle>& seeds)
{
    if (version_.size() < mesh_.n_vertices()) version_.resize(mesh_.n_vertices(), 0);
    std::vector<TriMesh::VertexHandle> ring1, ring2;
    for (auto v : seeds) {
        if (mesh_.status(v).deleted()) continue;
        ring1.push_back(v);
        for (auto w : mesh_.vv_range(v)) ring1.push_back(w);
    }
    std::sort(ring1.begin(), ring1.end());
    ring1.erase(std::unique(ring1.begin(), ring1.end()), ring1.end());
    for (auto v : ring1) {
        ring2.push_back(v);
        for (auto w : mesh_.vv_range(v)) ring2.push_back(w);
    }
    std::sort(ring2.begin(), ring2.end());
    ring2.erase(std::unique(ring2.begin(), ring2.end()), ring2.end());
    for (auto v : ring2) ++version_[v.idx()];
    // each edge once, though both its ends may be in the ring (classify counts valences)
    for (auto e : edges_around(ring2)) push(e);
}

void Regularizer::easy_flips_around(TriMesh::VertexHandle v, std::vector<TriMesh::EdgeHandle>* flipped_edges)
{
    // flip easy edges among the spokes and the link of v until none is left (each lowers R)
    for (int round = 0; round < 16; ++round) {
        bool flipped = false;
        std::vector<TriMesh::EdgeHandle> edges;
        for (auto h : mesh_.voh_range(v)) {
            edges.push_back(mesh_.edge_handle(h));
            if (mesh_.face_handle(h).is_valid()) edges.push_back(mesh_.edge_handle(mesh_.next_halfedge_handle(h)));
        }
        for (auto e : edges) {
            if (classify(e) != EdgeKind::Easy) continue;
            if (flip(e) == OpRefusal::None) {
                ++stats_.easy_flips;
                flipped = true;
                if (flipped_edges) flipped_edges->push_back(e);
            }
        }
        if (!flipped) break;
    }
}

// The exact R change of collapsing e (either direction: the merged vertex is the same), boundary
// edges included: the merged vertex has valence d_a + d_b - 2 - (faces of e), is a boundary
// vertex if a or b was, and a corner (not counted) if a or b was; the vertex opposite e in each
// of its faces loses one.
int Regularizer::collapse_energy_change(TriMesh::EdgeHandle e) const
{
    const auto h = mesh_.halfedge_handle(e, 0), o = mesh_.halfedge_handle(e, 1);
    const auto a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h);
    const int da = delta(a), db = delta(b);
    int d = -da * da - db * db;
    int faces = 0;
    for (auto g : {h, o}) {
        if (!mesh_.face_handle(g).is_valid()) continue;
        ++faces;
        const auto x = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(g));
        if (!counted(x)) continue;
        const int dx = delta(x);
        d += (dx - 1) * (dx - 1) - dx * dx;
    }
    if (counted(a) && counted(b)) {
        const int merged = valence_[a.idx()] + valence_[b.idx()] - 2 - faces;
        const int dm = merged - optimal_valence(mesh_.is_boundary(a) || mesh_.is_boundary(b));
        d += dm * dm;
    }
    return d;
}

int Regularizer::local_energy(const std::vector<TriMesh::VertexHandle>& vs) const
{
    int r = 0;
    for (auto v : vs)
        if (!mesh_.status(v).deleted()) r += delta(v) * delta(v);
    return r;
}

// Splits the long edge e, runs the easy flips around the new vertex, and keeps the result only
// if R, counting `energy` (the change of R so far), ends lower; otherwise undoes it exactly (the
// easy flips back, then the new vertex collapsed into its first end).
bool Regularizer::split_long_edge(TriMesh::EdgeHandle e, int energy, std::vector<TriMesh::VertexHandle>& touched)
{
    const auto h = mesh_.halfedge_handle(e, 0);
    const auto a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h);
    // R over the 2-ring of the edge covers every valence the split and its flips change
    std::vector<TriMesh::VertexHandle> region;
    for (auto v : {a, b})
        for (auto w : mesh_.vv_range(v)) {
            region.push_back(w);
            for (auto u : mesh_.vv_range(w)) region.push_back(u);
        }
    std::sort(region.begin(), region.end());
    region.erase(std::unique(region.begin(), region.end()), region.end());
    const int before = local_energy(region);
    struct EdgeState {
        TriMesh::VertexHandle from, to;
        bool feature;
        int curve;
    };
    std::vector<EdgeState> edge_states;  // a's and b's edges, whose handles a collapse may swap
    for (auto v : {a, b})
        for (auto g : mesh_.voh_range(v)) {
            const auto ge = mesh_.edge_handle(g);
            edge_states.push_back({v, mesh_.to_vertex_handle(g), ctx_.work.is_feature(ge), ctx_.work.edge_curve(ge)});
        }
    TriMesh::VertexHandle created;
    if (split(e, &created) != OpRefusal::None) return false;
    ++live_;
    std::vector<TriMesh::EdgeHandle> flips;
    easy_flips_around(created, &flips);
    region.push_back(created);
    if (energy + local_energy(region) - before < 0) {
        ++stats_.long_splits;
        touched.push_back(created);
        return true;
    }
    // undo: the flips in reverse, then created -> a restores the faces (a, b, c), (b, a, d)
    for (auto it = flips.rbegin(); it != flips.rend(); ++it) unflip(*it);
    const auto back = find_halfedge(mesh_, created, a);
    if (back.is_valid() && collapse_ok(mesh_, back)) {
        mesh_.collapse(back);
        recount_around(a);
        --live_;
        for (const EdgeState& st : edge_states) {
            const auto again = find_halfedge(mesh_, st.from, st.to);
            if (!again.is_valid()) continue;
            ctx_.work.set_feature(mesh_.edge_handle(again), st.feature);
            ctx_.work.set_edge_curve(mesh_.edge_handle(again), st.curve);
        }
        return false;
    }
    // cannot happen for a fresh split; keep the (valid) split rather than leave it half undone
    touched.push_back(created);
    return true;
}

// Flips that lower R in the end: an easy one (energy + its change < 0) among the edges of
// `around`, or one that keeps energy <= 0 followed by such a search, one level shallower, around
// its quad (the pair stepping aside, or a defect moving towards another). Whatever does not
// end lower is undone (docs/DESIGN.md#flip-search).
bool Regularizer::flip_search(const std::vector<TriMesh::VertexHandle>& around, int energy, int depth,
                              std::vector<TriMesh::VertexHandle>& touched)
{
    const std::vector<TriMesh::EdgeHandle> edges = edges_around(around);
    // first an easy flip anywhere here, then the deeper searches
    for (int pass = 0; pass < 2; ++pass)
        for (auto e : edges) {
            if (mesh_.status(e).deleted() || tabu(e)) continue;
            const int d = flip_energy_change(e);
            if (pass == 0 ? energy + d >= 0 : (depth <= 1 || energy + d > 0)) continue;
            if (!flip_possible(e)) continue;
            if (search_budget_-- <= 0) return false;
            if (flip(e) != OpRefusal::None) continue;
            const auto h = mesh_.halfedge_handle(e, 0), o = mesh_.halfedge_handle(e, 1);
            const std::vector<TriMesh::VertexHandle> quad{mesh_.from_vertex_handle(h), mesh_.to_vertex_handle(h),
                                                          mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h)),
                                                          mesh_.to_vertex_handle(mesh_.next_halfedge_handle(o))};
            if (pass == 0 || flip_search(quad, energy + d, depth - 1, touched)) {
                ++stats_.searched_flips;
                touched.insert(touched.end(), quad.begin(), quad.end());
                return true;
            }
            unflip(e);
        }
    return false;
}

// A walk that brought its pair next to other irregular vertices without lowering R yet: the
// puzzle (paper §5.1) goes on with the easy, short or long edge that appeared there. The walk is
// kept when that one operation makes the total change of R negative; a tentative split is undone
// exactly (its easy flips back, then the new vertex collapsed into its first end), a collapse is
// only applied when its exact R change (collapse_energy_change) already decides. Failing those, a short search of
// flips (flip_search) may still find a way down.
bool Regularizer::finish_walk(const std::vector<TriMesh::VertexHandle>& near, int energy,
                              std::vector<TriMesh::VertexHandle>& touched)
{
    for (auto e : edges_around(near)) {
        if (mesh_.status(e).deleted() || tabu(e)) continue;
        const auto h = mesh_.halfedge_handle(e, 0);
        const auto a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h);
        switch (classify(e)) {
        case EdgeKind::Easy:
            if (energy + flip_energy_change(e) < 0 && flip(e) == OpRefusal::None) {
                ++stats_.easy_flips;
                touched.insert(touched.end(), {a, b});
                return true;
            }
            break;
        case EdgeKind::Short: {
            if (mesh_.is_boundary(e) || energy + collapse_energy_change(e) >= 0) break;
            const auto kept = collapse(e);
            if (!kept.is_valid()) break;
            ++stats_.short_collapses;
            --live_;
            easy_flips_around(kept, nullptr);
            touched.push_back(kept);
            return true;
        }
        case EdgeKind::Long:
            if (mesh_.is_boundary(e) || ctx_.work.is_feature(e)) break;
            if (split_long_edge(e, energy, touched)) return true;
            break;
        default: break;
        }
    }
    // the depth alone bounds the search only exponentially, hence the budget of checked flips
    search_budget_ = ctx_.tuning.flip_search_budget;
    return flip_search(near, energy, ctx_.tuning.flip_search_depth, touched);
}

// One side of a drifting-edge walk (paper §5, Fig. 4). The pair (high, low), a drifting edge,
// moves across the face (high, low, apex) by flipping (high, apex), and on in the same direction. The
// walk is kept only if it lowers R, counting the easy flips it makes possible at its end and the
// one operation that finishes it (finish_walk); otherwise every flip is undone, so a pair never
// wanders without progress.
bool Regularizer::drift_side(TriMesh::VertexHandle high, TriMesh::VertexHandle low, TriMesh::VertexHandle apex,
                             std::vector<TriMesh::VertexHandle>& touched, int energy0, std::size_t step_limit)
{
    const std::size_t max_steps = step_limit > 0 ? step_limit
        : std::min<std::size_t>(200, 2 * static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(live_)))));
    std::vector<TriMesh::EdgeHandle> done;  // flips of this walk, to undo on failure
    int energy = energy0;                   // R change so far, counting what made the pair
    auto try_easy_flips = [&](std::initializer_list<TriMesh::VertexHandle> around) {
        for (auto v : around)
            for (auto h : mesh_.voh_range(v)) {
                const auto e = mesh_.edge_handle(h);
                if (classify(e) != EdgeKind::Easy) continue;
                const int dr = flip_energy_change(e);
                if (flip(e) == OpRefusal::None) {
                    done.push_back(e);
                    energy += dr;
                    break;  // the circulator is invalid after a flip at v
                }
            }
    };
    std::vector<TriMesh::VertexHandle> near;  // where the pair met other irregular vertices
    for (std::size_t step = 0; step < max_steps; ++step) {
        const auto he = find_halfedge(mesh_, high, apex);
        if (!he.is_valid()) break;
        const auto e = mesh_.edge_handle(he);
        if (!flip_possible(e)) break;
        const int dr = flip_energy_change(e);
        if (dr > 0) {  // irregular vertices ahead
            near = {high, low, apex};
            break;
        }
        // the far vertex x of the flipped edge's other face (the one without low)
        TriMesh::VertexHandle x;
        for (auto g : {he, mesh_.opposite_halfedge_handle(he)}) {
            if (!mesh_.face_handle(g).is_valid()) continue;
            const auto opposite = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(g));
            if (opposite != low) x = opposite;
        }
        if (!x.is_valid()) break;
        if (flip(e) != OpRefusal::None) break;
        done.push_back(e);
        energy += dr;
        ++stats_.drift_flips;
        touched.insert(touched.end(), {high, low, apex, x});
        if (energy < 0) break;
        // the pair met irregular vertices: stop here and see whether easy flips now lower R
        if (!(delta(x) > 0 && delta(apex) < 0)) {
            try_easy_flips({apex, x});
            near = {high, low, apex, x};
            break;
        }
        // continue in the same direction: the face of (apex, x) away from the old low
        const auto cx = find_halfedge(mesh_, apex, x);
        if (!cx.is_valid()) break;
        TriMesh::VertexHandle next_apex;
        for (TriMesh::FaceHandle f : {TriMesh::FaceHandle(mesh_.face_handle(cx)), TriMesh::FaceHandle(mesh_.opposite_face_handle(cx))}) {
            if (!f.is_valid()) continue;
            bool has_low = false;
            TriMesh::VertexHandle other;
            for (auto v : mesh_.fv_range(f)) {
                if (v == low) has_low = true;
                if (v != apex && v != x) other = v;
            }
            if (!has_low) next_apex = other;
        }
        if (!next_apex.is_valid()) break;
        low = apex;
        high = x;
        apex = next_apex;
    }
    if (energy < 0) return true;
    if (!done.empty() && !near.empty() && finish_walk(near, energy, touched)) return true;
    // undo in reverse order: vertices did not move, so every flip back is valid again
    for (auto it = done.rbegin(); it != done.rend(); ++it) unflip(*it);
    touched.clear();
    return false;
}

bool Regularizer::drift(TriMesh::EdgeHandle e)
{
    const auto h = mesh_.halfedge_handle(e, 0);
    auto a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h);
    if (delta(a) < 0) std::swap(a, b);  // a high, b low
    ++stats_.drift_walks;
    for (auto g : {find_halfedge(mesh_, a, b), find_halfedge(mesh_, b, a)}) {
        if (!mesh_.face_handle(g).is_valid()) continue;
        const auto apex = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(g));
        std::vector<TriMesh::VertexHandle> touched;
        if (drift_side(a, b, apex, touched)) {
            after_change(touched);
            return true;
        }
    }
    ++stats_.drift_failures;
    return false;
}

bool Regularizer::isolated(TriMesh::VertexHandle v) const
{
    for (auto w : mesh_.vv_range(v))
        if (delta(w) != 0) return false;
    return true;
}

// Paper §5.3: an isolated irregular vertex v becomes regular by one flip, which leaves a new
// drifting pair beside it (R rises by 2): for a high v the flip of a spoke (v, y), giving the
// pairs (p, y), (q, y) with (p, q) the new edge; for a low v the flip of a link edge (p, q),
// giving the pairs (z, p), (z, q) with (v, z) the new edge. One of the pairs then walks away from
// v (short walks: the partner must be near); the move is kept only if R ends lower than before,
// else the walk and the flip are undone.
bool Regularizer::move_isolated(TriMesh::VertexHandle v)
{
    const auto walk_steps = static_cast<std::size_t>(ctx_.tuning.isolated_walk_steps);
    std::vector<TriMesh::EdgeHandle> candidates;
    for (auto h : mesh_.voh_range(v)) {
        if (delta(v) > 0) candidates.push_back(mesh_.edge_handle(h));
        else if (mesh_.face_handle(h).is_valid()) candidates.push_back(mesh_.edge_handle(mesh_.next_halfedge_handle(h)));
    }
    for (auto e : candidates) {
        if (!flip_possible(e)) continue;
        const int energy0 = flip_energy_change(e);
        if (flip(e) != OpRefusal::None) continue;
        // the new edge (s, t): for a low v one end is v, for a high v neither is
        const auto h = mesh_.halfedge_handle(e, 0);
        const auto s = mesh_.from_vertex_handle(h), t = mesh_.to_vertex_handle(h);
        // the pairs and, for each, the vertex a walk must not flip back towards
        struct Pair {
            TriMesh::VertexHandle high, low, back;
        };
        std::vector<Pair> pairs;
        if (s == v || t == v) {  // low v: (v, z) is new, p and q are the other corners
            const auto z = s == v ? t : s;
            for (auto g : {h, mesh_.opposite_halfedge_handle(h)})
                pairs.push_back({z, mesh_.to_vertex_handle(mesh_.next_halfedge_handle(g)), v});
        } else {  // high v: (p, q) is new, y the corner across from v
            TriMesh::VertexHandle y;
            for (auto g : {h, mesh_.opposite_halfedge_handle(h)}) {
                const auto opposite = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(g));
                if (opposite != v) y = opposite;
            }
            pairs.push_back({s, y, t});
            pairs.push_back({t, y, s});
        }
        for (const Pair& pair : pairs) {
            if (!(delta(pair.high) > 0 && delta(pair.low) < 0)) continue;
            const auto pair_edge = find_halfedge(mesh_, pair.high, pair.low);
            if (!pair_edge.is_valid()) continue;
            for (auto g : {pair_edge, mesh_.opposite_halfedge_handle(pair_edge)}) {
                if (!mesh_.face_handle(g).is_valid()) continue;
                const auto apex = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(g));
                if (apex == pair.back) continue;
                std::vector<TriMesh::VertexHandle> touched;
                if (drift_side(pair.high, pair.low, apex, touched, energy0, walk_steps)) {
                    ++stats_.isolated_moves;
                    touched.insert(touched.end(), {v, s, t});
                    after_change(touched);
                    return true;
                }
            }
        }
        unflip(e);
    }
    return false;
}

std::size_t Regularizer::move_isolated_vertices()
{
    std::size_t moved = 0;
    const std::size_t n = mesh_.n_vertices();
    for (std::size_t i = 0; i < n; ++i) {
        if ((i & 63) == 0) ctx_.progress.poll(Stage::Regularization);
        const TriMesh::VertexHandle v(static_cast<int>(i));
        if (mesh_.status(v).deleted() || std::abs(delta(v)) != 1 || !isolated(v)) continue;
        if (move_isolated(v)) ++moved;
    }
    return moved;
}

void Regularizer::drain_queue(std::size_t start_count)
{
    // kappa |V| accepted operations
    const std::size_t budget = static_cast<std::size_t>(ctx_.tuning.regularization_budget_per_vertex) * start_count;
    const std::size_t max_pops = 100 * mesh_.n_edges() + 1000;
    while (!queue_.empty()) {
        if (stats_.pops++ > max_pops || spent_ >= budget) {
            stats_.stopped_by_budget = true;
            break;
        }
        if (std::abs(static_cast<double>(live_) - static_cast<double>(start_count)) > ctx_.tuning.regularization_max_drift * static_cast<double>(start_count)) {
            stats_.stopped_by_vertex_drift = true;
            break;
        }
        if ((stats_.pops & 1023) == 0) ctx_.progress.checkpoint(Stage::Regularization, std::min(1.0, double(spent_) / budget));
        else if ((stats_.pops & 63) == 0) ctx_.progress.poll(Stage::Regularization);
        const auto [prio, idx] = queue_.top();
        queue_.pop();
        const TriMesh::EdgeHandle e(idx);
        if (mesh_.status(e).deleted()) continue;
        const EdgeKind kind = classify(e);
        if (kind == EdgeKind::None) continue;
        if (priority(kind) != prio) {  // changed since it was queued
            queue_.push({priority(kind), idx});
            continue;
        }
        if (tabu(e)) continue;
        const auto h = mesh_.halfedge_handle(e, 0);
        const auto a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h);
        bool ok = false;
        switch (kind) {
        case EdgeKind::Easy:
            ok = flip(e) == OpRefusal::None;
            if (ok) {
                ++stats_.easy_flips;
                after_change({a, b});
            }
            break;
        case EdgeKind::Long: {
            // unchecked: a split that raises R at first often opens easy flips and walks later
            // (keeping it only when R ends lower, as finish_walk does, cost the helmet a point
            // of irregular share)
            TriMesh::VertexHandle created;
            ok = split(e, &created) == OpRefusal::None;
            if (ok) {
                if (split_here_.size() <= static_cast<std::size_t>(created.idx())) split_here_.resize(created.idx() + 1, 0);
                split_here_[created.idx()] = 1;
                ++stats_.long_splits;
                ++live_;
                easy_flips_around(created, nullptr);
                after_change({created});
            }
            break;
        }
        case EdgeKind::Short: {
            // never the vertex of a split of this stage: a split and a collapse can undo each
            // other until the budget runs out (docs/DESIGN.md#split-collapse-cycles)
            const auto kept = split_here(a) || split_here(b) ? TriMesh::VertexHandle() : collapse(e);
            ok = kept.is_valid();
            if (ok) {
                ++stats_.short_collapses;
                --live_;
                easy_flips_around(kept, nullptr);
                after_change({kept});
            }
            break;
        }
        case EdgeKind::Drifting: ok = drift(e); break;
        case EdgeKind::None: break;
        }
        if (ok) {
            ++spent_;
        } else {
            ++stats_.refused;
            make_tabu(e);
        }
    }
}

void Regularizer::run()
{
    live_ = ctx_.work.live_vertex_count();
    const std::size_t start_count = live_;
    const std::size_t thinned = thin_corner_fans(ctx_);
    stats_.corner_collapses += thinned;
    live_ -= thinned;
    version_.assign(mesh_.n_vertices(), 0);
    valence_.resize(mesh_.n_vertices());
    for (auto v : mesh_.vertices()) valence_[v.idx()] = valence(mesh_, v);
    tabu_.assign(mesh_.n_edges(), 0);
    for (auto e : mesh_.edges()) push(e);
    drain_queue(start_count);
    // When the queue is empty only isolated irregular vertices are left (paper §5.1); moving
    // them (§5.3) makes new easy, short, long and drifting edges. Each kept move lowers R. One
    // round: a second found nothing more (docs/DESIGN.md#isolated-vertices).
    stats_.energy_at_queue_end = valence_energy(ctx_.work);
    if (stats_.stopped_by_budget || stats_.stopped_by_vertex_drift) return;
    if (move_isolated_vertices() > 0) drain_queue(start_count);
}

}  // namespace

// Corners are not in R (their valence follows their angles), and stages 1-2 leave some with far
// more faces than their angles hold, faces of small angles (docs/DESIGN.md#corner-fans). Flips
// cannot take such faces away (a spoke flip makes the ring vertex's two angles one face's), a
// collapse of a ring edge can: here the shortest first, judged by distance as the sliver repairs
// are (the tips' faces fail the corner-normal test), until the corner has at most
// corner_face_cap faces or no collapse passes.
std::size_t thin_corner_fans(StageContext& ctx)
{
    TriMesh& m = ctx.work.mesh;
    std::size_t removed = 0;
    std::vector<std::pair<double, TriMesh::EdgeHandle>> ring;
    const std::size_t n = m.n_vertices();
    for (std::size_t i = 0; i < n; ++i) {
        const TriMesh::VertexHandle c(static_cast<int>(i));
        if (m.status(c).deleted() || ctx.work.type(c) != VertexType::Corner) continue;
        const int cap = corner_face_cap(m, c, radians(ctx.tuning.corner_fan_angle_deg));
        // each pass takes one face away, so the valence bounds the passes
        for (int pass = valence(m, c); pass > 0; --pass) {
            if (valence(m, c) - (m.is_boundary(c) ? 1 : 0) <= cap) break;
            ring.clear();
            for (auto h : m.voh_range(c)) {
                if (!m.face_handle(h).is_valid()) continue;
                const auto g = m.next_halfedge_handle(h);  // the edge of face(h) opposite c
                const auto e = m.edge_handle(g);
                if (ctx.work.is_feature(e) || ctx.work.type(m.from_vertex_handle(g)) == VertexType::Corner ||
                    ctx.work.type(m.to_vertex_handle(g)) == VertexType::Corner)
                    continue;
                ring.emplace_back(m.calc_edge_sqr_length(e), e);
            }
            std::sort(ring.begin(), ring.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
            bool collapsed = false;
            for (const auto& entry : ring)
                if (ctx.ops.collapse_edge(entry.second, FaceRule::Repair) == OpRefusal::None) {
                    collapsed = true;
                    break;
                }
            if (!collapsed) break;
            ++removed;
        }
    }
    return removed;
}

std::int64_t valence_energy(const WorkMesh& work)
{
    std::int64_t r = 0;
    for (auto v : work.mesh.vertices()) {
        if (work.type(v) == VertexType::Corner) continue;
        const std::int64_t d = static_cast<std::int64_t>(valence(work.mesh, v) - optimal_valence(work.mesh, v));
        r += d * d;
    }
    return r;
}

void regularize_connectivity(StageContext& ctx, std::int64_t target_vertex_count, RegularizationStats& stats)
{
    stats.energy_before = valence_energy(ctx.work);
    Regularizer(ctx, target_vertex_count, stats).run();
    stats.energy_after = valence_energy(ctx.work);
}

}  // namespace esr
