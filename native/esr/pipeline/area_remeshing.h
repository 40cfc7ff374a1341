// esr/pipeline/area_remeshing.h: stage 2 (paper §3.3, ALGORITHM.md §12), area equalization alternated
// with Delaunay flips: passes of area-based relocations in the star maps of §3.1, lifted back
// onto M_O.
#pragma once

#include "esr/pipeline/delaunay_flips.h"
#include "esr/pipeline/relocation_lanes.h"
#include "esr/pipeline/stage_context.h"

#include <vector>

namespace esr {

/// Area-based relocation of the given vertices only (the neighbourhood of a round of splits or
/// collapses in stage 1), then a flip pass.
void local_area_step(StageContext& ctx, const std::vector<TriMesh::VertexHandle>& vertices, int area_iterations);

/// n_step alternations of n_area area passes and a flip pass.
void area_based_remeshing(StageContext& ctx, int steps, int area_iterations, Stage stage);

}  // namespace esr
