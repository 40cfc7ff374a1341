#include "esr/pipeline/result_map.h"

#include <cstddef>
#include <optional>

namespace esr {

namespace {

// A barycentric weight at most this small puts the point on the face's opposite edge: curve
// and corner vertices of M sit there exactly (zeros), lifted points may miss by rounding.
constexpr double kOnEdge = 1e-12;

// A point of M_O as seen from one original face that holds it.
struct Placement {
    int face;
    Bary bary;
};

// The barycentrics in face f of the point with weight wa at original vertex a and wb at b.
Bary bary_at(const TriMesh& o, TriMesh::FaceHandle f, TriMesh::VertexHandle a, double wa, TriMesh::VertexHandle b,
             double wb)
{
    Bary out{0.0, 0.0, 0.0};
    const auto c = face_corners(o, f);
    for (int i = 0; i < 3; ++i) {
        const auto v = o.to_vertex_handle(c[i]);
        if (v == a) out[i] = wa;
        else if (v == b) out[i] = wb;
    }
    return out;
}

// Every original face whose closure holds p, with p's barycentrics there: p's own face first,
// then the face across its edge when p lies on one, or the faces around its vertex when p is
// one. A point inside a face has only that face.
void placements(const TriMesh& o, const SurfacePoint& p, std::vector<Placement>& out)
{
    out.clear();
    const Bary b = clamp_bary(p.bary);
    out.push_back({p.face.idx(), b});
    const auto c = face_corners(o, p.face);
    int support[3], n = 0;
    for (int i = 0; i < 3; ++i)
        if (b[i] > kOnEdge) support[n++] = i;
    if (n == 2) {
        const auto a = o.to_vertex_handle(c[support[0]]), z = o.to_vertex_handle(c[support[1]]);
        const auto h = find_halfedge(o, a, z);
        const double wa = b[support[0]] / (b[support[0]] + b[support[1]]);
        out.front().bary = bary_at(o, p.face, a, wa, z, 1.0 - wa);
        for (const auto g : {h, o.opposite_halfedge_handle(h)}) {
            const auto f = o.face_handle(g);
            if (f.is_valid() && f != p.face) out.push_back({f.idx(), bary_at(o, f, a, wa, z, 1.0 - wa)});
        }
    } else if (n == 1) {
        const auto w = o.to_vertex_handle(c[support[0]]);
        out.front().bary = bary_at(o, p.face, w, 1.0, w, 1.0);
        for (const auto f : o.vf_range(w))
            if (f != p.face) out.push_back({f.idx(), bary_at(o, f, w, 1.0, w, 1.0)});
    }
}

bool touches(const std::vector<Placement>& at, const Features& features, int island)
{
    for (const auto& q : at)
        if (features.island(q.face) == island) return true;
    return false;
}

// The placement of a point on `island`, its own face's when that is there; nullptr if none.
const Placement* on_island(const std::vector<Placement>& at, const Features& features, int island)
{
    for (const auto& q : at)
        if (features.island(q.face) == island) return &q;
    return nullptr;
}

}  // namespace

ResultMap map_result(const WorkMesh& work, SurfaceMap& map)
{
    const TriMesh& m = work.mesh;
    const TriMesh& o = map.original();
    const Features& features = map.features();
    ResultMap out;
    std::array<std::vector<Placement>, 3> at;
    for (const auto v : m.vertices()) {
        placements(o, work.surface(v), at[0]);
        out.vertex_face.push_back(at[0].front().face);
        out.vertex_bary.push_back(at[0].front().bary);
    }
    for (const auto f : m.faces()) {
        std::array<TriMesh::VertexHandle, 3> u;
        int k = 0;
        for (const auto v : m.fv_range(f)) u[k++] = v;
        for (k = 0; k < 3; ++k) placements(o, work.surface(u[k]), at[k]);
        const std::optional<SurfacePoint> centroid = map.lift(work, u, {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0});
        const int lifted = centroid ? centroid->face.idx() : at[0].front().face;
        auto on_all = [&](int island) { return touches(at[0], features, island) && touches(at[1], features, island) &&
                                               touches(at[2], features, island); };
        // The island of f: the centroid's when all three corners touch it, else one they all
        // touch (the lift of a thin face along a curve may land across it), else the centroid's
        // (the face spans two islands, which the constraint curves of the run prevent).
        int island = features.island(lifted), source = lifted;
        if (!on_all(island)) {
            for (const auto& q : at[0])
                if (on_all(features.island(q.face))) {
                    island = features.island(q.face);
                    source = q.face;
                    break;
                }
        }
        std::array<int, 3> faces;
        std::array<Bary, 3> barys;
        for (k = 0; k < 3; ++k) {
            const Placement* q = on_island(at[k], features, island);
            if (!q) q = &at[k].front();
            faces[k] = q->face;
            barys[k] = q->bary;
        }
        out.corner_face.push_back(faces);
        out.corner_bary.push_back(barys);
        out.face_source.push_back(source);
    }
    return out;
}

}  // namespace esr
