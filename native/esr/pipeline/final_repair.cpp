#include "esr/pipeline/final_repair.h"

#include "esr/pipeline/angle_smoothing.h"
#include "esr/pipeline/count_tolerance.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace esr {

namespace {

// The smallest angle of the star's triangles with the centre at c, in the map; -1 if one folds.
double star_min_angle(const StarMap& star, const Eigen::Vector2d& c)
{
    double smallest, sum;
    return star_angles(star, c, smallest, sum) ? smallest : -1.0;
}

// One round of improve_slivers: every vertex of a face under max_angle_rad to the best nearby
// point that `move` accepts. Returns the number of moves.
std::size_t improve_sliver_round(StageContext& ctx, double max_angle_rad, const MoveOptions& move, MoveStats& stats)
{
    TriMesh& m = ctx.work.mesh;
    StarMap star;
    std::vector<TriMesh::VertexHandle> vertices;
    std::vector<Eigen::Vector2d> candidates;
    std::vector<std::pair<double, Eigen::Vector2d>> ranked;
    const std::size_t before = stats.moved;
    for (auto f : m.faces()) {
        const auto h = m.halfedge_handle(f);
        const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
        const auto c = m.to_vertex_handle(m.next_halfedge_handle(h));
        if (min_triangle_angle(m.point(a), m.point(b), m.point(c)) < max_angle_rad)
            for (auto v : {a, b, c})
                if (ctx.work.type(v) != VertexType::Corner) vertices.push_back(v);
    }
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    for (auto v : vertices) {
        if (!build_star_map(ctx.work, v, star)) continue;
        // candidates in the map: the two smoothing targets and a few steps in every direction
        // (along the curve for curve vertices), ranked by the map's smallest angle
        candidates.clear();
        for_each_nearby_point(star, {0.05, 0.15, 0.3}, 12,
                              [&](const Eigen::Vector2d& c) { candidates.push_back(c); });
        // every candidate that beats the centre, best first, until one is kept: the best alone
        // was often refused where a shorter or sideways step passed (docs/DESIGN.md#sliver-moves)
        const double now = star_min_angle(star, Eigen::Vector2d::Zero());
        ranked.clear();
        for (const auto& cand : candidates) {
            const double angle = star_min_angle(star, cand);
            if (angle > now + 1e-3) ranked.emplace_back(angle, cand);
        }
        if (ranked.empty()) continue;  // nothing to try: spare the star's fidelity errors
        std::stable_sort(ranked.begin(), ranked.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
        // The star's worst fidelity error (err, admissible up to 1) may grow only up to
        // Tuning::sliver_error_budget: admissible moves chosen by angle alone raised the
        // Hausdorff error (triceratops 4.7 -> 7.4e-3), never raising it left fandisk's slivers.
        auto worst_error = [&] {
            double e = 0.0;
            for (auto f : m.vf_range(v)) e = std::max(e, ctx.ops.face_error(f));
            return e;
        };
        const double allowed =
            std::max(worst_error() * (1.0 + move.no_worse_tolerance), ctx.tuning.sliver_error_budget);
        for (const auto& candidate : ranked) {
            const VertexPlace old_place = VertexPlace::of(ctx.work, v);
            if (move_vertex(ctx.work, ctx.map, star, candidate.second, move, stats) != MoveRefusal::None) continue;
            if (worst_error() <= allowed) break;
            old_place.restore(ctx.work, v);
            --stats.moved;
            ++stats.inadmissible;
        }
    }
    return stats.moved - before;
}
}  // namespace

std::size_t remove_valence_three(StageContext& ctx)
{
    TriMesh& m = ctx.work.mesh;
    std::vector<TriMesh::VertexHandle> threes;
    for (auto v : m.vertices())
        if (ctx.work.type(v) == VertexType::Smooth && !m.is_boundary(v) && valence(m, v) == 3) threes.push_back(v);
    std::size_t removed = 0;
    std::vector<TriMesh::HalfedgeHandle> out;
    for (auto v : threes) {
        if (m.status(v).deleted() || valence(m, v) != 3) continue;
        out.clear();
        for (auto h : m.voh_range(v)) out.push_back(h);
        for (auto h : out)
            if (ctx.ops.collapse(h, FaceRule::Repair) == OpRefusal::None) {
                ++removed;
                break;
            }
    }
    return removed;
}

std::size_t remove_slivers(StageContext& ctx, double max_angle_rad)
{
    TriMesh& m = ctx.work.mesh;
    std::vector<TriMesh::FaceHandle> slivers;
    for (auto f : m.faces()) {
        auto h = m.halfedge_handle(f);
        const Vec3& a = m.point(m.from_vertex_handle(h));
        const Vec3& b = m.point(m.to_vertex_handle(h));
        const Vec3& c = m.point(m.to_vertex_handle(m.next_halfedge_handle(h)));
        if (min_triangle_angle(a, b, c) < max_angle_rad) slivers.push_back(f);
    }
    std::size_t done = 0;
    for (auto f : slivers) {
        if (m.status(f).deleted()) continue;
        // the face's edges, longest first
        std::vector<std::pair<double, TriMesh::EdgeHandle>> edges;
        for (auto h : m.fh_range(f)) edges.emplace_back(m.calc_edge_sqr_length(m.edge_handle(h)), m.edge_handle(h));
        std::sort(edges.begin(), edges.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
        if (ctx.ops.flip(edges.front().second, FlipRule::RaisesMinAngle, FaceRule::Repair) == OpRefusal::None ||
            ctx.ops.collapse_edge(edges.back().second, FaceRule::Repair) == OpRefusal::None)
            ++done;
    }
    return done;
}

std::size_t improve_slivers(StageContext& ctx, double max_angle_rad, int rounds, double worsening_tolerance)
{
    MoveOptions move = ctx.move;
    move.keep_min_angle = true;
    // Where the star already fails the fidelity test (an input face kept whole between vertices
    // whose normals differ by more than theta_dist, a crease end), no move can pass it: a
    // refused move is tried again accepting faces no worse than the star's worst, if the star's
    // gap to M_O stays small (docs/DESIGN.md#frozen-stars).
    move.relaxed_gap_fraction = ctx.tuning.sliver_gap_fraction;
    move.no_worse_tolerance = worsening_tolerance;
    MoveStats stats;
    for (int round = 0; round < rounds; ++round)
        if (improve_sliver_round(ctx, max_angle_rad, move, stats) == 0) break;
    ctx.moves += stats;
    return stats.moved;
}

void final_repair(StageContext& ctx, std::int64_t target, VertexCountStats& stats)
{
    // valence-3 vertices that fidelity kept through regularization, then the slivers that
    // smoothing and flips left
    const Tuning& tuning = ctx.tuning;
    const KeepRegularity repair_flips{radians(tuning.final_repair_angle_deg)};
    const std::size_t threes = remove_valence_three(ctx);
    const std::size_t slivers = remove_slivers(ctx, radians(tuning.sliver_angle_deg));
    // the repairs collapse: if they took the count out of tolerance, it is brought back
    // (docs/DESIGN.md#uneven-sampling)
    const SizeField size(ctx.map.original(), ctx.density, target);
    const std::size_t restored = restore_vertex_count(ctx, size, target, stats);
    if (threes + slivers + restored > 0) {
        ctx.work.mesh.garbage_collection();
        angle_based_smoothing(ctx, tuning.final_smoothing_passes, StarAngles::NeverFall, repair_flips);
    } else {
        delaunay_flip_pass(ctx, repair_flips);
    }
    // then every vertex to the best of a few nearby points by its star's angles, its star's
    // smallest angle never falling below the floor
    MoveOptions monotone = ctx.move;
    monotone.keep_min_angle = true;
    monotone.min_angle_floor_rad = radians(tuning.best_angle_floor_deg);
    for (int i = 0; i < tuning.best_angle_passes; ++i) relocation_pass(ctx, RelocationMode::BestAngle, monotone);
    // and last the vertices of the faces still under the sliver-move angle move where their
    // smallest angle grows: first strict, then with the worsening tolerance
    for (double tolerance : {0.0, tuning.sliver_worsening_tolerance})
        if (improve_slivers(ctx, radians(tuning.sliver_move_angle_deg), tuning.sliver_move_rounds, tolerance) > 0)
            delaunay_flip_pass(ctx, repair_flips);
}

}  // namespace esr
