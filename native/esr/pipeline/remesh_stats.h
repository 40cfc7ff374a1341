// esr/pipeline/remesh_stats.h: what a run counted and timed, stage by stage, and its report as a
// Record (the CLI's --stats-json, the Python module's stats dict).
#pragma once

#include "esr/core/record.h"
#include "esr/metrics/metrics.h"
#include "esr/pipeline/local_ops.h"
#include "esr/pipeline/regularization.h"
#include "esr/pipeline/relocation.h"
#include "esr/pipeline/vertex_count.h"
#include "esr/tracking/surface_map.h"

#include <cstddef>
#include <cstdint>

namespace esr {

struct RemeshStats {
    MeshQuality quality_before, quality_after;
    std::int64_t target_vertex_count = 0;
    std::size_t feature_edges = 0, corners = 0, curves = 0;
    VertexCountStats vertex_count;
    RegularizationStats regularization;
    LocalOpStats operations;
    MoveStats moves;
    TrackingStats tracking;
    PatchPoolStats patches;
    double seconds = 0.0;
    double stage_seconds[6] = {0, 0, 0, 0, 0, 0};  // indexed by Stage
};

/// Adds a regularization round's counts to the stage's; the energy runs from the first round's
/// start to the last round's end.
void accumulate(RegularizationStats& total, const RegularizationStats& pass, bool first);

/// The statistics as a report (quality before and after, per-stage counts and times).
Record remesh_stats_record(const RemeshStats& stats);

}  // namespace esr
