#include "esr/pipeline/redistribution.h"

#include <cmath>

namespace esr {

namespace {

// A region is under-sampled when it holds less than this share of the free vertices the size
// field asks for there. At their own count, the paper models' regions that ask for
// kMinWantedFreeVertices or more hold at least 0.69 of it (elephant-with-holes; blobby_3cc
// 0.77, fandisk 0.86, the others 0.98-1.0); the n-gon-capped cylinders hold 0 in all three,
// as do the flat faces of the CAD models anchor and rotor.
constexpr double kUndersampledShare = 0.5;
// Regions asking for fewer free vertices than this are not judged: a CAD facet a few target
// edges wide is well meshed by its border alone.
constexpr double kMinWantedFreeVertices = 4.0;
// redistribute collapses edges shorter than this x the size field's length: merging two such
// edges of a curve leaves one shorter than the size field asks for, so the collapses never make
// the long edges the splits are for. 0.8 (CGAL's threshold) measured the same on the cylinders
// (seeds 1-8, within the seeds' spread).
constexpr double kShortEdgeRatio = 0.5;

}  // namespace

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

bool regions_undersampled(const WorkMesh& work, const SizeField& size)
{
    for (const RegionSampling& r : region_sampling(work, size))
        if (r.wanted_free_vertices >= kMinWantedFreeVertices &&
            static_cast<double>(r.free_vertices) < kUndersampledShare * r.wanted_free_vertices)
            return true;
    return false;
}

void redistribute(StageContext& ctx, const SizeField& size, double long_ratio, VertexCountStats& stats)
{
    stats.redistributed = true;
    collapse_short_edges(ctx, size, kShortEdgeRatio, stats);
    split_long_edges(ctx, size, long_ratio, stats, true);
}

}  // namespace esr
