// esr/pipeline/remesh_stats.h: what a run counted and timed, stage by stage, and its report as a
// Record (the CLI's --stats-json, the Python module's stats dict). Every counter reaches the
// report through its struct's for_each_field (core/stats_fields.h).
#pragma once

#include "esr/core/progress.h"
#include "esr/core/record.h"
#include "esr/core/stats_fields.h"
#include "esr/metrics/metrics.h"
#include "esr/pipeline/local_ops.h"
#include "esr/pipeline/regularization.h"
#include "esr/pipeline/relocation.h"
#include "esr/pipeline/vertex_count.h"
#include "esr/tracking/surface_map.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace esr {

/// The features detect_features kept on M_O (paper §2).
struct FeatureCounts {
    std::size_t feature_edges = 0, corners = 0, curves = 0;

    template <class Visit>
    static void for_each_field(Visit&& visit)
    {
        visit("feature_edges", &FeatureCounts::feature_edges);
        visit("corners", &FeatureCounts::corners);
        visit("curves", &FeatureCounts::curves);
    }
};

/// Seconds spent in each stage, named as the progress reports them.
struct StageSeconds {
    double preparation = 0.0, vertex_count = 0.0, area_remeshing = 0.0, regularization = 0.0,
           angle_smoothing = 0.0, output = 0.0;

    double& of(Stage stage);

    template <class Visit>
    static void for_each_field(Visit&& visit)
    {
        using S = StageSeconds;
        visit(to_string(Stage::Preparation), &S::preparation);
        visit(to_string(Stage::VertexCount), &S::vertex_count);
        visit(to_string(Stage::AreaRemeshing), &S::area_remeshing);
        visit(to_string(Stage::Regularization), &S::regularization);
        visit(to_string(Stage::AngleSmoothing), &S::angle_smoothing);
        visit(to_string(Stage::Output), &S::output);
    }
};

struct RemeshStats {
    MeshQuality quality_before, quality_after;
    std::int64_t target_vertex_count = 0;
    FeatureCounts features;
    VertexCountStats vertex_count;
    RegularizationStats regularization;  // all rounds
    LocalOpStats operations;
    MoveStats moves;
    TrackingStats tracking;  // all slabs
    PatchPoolStats patches;  // all slabs
    double seconds = 0.0;
    StageSeconds stage_seconds;
    /// What the caller must be told about a result that is returned (one sentence each): the
    /// CLI prints them on stderr, the add-on reports them as warnings.
    std::vector<std::string> warnings;
};

/// The statistics as a report: quality before and after, the target, the times, then one object
/// per stats struct ("tracking" holds the lifts and the patch pools' counts).
Record remesh_stats_record(const RemeshStats& stats);

}  // namespace esr
