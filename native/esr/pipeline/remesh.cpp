#include "esr/pipeline/remesh.h"

#include "esr/core/errors.h"
#include "esr/pipeline/angle_smoothing.h"
#include "esr/pipeline/area_remeshing.h"
#include "esr/pipeline/final_repair.h"
#include "esr/pipeline/memory_guard.h"
#include "esr/surface/density.h"
#include "esr/surface/pn_triangles.h"

#include <chrono>
#include <cmath>
#include <utility>

namespace esr {

namespace {

// Stage-4 Delaunay passes of the regularization rounds flip an edge that raises R only to
// repair a face with a smallest angle under this (the final repair's passes use a larger one).
constexpr double kRoundRepairAngleRad = 10.0 * M_PI / 180.0;
// Stage 1 splits edges longer than this times the size field's length before decimating.
constexpr double kLongEdgeRatio = 4.0 / 3.0;

// Detected creases touching no other crease and shorter than this many result edges are not
// kept (FeatureOptions::min_isolated_crease_length). Seeds 1-8: feline min angle 4.1 -> 7.9 deg,
// 8.2 -> 8.1 % irregular, error 3.6 -> 3.5e-3 (its 56 detected edges are folds a few input
// edges long: a chain of seven across 1.5 result edges made a cap of three corners at 2.2 deg,
// 3-edge loops ran round single faces); triceratops 5.3 -> 5.8 deg, 11.8 -> 11.6 %; horse error 3.85 -> 3.56e-3; cow,
// camel, fandisk unchanged. Open chains alone left the feline at 7.4 deg and 8.5 %.
constexpr double kMinIsolatedCreaseEdges = 2.0;
// Cone tips closer than this many result edges to another corner are not kept
// (FeatureOptions::min_cone_tip_spacing). Seeds 1-8, feline (two pairs of claw tips 0.12 and
// 0.24 edges apart): min angle 13.1 -> 14.2 deg, error 3.24 -> 3.11e-3, mean min angle +0.06;
// at 1 edge (two more pairs 0.66 and 0.83 apart) its error rose to 3.54e-3. Cow, camel,
// triceratops, elephant and horse unchanged.
constexpr double kConeTipSpacingEdges = 0.5;

std::int64_t target_vertex_count(const RemeshOptions& options, const TriMesh& original)
{
    return options.target_vertex_count > 0 ? options.target_vertex_count : static_cast<std::int64_t>(original.n_vertices());
}

// Times the stages into RemeshStats::stage_seconds, one at a time, and announces each to the
// progress as it starts.
class StageClock {
public:
    StageClock(Progress& progress, double* seconds) : progress_(progress), seconds_(seconds) {}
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
        seconds_[static_cast<int>(stage_)] +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        running_ = false;
    }

private:
    Progress& progress_;
    double* seconds_;
    Stage stage_ = Stage::Preparation;
    bool running_ = false;
    std::chrono::steady_clock::time_point start_;
};

// M_O as a surface (paper §2): its features, its PN triangles and the density Psi over it.
struct Reference {
    Features features;
    PnSurface pn;
    Density density;
};

Reference prepare_reference(const TriMesh& original, const RemeshOptions& options,
                            const std::vector<std::pair<int, int>>& marked_edges,
                            const std::vector<double>& density_weights, Progress& progress)
{
    Features features = detect_features(original, feature_options(options, original), marked_edges, &progress);
    PnSurface pn(original, features, {}, &progress);
    DensityOptions density_options;
    density_options.curvature_alpha = options.curvature_alpha;
    density_options.contrast = options.density_contrast;
    density_options.smoothing_iterations = options.density_smoothing_iterations;
    density_options.painted_density_ratio = options.painted_density_ratio;
    Density density(original, features, density_options, density_weights);
    progress.poll(Stage::Preparation);
    return {std::move(features), std::move(pn), std::move(density)};
}

// T = tau x the result's face count (paper §4.4)
std::size_t patch_lifetime(const RemeshOptions& options, std::int64_t target)
{
    return static_cast<std::size_t>(options.patch_lifetime_factor * 2.0 * static_cast<double>(target)) + 1;
}

FidelityThresholds fidelity_thresholds(const RemeshOptions& options)
{
    return FidelityThresholds::from_angles(options.smoothness_angle_rad, options.distance_angle_rad);
}

// M and its maps onto M_O (paper §3.2, §4), and the local operations on M. Two relocation lanes,
// each with its own surface map (patch pool and walk state), because we measure on two cores; a
// fixed number keeps results machine-independent (feline: area remeshing 0.75 -> 0.49 s, angle
// smoothing 0.59 -> 0.37 s).
struct Tracking {
    Tracking(const TriMesh& original, const Reference& reference, const RemeshOptions& options, std::int64_t target,
             Progress& progress)
        : map(original, reference.features, reference.pn, patch_lifetime(options, target), options.random_seed),
          lane_map(original, reference.features, reference.pn, patch_lifetime(options, target),
                   options.random_seed ^ 0x9e3779b97f4a7c15ull),
          work(original, reference.features, reference.pn, &progress),
          ops(work, map, fidelity_thresholds(options))
    {
    }

    // What the stages work on; lane 0 relocates with `map`, lane 1 with `lane_map`.
    StageContext context(const Density& density, const RemeshOptions& options, Progress& progress)
    {
        MoveOptions move;
        move.fidelity = fidelity_thresholds(options);
        StageContext ctx{work, map, density, ops, move, options, progress, {}, Stage::Preparation, {}, true};
        ctx.lane_maps.push_back(&lane_map);
        return ctx;
    }

    SurfaceMap map, lane_map;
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
    // Decimation alone would keep the input's long edges (triceratops: three times the target
    // length), so where the input has more vertices than the target those over 4/3 of it
    // (CGAL's threshold) are split first, and decimation takes the extra vertices away where
    // edges are short. Seeds 4-8: triceratops 13.5 -> 12.6 % irregular and 46.9 -> 48.6 deg
    // mean min angle, camel 7.4 -> 6.9 % and +0.6 deg, horse 7.0 -> 6.7 %, elephant 10.5 ->
    // 9.5 %; Hausdorff errors +0.3-0.75e-3 (still under the paper's and CGAL's). When refining,
    // the splits are the count's own, longest first; forcing them beyond the target made the
    // cow's dense, curved regions give up vertices (error 5.7 -> 7.2e-3).
    if (static_cast<std::int64_t>(ctx.work.live_vertex_count()) > target)
        split_long_edges(ctx, size, kLongEdgeRatio, stats);
    adjust_vertex_count(ctx, size, target, stats);
    ctx.work.mesh.garbage_collection();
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
            accumulate(stats, pass, round == 0);
            ctx.work.mesh.garbage_collection();
        }
        begin(Stage::AngleSmoothing, clock, ctx);
        angle_based_smoothing(ctx, ctx.options.angle_iterations, false, kRoundRepairAngleRad);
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

// The counts of the run's operations, moves, lifts and patches, both lanes together.
void count_work(const Tracking& tracking, const StageContext& ctx, RemeshStats& stats)
{
    stats.operations = tracking.ops.stats();
    stats.moves = ctx.moves;
    stats.tracking = tracking.map.stats();
    stats.tracking += tracking.lane_map.stats();
    stats.patches = tracking.map.pool_stats();
    stats.patches += tracking.lane_map.pool_stats();
}

}  // namespace

FeatureOptions feature_options(const RemeshOptions& options, const TriMesh& original)
{
    FeatureOptions f;
    f.feature_angle_rad = options.feature_angle_rad;
    f.boundary_corners = options.keep_boundaries;
    // the edge length of equilateral triangles covering the surface with the target's 2N faces
    double area = 0.0;
    for (auto face : original.faces()) area += original.calc_face_area(face);
    const double n = static_cast<double>(options.target_vertex_count > 0 ? options.target_vertex_count
                                                                         : static_cast<std::int64_t>(original.n_vertices()));
    if (n > 0.0) {
        const double edge = std::sqrt(2.0 * area / (std::sqrt(3.0) * n));
        f.min_isolated_crease_length = kMinIsolatedCreaseEdges * edge;
        f.min_cone_tip_spacing = kConeTipSpacingEdges * edge;
    }
    return f;
}

RemeshResult remesh(const TriMesh& original, const RemeshOptions& options,
                    const std::vector<std::pair<int, int>>& marked_edges, const std::vector<double>& density_weights,
                    Progress* progress_in)
{
    const auto start = std::chrono::steady_clock::now();
    validate(options);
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
    const Reference reference = prepare_reference(original, options, marked_edges, density_weights, progress);
    stats.feature_edges = reference.features.feature_edge_count;
    stats.corners = reference.features.corner_count;
    stats.curves = reference.features.curves.size();
    Tracking tracking(original, reference, options, target, progress);
    StageContext ctx = tracking.context(reference.density, options, progress);
    progress.checkpoint(Stage::Preparation, 1.0);

    begin(Stage::VertexCount, clock, ctx);
    reach_vertex_count(ctx, target, stats.vertex_count);
    begin(Stage::AreaRemeshing, clock, ctx);
    area_based_remeshing(ctx, options.area_steps, options.area_iterations_per_step, Stage::AreaRemeshing);
    regularize_and_smooth(ctx, target, stats.regularization, clock);
    begin(Stage::AngleSmoothing, clock, ctx);
    final_repair(ctx);

    begin(Stage::Output, clock, ctx);
    result.mesh = extract(tracking.work.mesh);
    stats.quality_after = measure_quality(result.mesh);
    count_work(tracking, ctx, stats);
    clock.stop();
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

}  // namespace esr
