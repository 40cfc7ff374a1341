// esr/pipeline/remesh.h: the whole method of paper §3: validate, detect features, build the PN surface and
// the density, then stage 1 (vertex count), stage 2 (area-based remeshing), stage 3
// (regularization), stage 4 (angle-based smoothing) and the final repair. Owns garbage
// collection between stages.
#pragma once

#include "esr/core/mesh.h"
#include "esr/core/options.h"
#include "esr/core/progress.h"
#include "esr/core/tuning.h"
#include "esr/pipeline/remesh_stats.h"
#include "esr/pipeline/result_map.h"
#include "esr/surface/features.h"

#include <utility>
#include <vector>

namespace esr {

struct RemeshResult {
    TriMesh mesh;
    RemeshStats stats;
    /// Where each vertex, face corner and face of `mesh` lies on `original` (result_map.h):
    /// original faces (for a mesh from build_mesh, the rows of its soup) and barycentrics in
    /// their corner order (the row's). Computed after the statistics, which do not count it.
    ResultMap map;
};

/// Remeshes `original` (a mesh from build_mesh or read_mesh). `marked_edges`: vertex pairs the
/// caller declares features (Blender's sharp edges). `density_weights`: empty or one weight in
/// [0, 1] per vertex (the painted vertex group). Throws InvalidInputError for bad options or
/// arguments, RemeshError when the method fails, Cancelled when `progress` asks to stop.
/// `tuning`: the method's tuning values (core/tuning.h), the measured defaults unless a
/// benchmark asks for others. `constraint_edges`: vertex pairs, each an edge of `original`,
/// that the result keeps as curves (UV seams, material borders): it has edges along them and
/// no face across one; they change no normal, no PN patch, no fidelity test
/// (docs/DESIGN.md#constraint-curves).
RemeshResult remesh(const TriMesh& original, const RemeshOptions& options,
                    const std::vector<std::pair<int, int>>& marked_edges = {},
                    const std::vector<double>& density_weights = {}, Progress* progress = nullptr,
                    const Tuning& tuning = {}, const std::vector<std::pair<int, int>>& constraint_edges = {});

/// The feature detection options remesh() derives from `options` (feature angle, boundary
/// corners), `tuning` and the target edge length on `original` (isolated creases too short to
/// keep, cone tips too close to another corner).
FeatureOptions feature_options(const RemeshOptions& options, const TriMesh& original, const Tuning& tuning = {});

}  // namespace esr
