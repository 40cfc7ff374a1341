// esr/pipeline/redistribution.h: whether the input's vertices sit where the area stage can spread
// them. Relocation (paper §3.3) moves a smooth vertex only within the region of M bounded by
// feature curves that holds it, and a curve vertex only along its curve, so no number of area
// steps moves vertices from an over-sampled curve into an empty region: a cylinder whose caps
// are n-gons has all its vertices on the two rims, and its side none
// (docs/DESIGN.md#uneven-sampling).
#pragma once

#include "esr/pipeline/vertex_count.h"

#include <cstddef>
#include <vector>

namespace esr {

/// One region of M: the faces reached from one another across edges that are not features.
struct RegionSampling {
    std::size_t faces = 0;
    std::size_t free_vertices = 0;  // its smooth vertices: relocation keeps them in the region
    /// Smooth vertices the size field asks for here: (F* - B*) / 2, with F* the faces of the
    /// size field's area in the region and B* the size field's edges along its border (a
    /// disk's triangulation has F = 2 I + B - 2 faces for I inner and B border vertices).
    double wanted_free_vertices = 0.0;
};

/// The regions of M and how they are sampled against `size`.
std::vector<RegionSampling> region_sampling(const WorkMesh& work, const SizeField& size);

/// True when some region holds less than Tuning::undersampled_share of the free vertices `size`
/// asks for there (and asks for Tuning::undersampled_min_wanted or more): relocation cannot fill
/// it, so stage 1 must split long edges and decimate short ones even where the vertex count is
/// already reached. `size` is the size field for the mesh's current count, so that a uniformly
/// sampled input asks for what it has.
bool regions_undersampled(const WorkMesh& work, const SizeField& size, const Tuning& tuning);

/// Moves vertices from where the size field finds edges short to where it finds them long,
/// whatever the count: first collapse_short_edges (Tuning::short_edge_ratio), then
/// split_long_edges (Tuning::long_edge_ratio) with the repair flips around each split
/// (adjust_vertex_count reaches the target after it). Short edges go first: on an n-gon cap
/// the fan's spokes are split into one ring of vertices per halving, each as crowded at the
/// fan's apex as the n-gon's rim (a 1000-gon cylinder to 1,000 vertices: 88,849 splits the
/// other way round, and a face of 1e-9 deg left).
void redistribute(StageContext& ctx, const SizeField& size, VertexCountStats& stats);

}  // namespace esr
