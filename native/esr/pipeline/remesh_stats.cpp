#include "esr/pipeline/remesh_stats.h"

#include "esr/metrics/stats_report.h"

#include <string>
#include <utility>

namespace esr {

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
