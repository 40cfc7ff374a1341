// esr/pipeline/stage_context.h: what every pipeline stage works on, bundled so stage functions take one
// argument besides their own parameters.
#pragma once

#include "esr/surface/density.h"
#include "esr/pipeline/local_ops.h"
#include "esr/core/options.h"
#include "esr/core/progress.h"
#include "esr/core/tuning.h"
#include "esr/pipeline/relocation.h"
#include "esr/tracking/surface_map.h"
#include "esr/tracking/work_mesh.h"

#include <cstddef>
#include <vector>

namespace esr {

struct StageContext {
    WorkMesh& work;
    SurfaceMap& map;
    const Density& density;
    LocalOps& ops;
    MoveOptions move;
    const RemeshOptions& options;
    const Tuning& tuning;
    Progress& progress;
    MoveStats moves;  // every relocation of every stage
    Stage stage = Stage::Preparation;  // the stage running, for cancellation polls
    // Surface maps of relocation slabs 1, 2, ... (slab 0 uses `map`): whole-mesh relocation
    // passes cut M into at most one slab per map and move the slabs in parallel.
    std::vector<SurfaceMap*> lane_maps;
    std::size_t threads = 1;  // threads the passes may use (1: the slabs one after the other; same result)
};

}  // namespace esr
