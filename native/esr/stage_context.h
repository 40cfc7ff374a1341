// esr/stage_context.h: what every pipeline stage works on, bundled so stage functions take one
// argument besides their own parameters.
#pragma once

#include "esr/density.h"
#include "esr/local_ops.h"
#include "esr/options.h"
#include "esr/progress.h"
#include "esr/relocation.h"
#include "esr/surface_map.h"
#include "esr/work_mesh.h"

namespace esr {

struct StageContext {
    WorkMesh& work;
    SurfaceMap& map;
    const Density& density;
    LocalOps& ops;
    MoveOptions move;
    const RemeshOptions& options;
    Progress& progress;
    MoveStats moves;  // every relocation of every stage
    Stage stage = Stage::Preparation;  // the stage running, for cancellation polls
};

}  // namespace esr
