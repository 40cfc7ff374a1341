#include "esr/pipeline/delaunay_flips.h"

#include "esr/pipeline/regularization.h"

#include <deque>
#include <thread>
#include <vector>

namespace esr {

namespace {

// The pass of delaunay_flip_pass; `keep` is null for the plain pass.
std::size_t flip_pass(StageContext& ctx, const KeepRegularity* keep)
{
    TriMesh& m = ctx.work.mesh;
    std::deque<TriMesh::EdgeHandle> queue;
    std::vector<char> queued(m.n_edges(), 0);
    for (auto e : m.edges())
        if (!ctx.work.is_feature(e)) {
            queue.push_back(e);
            queued[e.idx()] = 1;
        }
    // The angle rule first, for every edge at once and in two threads: it refuses most edges and
    // reads only the four points of the edge's quad, which no flip moves. An edge keeps that
    // answer until a flip changes its quad (changed[]); only then is the rule applied again.
    // The pass is what it was edge by edge (cow: the calling thread's share of the rule halves).
    std::vector<char> raises(m.n_edges(), 0), changed(m.n_edges(), 0);
    std::vector<double> before_tan(m.n_edges(), 0.0);  // the faces' smallest angle, as min_angle_tan
    auto angle_rule = [&](TriMesh::EdgeHandle e) {
        return !m.is_boundary(e) && flip_raises_min_angle(m, e, ctx.tuning.delaunay_min_gain_rad, &before_tan[e.idx()]);
    };
    auto rule_range = [&](std::size_t from, std::size_t to) {
        for (std::size_t i = from; i < to; ++i) {
            const TriMesh::EdgeHandle e(static_cast<int>(i));
            if (queued[i] && !m.status(e).deleted()) raises[i] = angle_rule(e);
        }
    };
    const std::size_t n_edges = m.n_edges();
    if (ctx.threads > 1) {
        std::thread other(rule_range, n_edges / 2, n_edges);  // pure arithmetic: nothing throws
        rule_range(0, n_edges / 2);
        other.join();
    } else {
        rule_range(0, n_edges);
    }
    const double repair_tan = keep ? min_angle_tan_bound(keep->repair_angle_rad) : 0.0;
    const std::size_t budget = 20 * m.n_edges();
    std::size_t flips = 0, steps = 0;
    while (!queue.empty() && steps++ < budget) {
        if ((steps & 4095) == 0) ctx.progress.poll(ctx.stage);  // a pass over a million faces takes a second
        const auto e = queue.front();
        queue.pop_front();
        queued[e.idx()] = 0;
        if (m.status(e).deleted()) continue;
        if (changed[e.idx()]) {
            raises[e.idx()] = angle_rule(e);
            changed[e.idx()] = 0;
        }
        if (!raises[e.idx()]) continue;
        bool repair = false;
        if (keep) {
            if (!flip_ok(m, e)) continue;
            repair = before_tan[e.idx()] < repair_tan;
            if (!repair && flip_energy_change(ctx.work, e) > 0) continue;
        }
        if (ctx.ops.flip(e, FlipRule::RaisesMinAngle, repair ? FaceRule::Repair : FaceRule::Faithful) != OpRefusal::None)
            continue;
        ++flips;
        changed[e.idx()] = 1;  // the new diagonal
        // the four edges of the quad may now be flippable
        const auto h = m.halfedge_handle(e, 0), o = m.halfedge_handle(e, 1);
        for (auto g : {m.next_halfedge_handle(h), m.prev_halfedge_handle(h), m.next_halfedge_handle(o),
                       m.prev_halfedge_handle(o)}) {
            const auto x = m.edge_handle(g);
            changed[x.idx()] = 1;
            if (!queued[x.idx()] && !ctx.work.is_feature(x)) {
                queue.push_back(x);
                queued[x.idx()] = 1;
            }
        }
    }
    return flips;
}

}  // namespace

std::size_t delaunay_flip_pass(StageContext& ctx) { return flip_pass(ctx, nullptr); }

std::size_t delaunay_flip_pass(StageContext& ctx, KeepRegularity keep) { return flip_pass(ctx, &keep); }

}  // namespace esr
