#include "esr/pipeline/remesh.h"

#include "esr/pipeline/area_remeshing.h"
#include "esr/pipeline/count_tolerance.h"
#include "esr/pipeline/redistribution.h"
#include "esr/surface/density.h"
#include "esr/core/errors.h"
#include "esr/surface/features.h"
#include "esr/surface/pn_triangles.h"
#include "esr/metrics/stats_report.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace esr {

namespace {

// Triangles with a smallest angle below this are repaired at the end.
constexpr double kSliverAngleRad = 10.0 * M_PI / 180.0;
// Stage-4 Delaunay passes flip an edge that raises R only to repair a face with a smaller angle.
// In the smoothing rounds 10 deg: at 15 they undid much of the regularization (triceratops R
// 330 -> 458 over the last round; 3 seeds each: triceratops 14.4 -> 13.2 % irregular, helmet
// 7.7 -> 7.5, cow and horse within 0.1). In the last passes 13.5 deg: fandisk's min angle is
// 13.2 deg with 10 or 12 there and 18.0 with 13.5 or more, while triceratops (3 seeds) has 13.2 %
// irregular with 10, 13.6 with 12, 13.9 with 13.5, 14.2 with 14 and 14.4 with 15. Without
// slivers to remove, one Delaunay pass does it (flips, no moves).
constexpr double kRoundRepairAngleRad = 10.0 * M_PI / 180.0;
constexpr double kFinalRepairAngleRad = 13.5 * M_PI / 180.0;
// Faces below this smallest angle have their vertices moved for it at the very end.
constexpr double kImproveAngleRad = 20.0 * M_PI / 180.0;
// Passes that move each vertex to the best of a few points by its star's sum of smallest angles
// (best_angle_target), before the sliver moves. Two, over seeds 1-3: mean min angle +0.6 deg on
// cow, helmet, triceratops, horse, fandisk and feline (one pass +0.4), irregular share unchanged,
// Hausdorff within the seeds' spread (cow over seeds 1-8: 5.65 -> 5.70e-3), 5-6 % more time.
// Three since session 6, over seeds 1-8: +0.15-0.23 deg more on those six, helmet and blobby_3cc
// (helmet 51.6 -> 51.8, blobby 51.5 -> 51.7, both now above CGAL's 51.7 / 51.6), errors within
// 0.07e-3 but blobby's 5.0 -> 5.4e-3, about 2.5 % more time. Five since session 7 (the flip
// search had cost 0.1-0.3 deg): seeds 1-8, cow 49.74 -> 49.84 (four) -> 49.90 (CGAL 49.8),
// helmet 52.23 -> 52.40, horse 53.29 -> 53.46, feline (four) 51.38 -> 51.47; errors unchanged.
constexpr int kBestAnglePasses = 5;
// In those passes a move may lower its star's smallest angle while it stays at or above this.
// Strictly monotone passes refused most of their moves: over seeds 1-6 this raised the mean min
// angle by 0.4-0.5 deg (cow 49.8 -> 50.2, helmet 51.6 -> 52.0, triceratops 49.0 -> 49.5, horse
// 52.3 -> 52.8, feline 50.9 -> 51.3) with the same Hausdorff errors (within 0.1e-3) and
// irregular share; seeds 1-3 on fandisk, camel, elephant, mushroom and blobby +0.25-0.5 deg
// (fandisk's error +0.2e-3 there, at CGAL's). Curve vertices keep the strict rule (try_move).
// No floor at all gave
// +0.6-0.8 deg but min angles 0.4-1.8 deg lower and blobby's error 7.6e-3 on seed 2; 30 deg the
// same error; 45 and 50 deg +0.3 and +0.15 deg.
constexpr double kBestAngleFloorRad = 40.0 * M_PI / 180.0;
// The sliver moves' second call lets each face of a star that already fails the fidelity test
// end up to this fraction worse than the star's worst (MoveOptions::no_worse_tolerance), its gap
// to M_O still bounded. The helmet's worst faces were caps at input vertices of sharp rounded
// rims (one-ring normals 90-150 deg apart) whose every move made one face a little worse (1.918
// -> 1.938 at a step of 1 % of the star). Seeds 1-8, min angle: helmet 11.8 -> 16.6 deg (paper
// 14.8; seeds 9-16 13.7), cow 11.9 -> 12.8, triceratops 6.1 -> 7.5, horse 9.4 -> 11.6, feline
// 9.3 -> 10.7; Hausdorff errors and the irregular share unchanged (within 0.05e-3 and 0.05
// points). 0.15 gave 16.5 deg on the helmet, 0.6 and 1.0 no more than 0.3. In one phase with
// the tolerance from the start the greedy moves blocked each other (cow seed 1: 14.2 -> 12.3).
constexpr double kSliverWorseningTolerance = 0.3;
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

// Bytes of memory one output vertex needs, measured generously (mesh, properties, queues).
constexpr double kBytesPerVertex = 2048.0;
// Bytes one input face needs: M_O, its PN patches (408 bytes), features, the work mesh's copy
// and both lanes' patch lists. The 1.6-million-face feline remeshed to 50,000 vertices peaked
// at 1.73 GB, its file and soup included: about 1,000 bytes a face.
constexpr double kBytesPerInputFace = 1000.0;

double physical_memory()
{
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 8e9;
}

std::string gigabytes(double bytes)
{
    std::ostringstream s;
    s << std::fixed << std::setprecision(1) << bytes / 1e9 << " GB";
    return s.str();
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

// Adds a regularization pass's counts to the stage's; the energy runs from the first pass's
// start to the last pass's end.
void accumulate(RegularizationStats& total, const RegularizationStats& pass, bool first)
{
    total.easy_flips += pass.easy_flips;
    total.long_splits += pass.long_splits;
    total.short_collapses += pass.short_collapses;
    total.drift_walks += pass.drift_walks;
    total.drift_flips += pass.drift_flips;
    total.drift_failures += pass.drift_failures;
    total.isolated_moves += pass.isolated_moves;
    total.searched_flips += pass.searched_flips;
    total.corner_collapses += pass.corner_collapses;
    total.refused += pass.refused;
    total.pops += pass.pops;
    if (first) total.energy_before = pass.energy_before;
    total.energy_after = pass.energy_after;
    total.stopped_by_budget = total.stopped_by_budget || pass.stopped_by_budget;
    total.stopped_by_vertex_drift = total.stopped_by_vertex_drift || pass.stopped_by_vertex_drift;
}

class StageTimer {
public:
    StageTimer(Progress& progress, double* seconds, Stage stage) : seconds_(seconds), stage_(stage)
    {
        progress.stage_begin(stage);
    }
    ~StageTimer() { seconds_[static_cast<int>(stage_)] += elapsed(); }
    double elapsed() const
    {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }

private:
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    double* seconds_;
    Stage stage_;
};

}  // namespace

void check_memory(std::size_t input_faces, std::int64_t target, double machine_bytes)
{
    const double for_target = static_cast<double>(target) * kBytesPerVertex;
    if (for_target > machine_bytes || target >= (std::int64_t(1) << 30))
        throw InvalidInputError("target_vertex_count = " + std::to_string(target) +
                                " is more than this machine can hold (about " +
                                std::to_string(static_cast<long long>(machine_bytes / kBytesPerVertex)) + " vertices)");
    // A run past physical memory would swap for hours or be killed, and Blender with it.
    const double needed = static_cast<double>(input_faces) * kBytesPerInputFace + for_target;
    if (needed > machine_bytes)
        throw InvalidInputError("remeshing " + std::to_string(input_faces) + " faces needs about " + gigabytes(needed) +
                                ", more than this machine's " + gigabytes(machine_bytes) +
                                " of memory: reduce the input first (e.g. Blender's Decimate modifier)");
}

FeatureOptions feature_options(const RemeshOptions& options, const TriMesh& original)
{
    FeatureOptions f;
    f.feature_angle_rad = options.feature_angle_rad;
    f.corner_angle_rad = options.corner_angle_rad;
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
    const std::int64_t target =
        options.target_vertex_count > 0 ? options.target_vertex_count : static_cast<std::int64_t>(original.n_vertices());
    check_memory(original.n_faces(), target, physical_memory());
    stats.target_vertex_count = target;

    // preparation: features, PN surface, density, tracking
    std::optional<StageTimer> timer;
    timer.emplace(progress, stats.stage_seconds, Stage::Preparation);
    stats.quality_before = measure_quality(original, &progress);
    progress.poll(Stage::Preparation);
    const Features features = detect_features(original, feature_options(options, original), marked_edges, &progress);
    stats.feature_edges = features.feature_edge_count;
    stats.corners = features.corner_count;
    stats.curves = features.curves.size();
    check_target_reachable(original, features, target);
    const PnSurface pn(original, features, {}, &progress);
    DensityOptions density_options;
    density_options.curvature_alpha = options.curvature_alpha;
    density_options.contrast = options.density_contrast;
    density_options.smoothing_iterations = options.density_smoothing_iterations;
    density_options.painted_density_ratio = options.painted_density_ratio;
    const Density density(original, features, density_options, density_weights);
    progress.poll(Stage::Preparation);
    // T = tau x the result's face count (paper §4.4)
    const auto lifetime = static_cast<std::size_t>(options.patch_lifetime_factor * 2.0 * static_cast<double>(target)) + 1;
    SurfaceMap map(original, features, pn, lifetime, options.random_seed);
    progress.poll(Stage::Preparation);
    WorkMesh work(original, features, pn, &progress);
    const FidelityThresholds fidelity =
        FidelityThresholds::from_angles(options.smoothness_angle_rad, options.distance_angle_rad);
    LocalOps ops(work, map, fidelity);
    MoveOptions move;
    move.fidelity = fidelity;
    StageContext ctx{work, map, density, ops, move, options, progress, {}, Stage::Preparation, {}, true};
    // A second relocation lane with its own patch pool and walk state (relocation_pass). Two
    // lanes because we measure on two cores; a fixed number keeps results machine-independent.
    // Feline: area remeshing 0.75 -> 0.49 s, angle smoothing 0.59 -> 0.37 s.
    SurfaceMap lane_map(original, features, pn, lifetime, options.random_seed ^ 0x9e3779b97f4a7c15ull);
    ctx.lane_maps.push_back(&lane_map);
    progress.checkpoint(Stage::Preparation, 1.0);
    timer.reset();

    // stage 1: refine what violates the fidelity criteria, then reach the vertex count
    timer.emplace(progress, stats.stage_seconds, Stage::VertexCount);
    ctx.stage = Stage::VertexCount;
    refine_violating_regions(ctx, stats.vertex_count);
    const SizeField size(original, density, target);
    // Decimation alone would keep the input's long edges (triceratops: three times the target
    // length), so where the input has more vertices than the target those over 4/3 of it
    // (CGAL's threshold) are split first, and decimation takes the extra vertices away where
    // edges are short. Seeds 4-8: triceratops 13.5 -> 12.6 % irregular and 46.9 -> 48.6 deg
    // mean min angle, camel 7.4 -> 6.9 % and +0.6 deg, horse 7.0 -> 6.7 %, elephant 10.5 ->
    // 9.5 %; Hausdorff errors +0.3-0.75e-3 (still under the paper's and CGAL's). When refining,
    // the splits are the count's own, longest first; forcing them beyond the target made the
    // cow's dense, curved regions give up vertices (error 5.7 -> 7.2e-3). Where a region between
    // creases holds far fewer free vertices than the size field asks for (a cylinder with n-gon
    // caps has them all on its rims), no area step can fill it, so the input is redistributed
    // whatever its count (redistribute; docs/DESIGN.md, "The vertex count on unevenly sampled
    // input"). The paper models, evenly sampled for this test, run as before.
    const auto live = static_cast<std::int64_t>(work.live_vertex_count());
    if (regions_undersampled(work, SizeField(original, density, live)))
        redistribute(ctx, size, kLongEdgeRatio, stats.vertex_count);
    else if (live > target)
        split_long_edges(ctx, size, kLongEdgeRatio, stats.vertex_count);
    adjust_vertex_count(ctx, size, target, stats.vertex_count);
    work.mesh.garbage_collection();
    timer.reset();

    // stage 2: area-based remeshing
    timer.emplace(progress, stats.stage_seconds, Stage::AreaRemeshing);
    ctx.stage = Stage::AreaRemeshing;
    area_based_remeshing(ctx, options.area_steps, options.area_iterations_per_step, Stage::AreaRemeshing);
    timer.reset();

    // stages 3 and 4: connectivity regularization, then angle-based smoothing. A second round
    // finds the easy and drifting edges the smoothing uncovered (measured on the paper's models:
    // 0.5-1.8 points fewer irregular vertices for about 30 % more time).
    for (int round = 0; round < options.regularization_rounds; ++round) {
        if (options.regularize) {
            timer.emplace(progress, stats.stage_seconds, Stage::Regularization);
            ctx.stage = Stage::Regularization;
            RegularizationStats pass;
            regularize_connectivity(ctx, target, pass);
            accumulate(stats.regularization, pass, round == 0);
            work.mesh.garbage_collection();
            timer.reset();
        }
        timer.emplace(progress, stats.stage_seconds, Stage::AngleSmoothing);
        ctx.stage = Stage::AngleSmoothing;
        angle_based_smoothing(ctx, options.angle_iterations, false, kRoundRepairAngleRad);
        timer.reset();
        if (!options.regularize) break;  // more smoothing rounds would change nothing new
    }
    // last, the slivers that smoothing and flips left (a little: cow min angle 1.5 -> 1.9 deg)
    timer.emplace(progress, stats.stage_seconds, Stage::AngleSmoothing);
    // valence-3 vertices that fidelity kept through regularization (3 seeds: feline min angle
    // 5.2 -> 5.9 deg, the rest unchanged)
    const std::size_t threes = remove_valence_three(ctx);
    const std::size_t slivers = remove_slivers(ctx, kSliverAngleRad);
    // the repairs collapse: if they took the count out of tolerance, it is brought back
    const std::size_t restored = restore_vertex_count(ctx, size, target, stats.vertex_count);
    if (slivers + threes + restored > 0) {
        work.mesh.garbage_collection();
        angle_based_smoothing(ctx, 2, true, kFinalRepairAngleRad);
    } else {
        delaunay_flip_pass(ctx, true, kFinalRepairAngleRad);
    }
    // then every vertex to the best of a few nearby points by its star's angles (kBestAnglePasses)
    MoveOptions monotone = ctx.move;
    monotone.keep_min_angle = true;  // the star's smallest angle never falls below 40 deg
    monotone.min_angle_floor_rad = kBestAngleFloorRad;
    for (int i = 0; i < kBestAnglePasses; ++i) relocation_pass(ctx, RelocationMode::BestAngle, monotone);
    // and last the vertices of the faces still under 20 deg move where their smallest angle grows
    // (3 seeds: fandisk min angle 14.8 -> 19.8 deg, horse 9.0 -> 10.8, feline 4.1 -> 5.2,
    // blobby 14.1 -> 20.2; irregular share and Hausdorff error unchanged)
    // (kSliverWorseningTolerance: first strict, then loosened)
    for (double tolerance : {0.0, kSliverWorseningTolerance})
        if (improve_slivers(ctx, kImproveAngleRad, 3, tolerance) > 0) delaunay_flip_pass(ctx, true, kFinalRepairAngleRad);
    timer.reset();

    timer.emplace(progress, stats.stage_seconds, Stage::Output);
    result.mesh = extract(work.mesh);
    stats.quality_after = measure_quality(result.mesh);
    stats.operations = ops.stats();
    stats.moves = ctx.moves;
    stats.tracking = map.stats();
    stats.tracking += lane_map.stats();
    stats.patches = map.pool_stats();
    stats.patches += lane_map.pool_stats();
    timer.reset();
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

Record remesh_stats_record(const RemeshStats& s)
{
    auto counts = [](const OpCounts& c) {
        Record r = Record::object();
        r.set("applied", c.applied);
        r.set("refused_topology", c.topology);
        r.set("refused_feature", c.feature);
        r.set("refused_geometry", c.geometry);
        r.set("refused_no_gain", c.no_gain);
        r.set("refused_patch", c.patch_failed);
        r.set("refused_fidelity", c.inadmissible);
        return r;
    };
    Record r = Record::object();
    r.set("quality_before", quality_record(s.quality_before));
    r.set("quality_after", quality_record(s.quality_after));
    r.set("target_vertex_count", s.target_vertex_count);
    r.set("seconds", s.seconds);
    Record stages = Record::object();
    for (int i = 0; i < 6; ++i) stages.set(to_string(static_cast<Stage>(i)), s.stage_seconds[i]);
    r.set("stage_seconds", std::move(stages));
    Record features = Record::object();
    features.set("feature_edges", s.feature_edges);
    features.set("corners", s.corners);
    features.set("curves", s.curves);
    r.set("features", std::move(features));
    Record vc = Record::object();
    vc.set("rounds", s.vertex_count.rounds);
    vc.set("splits", s.vertex_count.splits);
    vc.set("collapses", s.vertex_count.collapses);
    vc.set("refinement_splits", s.vertex_count.refinement_splits);
    vc.set("long_splits", s.vertex_count.long_splits);
    vc.set("inadmissible_faces_before", s.vertex_count.inadmissible_faces_before);
    vc.set("inadmissible_faces_after", s.vertex_count.inadmissible_faces_after);
    vc.set("reached", s.vertex_count.reached);
    vc.set("redistributed", s.vertex_count.redistributed);
    vc.set("restore_splits", s.vertex_count.restore_splits);
    vc.set("restore_collapses", s.vertex_count.restore_collapses);
    r.set("vertex_count", std::move(vc));
    Record rg = Record::object();
    rg.set("easy_flips", s.regularization.easy_flips);
    rg.set("long_splits", s.regularization.long_splits);
    rg.set("short_collapses", s.regularization.short_collapses);
    rg.set("drift_walks", s.regularization.drift_walks);
    rg.set("drift_flips", s.regularization.drift_flips);
    rg.set("drift_failures", s.regularization.drift_failures);
    rg.set("isolated_moves", s.regularization.isolated_moves);
    rg.set("searched_flips", s.regularization.searched_flips);
    rg.set("corner_collapses", s.regularization.corner_collapses);
    rg.set("refused", s.regularization.refused);
    rg.set("energy_before", s.regularization.energy_before);
    rg.set("energy_after", s.regularization.energy_after);
    rg.set("stopped_by_budget", s.regularization.stopped_by_budget);
    rg.set("stopped_by_vertex_drift", s.regularization.stopped_by_vertex_drift);
    r.set("regularization", std::move(rg));
    Record ops = Record::object();
    ops.set("flips", counts(s.operations.flips));
    ops.set("splits", counts(s.operations.splits));
    ops.set("collapses", counts(s.operations.collapses));
    r.set("operations", std::move(ops));
    Record mv = Record::object();
    mv.set("moved", s.moves.moved);
    mv.set("refused_outside_kernel", s.moves.outside_kernel);
    mv.set("refused_patch", s.moves.patch_failed);
    mv.set("refused_fold_over", s.moves.fold_over);
    mv.set("refused_fidelity", s.moves.inadmissible);
    mv.set("refused_min_angle", s.moves.no_gain);
    r.set("moves", std::move(mv));
    Record tr = Record::object();
    tr.set("lifts", s.tracking.lifts);
    tr.set("same_face_lifts", s.tracking.same_face_lifts);
    tr.set("patch_lifts", s.tracking.patch_lifts);
    tr.set("walk_faces_visited", s.tracking.walk_faces_visited);
    tr.set("patch_failures", s.tracking.patch_failures);
    tr.set("patches_built", s.patches.built);
    tr.set("patch_hits", s.patches.hits);
    tr.set("patches_peak", s.patches.peak_alive);
    tr.set("patch_peak_bytes", s.patches.peak_bytes);
    r.set("tracking", std::move(tr));
    return r;
}

}  // namespace esr
