// Everything a pipeline stage works on, built from one mesh, for stage-level unit tests.
#pragma once

#include "esr/surface/density.h"
#include "esr/surface/features.h"
#include "esr/pipeline/local_ops.h"
#include "esr/surface/pn_triangles.h"
#include "esr/pipeline/stage_context.h"
#include "esr/tracking/surface_map.h"
#include "esr/tracking/work_mesh.h"

#include <memory>

namespace esr::test {

struct Pipeline {
    TriMesh original;
    RemeshOptions options;
    Tuning tuning;
    Features features;
    std::unique_ptr<PnSurface> pn;
    std::unique_ptr<Density> density;
    std::unique_ptr<SurfaceMap> map;
    std::unique_ptr<WorkMesh> work;
    std::unique_ptr<LocalOps> ops;
    Progress progress;
    std::unique_ptr<StageContext> ctx;

    explicit Pipeline(TriMesh mesh, RemeshOptions o = {}) : original(std::move(mesh)), options(o)
    {
        FeatureOptions fo;
        fo.feature_angle_rad = options.feature_angle_rad;
        features = detect_features(original, fo);
        pn = std::make_unique<PnSurface>(original, features);
        density = std::make_unique<Density>(original, features, DensityOptions{});
        map = std::make_unique<SurfaceMap>(original, features, *pn, 2 * original.n_faces() + 1, 3);
        work = std::make_unique<WorkMesh>(original, features, *pn);
        const auto fidelity = FidelityThresholds::from_angles(options.smoothness_angle_rad, options.distance_angle_rad);
        ops = std::make_unique<LocalOps>(*work, *map, fidelity);
        MoveOptions move;
        move.fidelity = fidelity;
        ctx = std::make_unique<StageContext>(StageContext{*work, *map, *density, *ops, move, options, tuning, progress, {}, Stage::Preparation, {}, 2});
    }
};

}  // namespace esr::test
