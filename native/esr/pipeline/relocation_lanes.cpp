#include "esr/pipeline/relocation_lanes.h"

#include "esr/core/random.h"

#include "esr/pipeline/parallel_tasks.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <optional>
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

// Each slab starts its sweep at a place the seed picks. The outcome of a run depends on the
// visiting order far more than on the walks' random starts (the horse's irregular share spans
// 6.4-7.0 % over five starting points), so only this makes seeds sample it
// (docs/DESIGN.md#visiting-order).
void start_where_the_seed_says(RelocationSplit& split, std::uint64_t seed)
{
    for (std::size_t slab = 0; slab < split.slabs.size(); ++slab) {
        auto& list = split.slabs[slab];
        const auto start = static_cast<std::size_t>(unit_hash(seed, slab + 0x632BE59BD9B4E019ull) * list.size());
        std::rotate(list.begin(), list.begin() + std::min(start, list.size()), list.end());
    }
}

// The slab of every movable vertex of M when the ranks along `axis` are cut into n_slabs equal
// parts: slab i holds the ranks r with floor(r n_slabs / n) = i, i.e. up to
// ceil((i + 1) n / n_slabs), found by partitioning, not sorting (ties by index: the same split on
// any machine). Corners stay -1: they never move.
std::vector<int> slab_of_vertices(const TriMesh& m, const std::vector<TriMesh::VertexHandle>& movable, int axis,
                                  std::size_t n_slabs)
{
    std::vector<TriMesh::VertexHandle> ranked = movable;
    auto before = [&](auto a, auto b) {
        const double xa = m.point(a)[axis], xb = m.point(b)[axis];
        return xa < xb || (xa == xb && a.idx() < b.idx());
    };
    std::vector<int> slab(m.n_vertices(), -1);
    auto from = ranked.begin();
    for (std::size_t i = 0; i < n_slabs; ++i) {
        const auto to = ranked.begin() + static_cast<std::ptrdiff_t>(((i + 1) * ranked.size() + n_slabs - 1) / n_slabs);
        if (i + 1 < n_slabs) std::nth_element(from, to, ranked.end(), before);
        for (auto it = from; it != to; ++it) slab[it->idx()] = static_cast<int>(i);
        from = to;
    }
    return slab;
}

// The split by `slab` (see RelocationSplit), or nothing when a border vertex has neighbours
// beyond its cut's two slabs or touches another cut's border.
std::optional<RelocationSplit> split_by_slabs(const TriMesh& m, const std::vector<TriMesh::VertexHandle>& movable,
                                              const std::vector<int>& slab, std::size_t n_slabs)
{
    RelocationSplit split;
    split.slabs.resize(n_slabs);
    split.borders.resize(n_slabs - 1);
    std::vector<int> cut(m.n_vertices(), -1);
    for (auto v : movable) {
        int lo = slab[v.idx()], hi = lo;
        for (auto w : m.vv_range(v))
            if (slab[w.idx()] >= 0) {
                lo = std::min(lo, slab[w.idx()]);
                hi = std::max(hi, slab[w.idx()]);
            }
        if (hi - lo > 1) return std::nullopt;
        if (lo == hi) {
            split.slabs[lo].push_back(v);
        } else {
            cut[v.idx()] = lo;
            split.borders[lo].push_back(v);
        }
    }
    for (const auto& border : split.borders)
        for (auto v : border)
            for (auto w : m.vv_range(v))
                if (cut[w.idx()] >= 0 && cut[w.idx()] != cut[v.idx()]) return std::nullopt;
    return split;
}

}  // namespace

RelocationSplit split_for_relocation(const WorkMesh& work, std::size_t most_slabs)
{
    const TriMesh& m = work.mesh;
    std::vector<TriMesh::VertexHandle> movable;
    Vec3 lo(HUGE_VAL, HUGE_VAL, HUGE_VAL), hi(-HUGE_VAL, -HUGE_VAL, -HUGE_VAL);
    for (auto v : m.vertices()) {
        if (work.type(v) == VertexType::Corner) continue;
        movable.push_back(v);
        lo.minimize(m.point(v));
        hi.maximize(m.point(v));
    }
    if (movable.empty()) return RelocationSplit{{{}}, {}};
    const Vec3 extent = hi - lo;
    const int axis = extent[0] >= extent[1] && extent[0] >= extent[2] ? 0 : (extent[1] >= extent[2] ? 1 : 2);
    // at most most_slabs - 1 tries: two slabs always split (their one border touches no other)
    for (std::size_t n = most_slabs; n > 1; --n)
        if (auto split = split_by_slabs(m, movable, slab_of_vertices(m, movable, axis, n), n)) return std::move(*split);
    return RelocationSplit{{movable}, {}};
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
    // Slab i's inner vertices move with map i, then the border of cut k with map k: which map
    // serves which vertex (its patch cache and walk state shape the result) is fixed by the
    // split, so the result depends on the number of maps, never on the number of threads or
    // their timing; with one thread the tasks run one after the other.
    std::vector<SurfaceMap*> maps{&ctx.map};
    maps.insert(maps.end(), ctx.lane_maps.begin(), ctx.lane_maps.end());
    RelocationSplit split = split_for_relocation(ctx.work, maps.size());
    start_where_the_seed_says(split, ctx.options.random_seed);
    ctx.progress.poll(ctx.stage);
    auto move_groups = [&](const std::vector<std::vector<TriMesh::VertexHandle>>& groups) {
        std::vector<MoveStats> stats(groups.size());
        run_tasks(groups.size(), ctx.threads, ctx.progress, ctx.stage,
                  [&](std::size_t group, bool on_caller, const std::atomic<bool>& stop) {
                      StarMap star;
                      std::vector<double> mu;
                      std::size_t visited = 0;
                      for (auto v : groups[group]) {
                          if (stop.load(std::memory_order_relaxed)) break;
                          if (on_caller && (++visited & 63) == 0) ctx.progress.poll(ctx.stage);
                          relocate_vertex(ctx, *maps[group], v, mode, options, stats[group], star, mu);
                      }
                  });
        MoveStats total;
        for (const auto& s : stats) total += s;
        return total;
    };
    MoveStats total = move_groups(split.slabs);
    total += move_groups(split.borders);
    ctx.progress.poll(ctx.stage);
    ctx.moves += total;
    return total;
}

}  // namespace esr
