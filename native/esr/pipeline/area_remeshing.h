// esr/pipeline/area_remeshing.h: stage 2 (paper §3.3), area equalization alternated with Delaunay
// flips: passes of area-based relocations (Eq. 3-4, with the density's ratios) in the star maps
// of §3.1, lifted back onto M_O (docs/DESIGN.md#area-remeshing).
#pragma once

#include "esr/pipeline/delaunay_flips.h"
#include "esr/pipeline/relocation_lanes.h"
#include "esr/pipeline/stage_context.h"

#include <vector>

namespace esr {

/// n_area area-based relocations of the given vertices only (the neighbourhood of a round of
/// splits or collapses in stage 1), then a flip pass.
void local_area_step(StageContext& ctx, const std::vector<TriMesh::VertexHandle>& vertices);

/// `steps` alternations (n_step) of n_area area passes and a flip pass, n_area being
/// RemeshOptions::area_iterations_per_step; reports progress as ctx.stage.
void area_based_remeshing(StageContext& ctx, int steps);

}  // namespace esr
