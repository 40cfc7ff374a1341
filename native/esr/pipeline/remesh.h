// esr/pipeline/remesh.h: the whole method of paper §3: validate, detect features, build the PN surface and
// the density, then stage 1 (vertex count), stage 2 (area-based remeshing), stage 3
// (regularization), stage 4 (angle-based smoothing). Owns garbage collection between stages.
#pragma once

#include "esr/surface/features.h"
#include "esr/pipeline/local_ops.h"
#include "esr/metrics/metrics.h"
#include "esr/core/options.h"
#include "esr/core/progress.h"
#include "esr/core/record.h"
#include "esr/pipeline/regularization.h"
#include "esr/pipeline/relocation.h"
#include "esr/tracking/surface_map.h"
#include "esr/pipeline/vertex_count.h"

#include <utility>
#include <vector>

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

struct RemeshResult {
    TriMesh mesh;
    RemeshStats stats;
};

/// Remeshes `original` (a mesh from build_mesh or read_mesh). `marked_edges`: vertex pairs the
/// caller declares features (Blender's sharp edges). `density_weights`: empty or one weight in
/// [0, 1] per vertex (the painted vertex group). Throws InvalidInputError for bad options or
/// arguments, RemeshError when the method fails, Cancelled when `progress` asks to stop.
RemeshResult remesh(const TriMesh& original, const RemeshOptions& options,
                    const std::vector<std::pair<int, int>>& marked_edges = {},
                    const std::vector<double>& density_weights = {}, Progress* progress = nullptr);

/// Bytes of memory a run on `input_faces` faces to `target` vertices needs at its peak, by the
/// estimate check_memory() applies (esr-batch runs files side by side while their sum fits).
double memory_needed(std::size_t input_faces, std::int64_t target);

/// Throws InvalidInputError when a run cannot fit in `machine_bytes` of memory: about 1 kB per
/// input face (the 1.6-million-face feline peaked at 1.73 GB) and 2 kB per target vertex.
/// remesh() checks this against the machine's physical memory before it allocates anything large.
void check_memory(std::size_t input_faces, std::int64_t target, double machine_bytes);

/// The feature detection options remesh() derives from `options` (feature angle, boundary
/// corners) and from the target edge length on `original` (isolated creases too short to keep).
FeatureOptions feature_options(const RemeshOptions& options, const TriMesh& original);

/// The statistics as a report (quality before and after, per-stage counts and times).
Record remesh_stats_record(const RemeshStats& stats);

}  // namespace esr
