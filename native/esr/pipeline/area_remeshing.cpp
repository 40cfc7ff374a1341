#include "esr/pipeline/area_remeshing.h"

#include <vector>

namespace esr {

void local_area_step(StageContext& ctx, const std::vector<TriMesh::VertexHandle>& vertices)
{
    for (int i = 0; i < ctx.options.area_iterations_per_step; ++i) relocate_vertices(ctx, vertices, RelocationMode::Area, ctx.move);
    delaunay_flip_pass(ctx);
}

void area_based_remeshing(StageContext& ctx, int steps)
{
    for (int s = 0; s < steps; ++s) {
        for (int i = 0; i < ctx.options.area_iterations_per_step; ++i)
            relocation_pass(ctx, RelocationMode::Area, ctx.move);
        delaunay_flip_pass(ctx);
        ctx.progress.checkpoint(ctx.stage, static_cast<double>(s + 1) / steps);
    }
}

}  // namespace esr
