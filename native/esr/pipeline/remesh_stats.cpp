#include "esr/pipeline/remesh_stats.h"

#include "esr/metrics/stats_report.h"

#include <utility>

namespace esr {

double& StageSeconds::of(Stage stage)
{
    switch (stage) {
    case Stage::Preparation: return preparation;
    case Stage::VertexCount: return vertex_count;
    case Stage::AreaRemeshing: return area_remeshing;
    case Stage::Regularization: return regularization;
    case Stage::AngleSmoothing: return angle_smoothing;
    case Stage::Output: return output;
    }
    return output;
}

Record remesh_stats_record(const RemeshStats& s)
{
    Record r = Record::object();
    r.set("quality_before", quality_record(s.quality_before));
    r.set("quality_after", quality_record(s.quality_after));
    r.set("target_vertex_count", s.target_vertex_count);
    r.set("seconds", s.seconds);
    r.set("stage_seconds", stats_record(s.stage_seconds));
    r.set("features", stats_record(s.features));
    r.set("vertex_count", stats_record(s.vertex_count));
    r.set("regularization", stats_record(s.regularization));
    r.set("operations", stats_record(s.operations));
    r.set("moves", stats_record(s.moves));
    Record tracking = stats_record(s.tracking);
    add_fields(tracking, s.patches);
    r.set("tracking", std::move(tracking));
    Record warnings = Record::list();
    for (const auto& w : s.warnings) warnings.push(w);
    r.set("warnings", std::move(warnings));
    return r;
}

}  // namespace esr
