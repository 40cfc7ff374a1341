// esr/metrics/stats_report.h: the quality report of one mesh, or of a mesh against an original, as a
// Record. `esr-remesh --stats` prints it as JSON and the Python `mesh_stats` returns it as a dict.
#pragma once

#include "esr/io/mesh_io.h"
#include "esr/metrics/metrics.h"
#include "esr/core/record.h"

namespace esr {

Record quality_record(const MeshQuality& quality);
Record distance_record(const SurfaceDistance& distance);
Record input_record(const InputReport& report);

/// One mesh: its quality fields plus "input" (what the door did). With `other`: an object with
/// "original", "other" and "distance" (other against original, relative to the original's
/// bounding-box diagonal).
Record stats_report(const InputMesh& original, const InputMesh* other = nullptr,
                    const DistanceOptions& distance_options = {});

}  // namespace esr
