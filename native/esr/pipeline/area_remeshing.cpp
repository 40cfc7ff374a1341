#include "esr/pipeline/area_remeshing.h"

#include <vector>

namespace esr {

void local_area_step(StageContext& ctx, const std::vector<TriMesh::VertexHandle>& vertices, int area_iterations)
{
    for (int i = 0; i < area_iterations; ++i) relocate_vertices(ctx, vertices, RelocationMode::Area, ctx.move);
    delaunay_flip_pass(ctx);
}

void area_based_remeshing(StageContext& ctx, int steps, int area_iterations, Stage stage)
{
    for (int s = 0; s < steps; ++s) {
        for (int i = 0; i < area_iterations; ++i) relocation_pass(ctx, RelocationMode::Area, ctx.move);
        delaunay_flip_pass(ctx);
        ctx.progress.checkpoint(stage, static_cast<double>(s + 1) / steps);
    }
}

}  // namespace esr
