#include "esr/pipeline/redistribution.h"

#include <algorithm>
#include <cmath>

namespace esr {

std::vector<RegionSampling> region_sampling(const WorkMesh& work, const SizeField& size)
{
    const TriMesh& m = work.mesh;
    std::vector<RegionSampling> regions;
    std::vector<int> region_of(m.n_faces(), -1);
    std::vector<char> counted(m.n_vertices(), 0);
    std::vector<TriMesh::FaceHandle> stack;
    for (auto seed : m.faces()) {
        if (region_of[seed.idx()] >= 0) continue;
        const int id = static_cast<int>(regions.size());
        RegionSampling r;
        double wanted_faces = 0.0, wanted_border = 0.0;
        region_of[seed.idx()] = id;
        stack.assign(1, seed);
        // each face is pushed once (marked when pushed), so this ends after the region's faces
        while (!stack.empty()) {
            const auto f = stack.back();
            stack.pop_back();
            ++r.faces;
            double target_sqr_length = 0.0;
            for (auto h : m.fh_range(f)) {
                const auto e = m.edge_handle(h);
                const double target = size.target_length(work, e);
                target_sqr_length += target * target / 3.0;
                const auto v = m.to_vertex_handle(h);
                if (!counted[v.idx()] && work.type(v) == VertexType::Smooth) {
                    counted[v.idx()] = 1;
                    ++r.free_vertices;
                }
                if (work.is_feature(e) || m.is_boundary(e)) {
                    wanted_border += std::sqrt(m.calc_edge_sqr_length(e)) / target;
                    continue;
                }
                const auto g = m.opposite_face_handle(h);
                if (region_of[g.idx()] < 0) {
                    region_of[g.idx()] = id;
                    stack.push_back(g);
                }
            }
            // the size field's triangle here is equilateral with the mean square target length
            wanted_faces += m.calc_face_area(f) / (std::sqrt(3.0) / 4.0 * target_sqr_length);
        }
        r.wanted_free_vertices = std::max(0.0, 0.5 * (wanted_faces - wanted_border));
        regions.push_back(r);
    }
    return regions;
}

bool regions_undersampled(const WorkMesh& work, const SizeField& size, const Tuning& tuning)
{
    for (const RegionSampling& r : region_sampling(work, size))
        if (r.wanted_free_vertices >= tuning.undersampled_min_wanted &&
            static_cast<double>(r.free_vertices) < tuning.undersampled_share * r.wanted_free_vertices)
            return true;
    return false;
}

void redistribute(StageContext& ctx, const SizeField& size, VertexCountStats& stats)
{
    stats.redistributed = true;
    collapse_short_edges(ctx, size, ctx.tuning.short_edge_ratio, stats);
    split_long_edges(ctx, size, ctx.tuning.long_edge_ratio, stats, AfterSplit::RepairNeedles);
}

}  // namespace esr
