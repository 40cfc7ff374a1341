#include "esr/pipeline/remesh.h"

#include "esr/core/errors.h"
#include "esr/pipeline/angle_smoothing.h"
#include "esr/pipeline/area_remeshing.h"
#include "esr/pipeline/count_tolerance.h"
#include "esr/pipeline/final_repair.h"
#include "esr/pipeline/memory_guard.h"
#include "esr/pipeline/parallel_tasks.h"
#include "esr/pipeline/redistribution.h"
#include "esr/pipeline/result_check.h"
#include "esr/surface/density.h"
#include "esr/surface/pn_triangles.h"

#include <chrono>
#include <cmath>
#include <deque>
#include <string>
#include <utility>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace esr {

namespace {

std::int64_t target_vertex_count(const RemeshOptions& options, const TriMesh& original)
{
    return options.target_vertex_count > 0 ? options.target_vertex_count : static_cast<std::int64_t>(original.n_vertices());
}

// Times the stages into RemeshStats::stage_seconds, one at a time, and announces each to the
// progress as it starts.
class StageClock {
public:
    StageClock(Progress& progress, StageSeconds& seconds) : progress_(progress), seconds_(seconds) {}
    ~StageClock() { stop(); }
    void start(Stage stage)
    {
        stop();
        start_ = std::chrono::steady_clock::now();
        progress_.stage_begin(stage);
        stage_ = stage;
        running_ = true;
    }
    void stop()
    {
        if (!running_) return;
        seconds_.of(stage_) += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        running_ = false;
    }

private:
    Progress& progress_;
    StageSeconds& seconds_;
    Stage stage_ = Stage::Preparation;
    bool running_ = false;
    std::chrono::steady_clock::time_point start_;
};

// M_O as a surface (paper §2): its features, its PN triangles and the density Psi over it.
PnOptions pn_options(const Tuning& tuning)
{
    PnOptions pn;
    pn.max_bulge_over_diagonal = tuning.pn_max_bulge_over_diagonal;
    pn.max_tilt_rad = radians(tuning.pn_max_tilt_deg);
    pn.straight_edge_angle_rad = radians(tuning.pn_straight_edge_deg);
    return pn;
}

DensityOptions density_options(const RemeshOptions& options, const Tuning& tuning)
{
    DensityOptions density;
    density.curvature_alpha = options.curvature_alpha;
    density.contrast = options.density_contrast;
    density.smoothing_iterations = options.density_smoothing_iterations;
    density.painted_density_ratio = options.painted_density_ratio;
    density.smoothing_step = tuning.density_smoothing_step;
    density.low_percentile = tuning.density_low_percentile;
    density.high_percentile = tuning.density_high_percentile;
    density.max_ratio = tuning.density_max_ratio;
    return density;
}

// M_O's features, the target refused first if they and the topology do not allow it
// (check_target_reachable), before the PN surface is built.
Features reachable_features(const TriMesh& original, const RemeshOptions& options, const Tuning& tuning,
                            std::int64_t target, const std::vector<std::pair<int, int>>& marked_edges,
                            const std::vector<std::pair<int, int>>& constraint_edges, Progress& progress)
{
    Features features = detect_features(original, feature_options(options, original, tuning), marked_edges, &progress,
                                        constraint_edges);
    check_target_reachable(original, features, target);
    return features;
}

// What the stages read of M_O. The PN surface reads `features`' corner normals where they are,
// so a Reference is built in place, features first, and is never copied or moved (a Reference
// assembled from moved parts left the surface reading a destroyed vector).
struct Reference {
    Reference(const TriMesh& original, const RemeshOptions& options, const Tuning& tuning, std::int64_t target,
              const std::vector<std::pair<int, int>>& marked_edges,
              const std::vector<std::pair<int, int>>& constraint_edges, const std::vector<double>& density_weights,
              Progress& progress)
        : features(reachable_features(original, options, tuning, target, marked_edges, constraint_edges, progress)),
          pn(original, features, pn_options(tuning), &progress),
          density(original, features, density_options(options, tuning), density_weights)
    {
        progress.poll(Stage::Preparation);
    }
    Reference(const Reference&) = delete;
    Reference& operator=(const Reference&) = delete;

    Features features;
    PnSurface pn;
    Density density;
};

// T = tau x the result's face count (paper §4.4)
std::size_t patch_lifetime(const RemeshOptions& options, std::int64_t target)
{
    return static_cast<std::size_t>(options.patch_lifetime_factor * 2.0 * static_cast<double>(target)) + 1;
}

FidelityThresholds fidelity_thresholds(const RemeshOptions& options)
{
    return FidelityThresholds::from_angles(options.smoothness_angle_rad, options.distance_angle_rad);
}

// M and its maps onto M_O (paper §3.2, §4), and the local operations on M. One surface map per
// relocation slab (patch pool and walk state); a fixed number keeps results machine-independent
// (docs/DESIGN.md#slabs).
struct Tracking {
    Tracking(const TriMesh& original, const Reference& reference, const RemeshOptions& options, const Tuning& tuning,
             std::int64_t target, Progress& progress)
        : map(original, reference.features, reference.pn, patch_lifetime(options, target), options.random_seed,
              PatchOptions{tuning.patch_max_faces}),
          work(original, reference.features, reference.pn, &progress),
          ops(work, map, fidelity_thresholds(options), tuning)
    {
        for (std::size_t slab = 1; slab < tuning.relocation_slabs; ++slab)
            lane_maps.emplace_back(original, reference.features, reference.pn, patch_lifetime(options, target),
                                   options.random_seed ^ (0x9e3779b97f4a7c15ull * slab), PatchOptions{tuning.patch_max_faces});
    }

    // What the stages work on; slab 0 relocates with `map`, slab i with lane_maps[i - 1].
    StageContext context(const Density& density, const RemeshOptions& options, const Tuning& tuning, Progress& progress)
    {
        MoveOptions move;
        move.fidelity = fidelity_thresholds(options);
        move.max_halvings = tuning.kernel_halvings;
        move.refused_step_halvings = tuning.refused_step_halvings;
        move.curve_chord_gap = tuning.curve_chord_gap;
        StageContext ctx{work, map, density, ops, move, options, tuning, progress, {}, Stage::Preparation, {},
                         available_threads()};
        for (auto& lane : lane_maps) ctx.lane_maps.push_back(&lane);
        return ctx;
    }

    SurfaceMap map;
    std::deque<SurfaceMap> lane_maps;  // a deque: the maps stay where the context points
    WorkMesh work;
    LocalOps ops;
};

// Starts `stage`: timed from here, announced to the progress, named by the stages' polls.
void begin(Stage stage, StageClock& clock, StageContext& ctx)
{
    clock.start(stage);
    ctx.stage = stage;
}

// Stage 1 (paper §3.4): refine what violates the fidelity criteria, then reach the vertex count.
void reach_vertex_count(StageContext& ctx, std::int64_t target, VertexCountStats& stats)
{
    refine_violating_regions(ctx, stats);
    const SizeField size(ctx.map.original(), ctx.density, target);
    // Decimation alone would keep the input's long edges, so where the input has more vertices
    // than the target those over Tuning::long_edge_ratio of the size field are split first, and
    // decimation takes the extra vertices away where edges are short; when refining, the splits
    // are the count's own (docs/DESIGN.md#long-edges). Where a region between creases holds far
    // fewer free vertices than the size field asks for (a cylinder with n-gon caps has them all
    // on its rims), no area step can fill it, so the input is redistributed whatever its count
    // (docs/DESIGN.md#uneven-sampling); evenly sampled inputs run as before. Where thin parts
    // stop the collapses above the target, the fidelity test is relaxed until the count is
    // reached (docs/DESIGN.md#stalled-decimation).
    const auto live = static_cast<std::int64_t>(ctx.work.live_vertex_count());
    if (regions_undersampled(ctx.work, SizeField(ctx.map.original(), ctx.density, live), ctx.tuning))
        redistribute(ctx, size, stats);
    else if (live > target)
        split_long_edges(ctx, size, ctx.tuning.long_edge_ratio, stats);
    adjust_vertex_count(ctx, size, target, stats);
    relax_stalled_count(ctx, size, target, stats);
    ctx.work.compact();
}

// Stages 3 and 4: connectivity regularization, then angle-based smoothing. A second round finds
// the easy and drifting edges the smoothing uncovered (measured on the paper's models: 0.5-1.8
// points fewer irregular vertices for about 30 % more time).
void regularize_and_smooth(StageContext& ctx, std::int64_t target, RegularizationStats& stats, StageClock& clock)
{
    for (int round = 0; round < ctx.options.regularization_rounds; ++round) {
        if (ctx.options.regularize) {
            begin(Stage::Regularization, clock, ctx);
            RegularizationStats pass;
            regularize_connectivity(ctx, target, pass);
            if (round == 0) stats = pass;
            else combine(stats, pass);
            ctx.work.mesh.garbage_collection();
        }
        begin(Stage::AngleSmoothing, clock, ctx);
        angle_based_smoothing(ctx, ctx.options.angle_iterations, StarAngles::MayFall,
                              KeepRegularity{radians(ctx.tuning.round_repair_angle_deg)});
        if (!ctx.options.regularize) break;  // more smoothing rounds would change nothing new
    }
}

// A clean mesh of the live elements of M, positions only.
TriMesh extract(const TriMesh& work)
{
    TriMesh out;
    std::vector<int> index(work.n_vertices(), -1);
    for (auto v : work.vertices()) {
        index[v.idx()] = static_cast<int>(out.n_vertices());
        out.add_vertex(work.point(v));
    }
    for (auto f : work.faces()) {
        TriMesh::VertexHandle vs[3];
        int i = 0;
        for (auto v : work.fv_range(f)) vs[i++] = TriMesh::VertexHandle(index[v.idx()]);
        ESR_CHECK(out.add_face(vs[0], vs[1], vs[2]).is_valid(), "the result is not manifold at face " << f.idx());
    }
    return out;
}

// Frees the extra slabs' surface maps once their statistics are counted, and gives the free
// memory back to the system, before the result map builds patches of its own on top of what
// the relocation left (docs/DESIGN.md#memory-guard). The slabs ran on worker threads: glibc
// keeps their patches' memory in those threads' arenas, which the caller's thread never
// reuses, and it keeps the free pages inside its arenas too; malloc_trim returns both.
void release_lane_maps(Tracking& tracking, StageContext& ctx)
{
    ctx.lane_maps.clear();
    tracking.lane_maps.clear();
#if defined(__GLIBC__)
    malloc_trim(0);
#endif
}

// The counts of the run's operations, moves, lifts and patches, all slabs together.
void count_work(const Tracking& tracking, const StageContext& ctx, RemeshStats& stats)
{
    stats.operations = tracking.ops.stats();
    stats.moves = ctx.moves;
    stats.tracking = tracking.map.stats();
    stats.patches = tracking.map.pool_stats();
    for (const auto& lane : tracking.lane_maps) {
        stats.tracking += lane.stats();
        stats.patches += lane.pool_stats();
    }
}

}  // namespace

FeatureOptions feature_options(const RemeshOptions& options, const TriMesh& original, const Tuning& tuning)
{
    FeatureOptions f;
    f.feature_angle_rad = options.feature_angle_rad;
    f.corner_angle_rad = options.corner_angle_rad;
    f.boundary_corners = options.keep_boundaries;
    f.max_noise_chain_edges = tuning.noise_chain_edges;
    f.min_wedge_angle_rad = radians(tuning.wedge_angle_deg);
    f.cone_deficit_rad = radians(tuning.cone_deficit_deg);
    // the edge length of equilateral triangles covering the surface with the target's 2N faces
    double area = 0.0;
    for (auto face : original.faces()) area += original.calc_face_area(face);
    const double n = static_cast<double>(options.target_vertex_count > 0 ? options.target_vertex_count
                                                                         : static_cast<std::int64_t>(original.n_vertices()));
    if (n > 0.0) {
        const double edge = std::sqrt(2.0 * area / (std::sqrt(3.0) * n));
        f.min_isolated_crease_length = tuning.isolated_crease_edges * edge;
        f.min_cone_tip_spacing = tuning.cone_tip_spacing_edges * edge;
        f.constraint_turn_span = tuning.constraint_turn_edges * edge;
    }
    return f;
}

RemeshResult remesh(const TriMesh& original, const RemeshOptions& options,
                    const std::vector<std::pair<int, int>>& marked_edges, const std::vector<double>& density_weights,
                    Progress* progress_in, const Tuning& tuning,
                    const std::vector<std::pair<int, int>>& constraint_edges)
{
    const auto start = std::chrono::steady_clock::now();
    validate(options);
    validate(tuning);
    if (original.n_faces() == 0) throw InvalidInputError("the mesh has no faces");
    Progress no_progress;
    Progress& progress = progress_in ? *progress_in : no_progress;
    RemeshResult result;
    RemeshStats& stats = result.stats;
    const std::int64_t target = target_vertex_count(options, original);
    check_memory(original.n_faces(), target, physical_memory());
    stats.target_vertex_count = target;
    StageClock clock(progress, stats.stage_seconds);

    clock.start(Stage::Preparation);
    stats.quality_before = measure_quality(original, &progress);
    progress.poll(Stage::Preparation);
    const Reference reference(original, options, tuning, target, marked_edges, constraint_edges, density_weights,
                              progress);
    stats.features.feature_edges = reference.features.feature_edge_count;
    stats.features.corners = reference.features.corner_count;
    stats.features.curves = reference.features.curves.size();
    Tracking tracking(original, reference, options, tuning, target, progress);
    StageContext ctx = tracking.context(reference.density, options, tuning, progress);
    progress.checkpoint(Stage::Preparation, 1.0);

    begin(Stage::VertexCount, clock, ctx);
    reach_vertex_count(ctx, target, stats.vertex_count);
    begin(Stage::AreaRemeshing, clock, ctx);
    area_based_remeshing(ctx, options.area_steps);
    regularize_and_smooth(ctx, target, stats.regularization, clock);
    begin(Stage::AngleSmoothing, clock, ctx);
    final_repair(ctx, target, stats.vertex_count);

    begin(Stage::Output, clock, ctx);
    result.mesh = extract(tracking.work.mesh);
    check_result(result.mesh, {stats.quality_before.topology, target, tuning.vertex_count_tolerance,
                               count_stop_reason(stats.vertex_count)});
    if (std::string relaxed = relaxation_warning(stats.vertex_count, options); !relaxed.empty())
        stats.warnings.push_back(std::move(relaxed));
    stats.quality_after = measure_quality(result.mesh);
    count_work(tracking, ctx, stats);
    release_lane_maps(tracking, ctx);
    result.map = map_result(tracking.work, tracking.map);
    clock.stop();
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

}  // namespace esr
