#include "esr/pipeline/area_remeshing.h"

#include "esr/core/random.h"
#include "esr/pipeline/regularization.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace esr {

namespace {

// One relocation of v towards its area-based, angle-based or centroid target, lifted through
// `map`. `star` and `mu` are the caller's scratch space.
void relocate_vertex(StageContext& ctx, SurfaceMap& map, TriMesh::VertexHandle v, RelocationMode mode,
                     const MoveOptions& options, MoveStats& stats, StarMap& star, std::vector<double>& mu)
{
    if (ctx.work.mesh.status(v).deleted()) return;
    if (ctx.work.type(v) == VertexType::Corner) return;
    if (!build_star_map(ctx.work, v, star)) return;
    Eigen::Vector2d target;
    bool ok;
    if (mode == RelocationMode::Area) {
        // mu'_i = (Psi(v_i) + Psi(v_i+1)) / 2 over the star triangle (v, v_i, v_i+1)
        const TriMesh& original = map.original();
        const std::size_t n = star.triangle_count();
        mu.resize(n);
        double sum = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            const auto& p = ctx.work.surface(star.ring[i]);
            const auto& q = ctx.work.surface(star.ring[star.next(static_cast<int>(i))]);
            mu[i] = 0.5 * (ctx.density.at(original, p.face, p.bary) + ctx.density.at(original, q.face, q.bary));
            sum += mu[i];
        }
        for (double& x : mu) x /= sum;
        ok = area_target(star, mu, target);
    } else if (mode == RelocationMode::Centroid) {
        ok = centroid_target(star, target);
    } else if (mode == RelocationMode::BestAngle) {
        ok = best_angle_target(star, target);
    } else {
        ok = angle_target(star, target);
    }
    if (ok) move_vertex(ctx.work, map, star, target, options, stats);
}

MoveStats relocate_list(StageContext& ctx, const std::vector<TriMesh::VertexHandle>& vertices, RelocationMode mode,
                        const MoveOptions& options)
{
    MoveStats stats;
    StarMap star;
    std::vector<double> mu;
    std::size_t visited = 0;
    for (auto v : vertices) {
        if ((++visited & 63) == 0) ctx.progress.poll(ctx.stage);
        relocate_vertex(ctx, ctx.map, v, mode, options, stats, star, mu);
    }
    ctx.moves += stats;
    return stats;
}

}  // namespace

MoveStats relocation_pass(StageContext& ctx, RelocationMode mode, const MoveOptions& options)
{
    // Lane i moves the inner vertices of slab i with its own surface map (patch pool and walk
    // state), lane 0 then the border: the result depends on the number of lanes, never on the
    // number of threads or their timing; with one core the lanes run one after the other.
    std::vector<SurfaceMap*> maps{&ctx.map};
    maps.insert(maps.end(), ctx.lane_maps.begin(), ctx.lane_maps.end());
    const std::size_t n_lanes = maps.size();
    RelocationSplit split = split_for_relocation(ctx.work, n_lanes);
    // Each lane starts its sweep at a place the seed picks. The outcome of a run depends on the
    // visiting order far more than on the walks' random starts (the horse's irregular share
    // spans 6.4-7.0 % over five starting points), so only this makes seeds sample it.
    for (std::size_t lane = 0; lane < n_lanes; ++lane) {
        auto& list = split.lanes[lane];
        const auto start = static_cast<std::size_t>(unit_hash(ctx.options.random_seed, lane + 0x632BE59BD9B4E019ull) * list.size());
        std::rotate(list.begin(), list.begin() + std::min(start, list.size()), list.end());
    }
    ctx.progress.poll(ctx.stage);
    std::vector<MoveStats> stats(n_lanes);
    std::vector<std::exception_ptr> failures(n_lanes);
    std::atomic<bool> stop{false};
    // `calling_thread`: this lane runs on the caller's thread, which alone may poll the progress
    // callback (a cancel request is an exception there; it stops the other lanes too)
    auto run_lane = [&](std::size_t lane, bool calling_thread) {
        try {  // an exception must not leave a worker thread: std::terminate would end Blender
            StarMap star;
            std::vector<double> mu;
            std::size_t visited = 0;
            for (auto v : split.lanes[lane]) {
                if (stop.load(std::memory_order_relaxed)) break;
                if (calling_thread && (++visited & 63) == 0) ctx.progress.poll(ctx.stage);
                relocate_vertex(ctx, *maps[lane], v, mode, options, stats[lane], star, mu);
            }
        } catch (...) {
            failures[lane] = std::current_exception();
            stop = true;
        }
    };
    if (ctx.use_threads && std::thread::hardware_concurrency() > 1 && n_lanes > 1) {
        std::mutex done_mutex;
        std::condition_variable done;
        std::size_t running = n_lanes - 1;
        std::vector<std::thread> workers;
        for (std::size_t lane = 1; lane < n_lanes; ++lane)
            workers.emplace_back([&, lane] {
                run_lane(lane, false);
                const std::lock_guard<std::mutex> lock(done_mutex);
                --running;
                done.notify_one();
            });
        run_lane(0, true);
        // The caller goes on polling while the other lanes finish (on a million faces a lane
        // ran a second or two longer than the other): a cancel request stops them and is
        // rethrown below as a lane's failure would be.
        {
            std::unique_lock<std::mutex> lock(done_mutex);
            while (!done.wait_for(lock, std::chrono::milliseconds(50), [&] { return running == 0; })) {
                lock.unlock();
                try {
                    ctx.progress.poll(ctx.stage);
                } catch (...) {
                    if (!failures[0]) failures[0] = std::current_exception();  // lane 0 has ended
                    stop = true;
                }
                lock.lock();
            }
        }
        for (auto& w : workers) w.join();
    } else {
        for (std::size_t lane = 0; lane < n_lanes; ++lane) run_lane(lane, true);
    }
    for (const auto& f : failures)
        if (f) std::rethrow_exception(f);
    ctx.progress.poll(ctx.stage);
    MoveStats total;
    for (const auto& s : stats) total += s;
    ctx.moves += total;
    total += relocate_list(ctx, split.border, mode, options);
    return total;
}

void local_area_step(StageContext& ctx, const std::vector<TriMesh::VertexHandle>& vertices, int area_iterations)
{
    for (int i = 0; i < area_iterations; ++i) relocate_list(ctx, vertices, RelocationMode::Area, ctx.move);
    delaunay_flip_pass(ctx);
}

namespace {
// A Delaunay flip must raise the smallest angle by more than this (LocalOps::flip).
constexpr double kDelaunayMinGainRad = 1e-3;
}  // namespace

std::size_t delaunay_flip_pass(StageContext& ctx, bool keep_regularity, double repair_angle_rad)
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
        return !m.is_boundary(e) && flip_raises_min_angle(m, e, kDelaunayMinGainRad, &before_tan[e.idx()]);
    };
    auto rule_range = [&](std::size_t from, std::size_t to) {
        for (std::size_t i = from; i < to; ++i) {
            const TriMesh::EdgeHandle e(static_cast<int>(i));
            if (queued[i] && !m.status(e).deleted()) raises[i] = angle_rule(e);
        }
    };
    const std::size_t n_edges = m.n_edges();
    if (ctx.use_threads && std::thread::hardware_concurrency() > 1) {
        std::thread other(rule_range, n_edges / 2, n_edges);  // pure arithmetic: nothing throws
        rule_range(0, n_edges / 2);
        other.join();
    } else {
        rule_range(0, n_edges);
    }
    const double repair_tan = min_angle_tan_bound(repair_angle_rad);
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
        if (keep_regularity) {
            if (!flip_ok(m, e)) continue;
            repair = before_tan[e.idx()] < repair_tan;
            if (!repair && flip_valence_energy_change(ctx.work, e) > 0) continue;
        }
        if (ctx.ops.flip(e, true, kDelaunayMinGainRad, repair) != OpRefusal::None) continue;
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

void area_based_remeshing(StageContext& ctx, int steps, int area_iterations, Stage stage)
{
    for (int s = 0; s < steps; ++s) {
        for (int i = 0; i < area_iterations; ++i) relocation_pass(ctx, RelocationMode::Area, ctx.move);
        delaunay_flip_pass(ctx);
        ctx.progress.checkpoint(stage, static_cast<double>(s + 1) / steps);
    }
}

std::size_t remove_valence_three(StageContext& ctx)
{
    TriMesh& m = ctx.work.mesh;
    std::vector<TriMesh::VertexHandle> threes;
    for (auto v : m.vertices())
        if (ctx.work.type(v) == VertexType::Smooth && !m.is_boundary(v) && valence(m, v) == 3) threes.push_back(v);
    std::size_t removed = 0;
    std::vector<TriMesh::HalfedgeHandle> out;
    for (auto v : threes) {
        if (m.status(v).deleted() || valence(m, v) != 3) continue;
        out.clear();
        for (auto h : m.voh_range(v)) out.push_back(h);
        for (auto h : out)
            if (ctx.ops.collapse(h, true) == OpRefusal::None) {
                ++removed;
                break;
            }
    }
    return removed;
}

std::size_t remove_slivers(StageContext& ctx, double max_angle_rad)
{
    TriMesh& m = ctx.work.mesh;
    std::vector<TriMesh::FaceHandle> slivers;
    for (auto f : m.faces()) {
        auto h = m.halfedge_handle(f);
        const Vec3& a = m.point(m.from_vertex_handle(h));
        const Vec3& b = m.point(m.to_vertex_handle(h));
        const Vec3& c = m.point(m.to_vertex_handle(m.next_halfedge_handle(h)));
        if (min_triangle_angle(a, b, c) < max_angle_rad) slivers.push_back(f);
    }
    std::size_t done = 0;
    for (auto f : slivers) {
        if (m.status(f).deleted()) continue;
        // the face's edges, longest first
        std::vector<std::pair<double, TriMesh::EdgeHandle>> edges;
        for (auto h : m.fh_range(f)) edges.emplace_back(m.calc_edge_sqr_length(m.edge_handle(h)), m.edge_handle(h));
        std::sort(edges.begin(), edges.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
        if (ctx.ops.flip(edges.front().second, true, kDelaunayMinGainRad, true) == OpRefusal::None ||
            ctx.ops.collapse_edge(edges.back().second, true) == OpRefusal::None)
            ++done;
    }
    return done;
}

namespace {
constexpr double kSliverErrorBudget = 0.5;
// The sliver moves' second try (MoveOptions::relaxed_gap_fraction): 0.1 keeps every Hausdorff
// error of seeds 1-6 on the paper models as it was; 0.2 raised the cow's to 6.4e-3 on seed 2
// (5.9 before).
constexpr double kRelaxedGapFraction = 0.1;
// ... and stage 4's (angle_based_smoothing): 0.01 and 0.03 gave the same quality, 0.1 raised the
// cow's error to 6.0e-3 (seeds 1-6).
constexpr double kSmoothingGapFraction = 0.01;

// The smallest angle of the star's triangles with the centre at c, in the map; -1 if one folds.
double star_min_angle(const StarMap& star, const Eigen::Vector2d& c)
{
    double smallest, sum;
    return star_angles(star, c, smallest, sum) ? smallest : -1.0;
}

// One round of improve_slivers: every vertex of a face under max_angle_rad to the best nearby
// point that `move` accepts. Returns the number of moves.
std::size_t improve_sliver_round(StageContext& ctx, double max_angle_rad, const MoveOptions& move, MoveStats& stats)
{
    TriMesh& m = ctx.work.mesh;
    StarMap star;
    std::vector<TriMesh::VertexHandle> vertices;
    std::vector<Eigen::Vector2d> candidates;
    std::vector<std::pair<double, Eigen::Vector2d>> ranked;
    const std::size_t before = stats.moved;
    for (auto f : m.faces()) {
        const auto h = m.halfedge_handle(f);
        const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
        const auto c = m.to_vertex_handle(m.next_halfedge_handle(h));
        if (min_triangle_angle(m.point(a), m.point(b), m.point(c)) < max_angle_rad)
            for (auto v : {a, b, c})
                if (ctx.work.type(v) != VertexType::Corner) vertices.push_back(v);
    }
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    for (auto v : vertices) {
        if (!build_star_map(ctx.work, v, star)) continue;
        // candidates in the map: the two smoothing targets and a few steps in every direction
        // (along the curve for curve vertices), ranked by the map's smallest angle
        candidates.clear();
        for_each_nearby_point(star, {0.05, 0.15, 0.3}, 12,
                              [&](const Eigen::Vector2d& c) { candidates.push_back(c); });
        // every candidate that beats the centre, best first, until one is kept: the best alone
        // was often refused where a shorter or sideways step passed (seeds 1-8, min angle:
        // helmet 16.6 -> 18.2 deg over seeds 1-16, triceratops 7.5 -> 9.7, horse 11.6 -> 12.6,
        // feline 10.7 -> 12.4, camel 6.5 -> 12.4, cow 12.8 -> 13.9; errors and irregular share
        // unchanged)
        const double now = star_min_angle(star, Eigen::Vector2d::Zero());
        ranked.clear();
        for (const auto& cand : candidates) {
            const double angle = star_min_angle(star, cand);
            if (angle > now + 1e-3) ranked.emplace_back(angle, cand);
        }
        if (ranked.empty()) continue;  // nothing to try: spare the star's fidelity errors
        std::stable_sort(ranked.begin(), ranked.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
        // The star's worst fidelity error (err of §4.1, admissible up to 1) may grow only up to
        // kSliverErrorBudget: admissible moves chosen by angle alone raised triceratops'
        // Hausdorff error from 4.7 to 7.4e-3 (seed 1); never raising it kept fandisk's min
        // angle at 16.8 deg (3 seeds), this budget 19.8 with the same errors.
        auto worst_error = [&] {
            double e = 0.0;
            for (auto f : m.vf_range(v)) e = std::max(e, ctx.ops.face_error(f));
            return e;
        };
        const double allowed =
            std::max(worst_error() * (1.0 + move.no_worse_tolerance), kSliverErrorBudget);
        for (const auto& candidate : ranked) {
            const SurfacePoint old_point = ctx.work.surface(v);
            const Vec3 old_normal = ctx.work.surface_normal(v), old_x = m.point(v);
            const double old_arc = ctx.work.arc(v);
            if (move_vertex(ctx.work, ctx.map, star, candidate.second, move, stats) != MoveRefusal::None) continue;
            if (worst_error() <= allowed) break;
            ctx.work.set_surface(v, old_point, old_normal);
            if (ctx.work.type(v) == VertexType::Curve) ctx.work.set_curve_position(v, ctx.work.curve(v), old_arc);
            m.point(v) = old_x;
            --stats.moved;
            ++stats.inadmissible;
        }
    }
    return stats.moved - before;
}
}  // namespace

std::size_t improve_slivers(StageContext& ctx, double max_angle_rad, int rounds, double worsening_tolerance)
{
    MoveOptions move = ctx.move;
    move.keep_min_angle = true;
    // Where the star already fails the fidelity test (an input face kept whole between vertices
    // whose normals differ by more than theta_dist, a crease end), no move can pass it: a
    // refused move is tried again accepting faces no worse than the star's worst, if the star's
    // gap to M_O stays small. Over seeds 1-6, min angle: cow 8.0 -> 9.2 deg, helmet 9.1 ->
    // 10.2, triceratops 5.1 -> 5.8, horse 10.9 -> 11.1, feline 5.8 -> 5.9; irregular share and
    // Hausdorff errors unchanged (within 0.07 points and 0.04e-3); fandisk, camel, elephant,
    // mushroom and the open meshes within 0.3 deg.
    move.relaxed_gap_fraction = kRelaxedGapFraction;
    move.no_worse_tolerance = worsening_tolerance;
    MoveStats stats;
    for (int round = 0; round < rounds; ++round)
        if (improve_sliver_round(ctx, max_angle_rad, move, stats) == 0) break;
    ctx.moves += stats;
    return stats.moved;
}

void angle_based_smoothing(StageContext& ctx, int passes, bool monotone, double repair_angle_rad)
{
    MoveOptions move = ctx.move;
    move.keep_min_angle = monotone;
    // Stage 4 gives moves refused for fidelity a second try too (MoveOptions::relaxed_gap_fraction),
    // with a tighter gap: where the input froze the stars (sharp regions that are not creases)
    // the regularized connectivity can then be smoothed. Seeds 1-6: triceratops 12.6 -> 11.7 %
    // irregular, helmet 7.45 -> 7.2 %, min angle cow 9.2 -> 10.2 deg and helmet 10.2 -> 11.3
    // (triceratops 5.8 -> 5.5), Hausdorff errors within 0.08e-3 (cow 5.65 -> 5.63, helmet 6.58 ->
    // 6.52, feline 3.64 -> 3.70). All stages with 0.1 (the sliver moves' value) raised the errors
    // by 0.2-0.5e-3 (cow 6.2e-3); stage 2 as well, at 0.03: cow and helmet 0.3 points more irregular.
    move.relaxed_gap_fraction = kSmoothingGapFraction;
    for (int p = 0; p < passes; ++p) {
        relocation_pass(ctx, p % 2 == 0 ? RelocationMode::Angle : RelocationMode::Centroid, move);
        delaunay_flip_pass(ctx, true, repair_angle_rad);
        ctx.progress.checkpoint(Stage::AngleSmoothing, static_cast<double>(p + 1) / passes);
    }
}

}  // namespace esr
