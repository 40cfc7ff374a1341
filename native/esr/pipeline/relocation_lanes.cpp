#include "esr/pipeline/relocation_lanes.h"

#include "esr/core/random.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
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

// Each lane starts its sweep at a place the seed picks. The outcome of a run depends on the
// visiting order far more than on the walks' random starts (the horse's irregular share spans
// 6.4-7.0 % over five starting points), so only this makes seeds sample it
// (docs/DESIGN.md#visiting-order).
void start_where_the_seed_says(RelocationSplit& split, std::uint64_t seed)
{
    for (std::size_t lane = 0; lane < split.lanes.size(); ++lane) {
        auto& list = split.lanes[lane];
        const auto start = static_cast<std::size_t>(unit_hash(seed, lane + 0x632BE59BD9B4E019ull) * list.size());
        std::rotate(list.begin(), list.begin() + std::min(start, list.size()), list.end());
    }
}

}  // namespace

RelocationSplit split_for_relocation(const WorkMesh& work, std::size_t n_lanes)
{
    const TriMesh& m = work.mesh;
    RelocationSplit split;
    n_lanes = std::max<std::size_t>(n_lanes, 1);
    split.lanes.resize(n_lanes);
    std::vector<TriMesh::VertexHandle> movable;
    Vec3 lo(HUGE_VAL, HUGE_VAL, HUGE_VAL), hi(-HUGE_VAL, -HUGE_VAL, -HUGE_VAL);
    for (auto v : m.vertices()) {
        if (work.type(v) == VertexType::Corner) continue;
        movable.push_back(v);
        lo.minimize(m.point(v));
        hi.maximize(m.point(v));
    }
    if (movable.empty()) return split;
    const Vec3 extent = hi - lo;
    const int axis = extent[0] >= extent[1] && extent[0] >= extent[2] ? 0 : (extent[1] >= extent[2] ? 1 : 2);
    // slab of every vertex by rank along the axis (ties by index: the same split on any machine);
    // slab i holds the ranks r with floor(r lanes / n) = i, i.e. up to ceil((i + 1) n / lanes),
    // found by partitioning, not sorting
    std::vector<TriMesh::VertexHandle> ranked = movable;
    auto before = [&](auto a, auto b) {
        const double xa = m.point(a)[axis], xb = m.point(b)[axis];
        return xa < xb || (xa == xb && a.idx() < b.idx());
    };
    std::vector<int> slab(m.n_vertices(), -1);  // corners stay -1: they never move
    auto from = ranked.begin();
    for (std::size_t lane = 0; lane < n_lanes; ++lane) {
        const auto to = ranked.begin() + static_cast<std::ptrdiff_t>(((lane + 1) * ranked.size() + n_lanes - 1) / n_lanes);
        if (lane + 1 < n_lanes) std::nth_element(from, to, ranked.end(), before);
        for (auto it = from; it != to; ++it) slab[it->idx()] = static_cast<int>(lane);
        from = to;
    }
    for (auto v : movable) {
        bool inner = true;
        for (auto w : m.vv_range(v))
            if (slab[w.idx()] >= 0 && slab[w.idx()] != slab[v.idx()]) inner = false;
        (inner ? split.lanes[slab[v.idx()]] : split.border).push_back(v);
    }
    return split;
}

MoveStats relocate_vertices(StageContext& ctx, const std::vector<TriMesh::VertexHandle>& vertices, RelocationMode mode,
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

MoveStats relocation_pass(StageContext& ctx, RelocationMode mode, const MoveOptions& options)
{
    // Lane i moves the inner vertices of slab i with its own surface map (patch pool and walk
    // state), lane 0 then the border: the result depends on the number of lanes, never on the
    // number of threads or their timing; with one core the lanes run one after the other.
    std::vector<SurfaceMap*> maps{&ctx.map};
    maps.insert(maps.end(), ctx.lane_maps.begin(), ctx.lane_maps.end());
    const std::size_t n_lanes = maps.size();
    RelocationSplit split = split_for_relocation(ctx.work, n_lanes);
    start_where_the_seed_says(split, ctx.options.random_seed);
    ctx.progress.poll(ctx.stage);
    std::vector<MoveStats> stats(n_lanes);
    std::vector<std::exception_ptr> failures(n_lanes);
    std::atomic<bool> stop{false};
    // Only the caller's thread may poll the progress callback (a cancel request is an exception
    // there; it stops the other lanes too).
    enum class Thread { Caller, Worker };
    auto run_lane = [&](std::size_t lane, Thread thread) {
        try {  // an exception must not leave a worker thread: std::terminate would end Blender
            StarMap star;
            std::vector<double> mu;
            std::size_t visited = 0;
            for (auto v : split.lanes[lane]) {
                if (stop.load(std::memory_order_relaxed)) break;
                if (thread == Thread::Caller && (++visited & 63) == 0) ctx.progress.poll(ctx.stage);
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
                run_lane(lane, Thread::Worker);
                const std::lock_guard<std::mutex> lock(done_mutex);
                --running;
                done.notify_one();
            });
        run_lane(0, Thread::Caller);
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
        for (std::size_t lane = 0; lane < n_lanes; ++lane) run_lane(lane, Thread::Caller);
    }
    for (const auto& f : failures)
        if (f) std::rethrow_exception(f);
    ctx.progress.poll(ctx.stage);
    MoveStats total;
    for (const auto& s : stats) total += s;
    ctx.moves += total;
    total += relocate_vertices(ctx, split.border, mode, options);
    return total;
}

}  // namespace esr
