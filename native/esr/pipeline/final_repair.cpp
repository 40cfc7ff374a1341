#include "esr/pipeline/final_repair.h"

#include "esr/pipeline/angle_smoothing.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace esr {

namespace {

// Triangles with a smallest angle below this are repaired at the end.
constexpr double kSliverAngleRad = 10.0 * M_PI / 180.0;
// Stage-4 Delaunay passes flip an edge that raises R only to repair a face with a smaller angle.
// In the smoothing rounds 10 deg: at 15 they undid much of the regularization (triceratops R
// 330 -> 458 over the last round; 3 seeds each: triceratops 14.4 -> 13.2 % irregular, helmet
// 7.7 -> 7.5, cow and horse within 0.1). In the last passes 13.5 deg: fandisk's min angle is
// 13.2 deg with 10 or 12 there and 18.0 with 13.5 or more, while triceratops (3 seeds) has 13.2 %
// irregular with 10, 13.6 with 12, 13.9 with 13.5, 14.2 with 14 and 14.4 with 15. Without
// slivers to remove, one Delaunay pass does it (flips, no moves).
constexpr double kFinalRepairAngleRad = 13.5 * M_PI / 180.0;
// Faces below this smallest angle have their vertices moved for it at the very end.
constexpr double kImproveAngleRad = 20.0 * M_PI / 180.0;
// Passes that move each vertex to the best of a few points by its star's sum of smallest angles
// (best_angle_target), before the sliver moves. Two, over seeds 1-3: mean min angle +0.6 deg on
// cow, helmet, triceratops, horse, fandisk and feline (one pass +0.4), irregular share unchanged,
// Hausdorff within the seeds' spread (cow over seeds 1-8: 5.65 -> 5.70e-3), 5-6 % more time.
// Three since session 6, over seeds 1-8: +0.15-0.23 deg more on those six, helmet and blobby_3cc
// (helmet 51.6 -> 51.8, blobby 51.5 -> 51.7, both now above CGAL's 51.7 / 51.6), errors within
// 0.07e-3 but blobby's 5.0 -> 5.4e-3, about 2.5 % more time. Five since session 7 (the flip
// search had cost 0.1-0.3 deg): seeds 1-8, cow 49.74 -> 49.84 (four) -> 49.90 (CGAL 49.8),
// helmet 52.23 -> 52.40, horse 53.29 -> 53.46, feline (four) 51.38 -> 51.47; errors unchanged.
constexpr int kBestAnglePasses = 5;
// In those passes a move may lower its star's smallest angle while it stays at or above this.
// Strictly monotone passes refused most of their moves: over seeds 1-6 this raised the mean min
// angle by 0.4-0.5 deg (cow 49.8 -> 50.2, helmet 51.6 -> 52.0, triceratops 49.0 -> 49.5, horse
// 52.3 -> 52.8, feline 50.9 -> 51.3) with the same Hausdorff errors (within 0.1e-3) and
// irregular share; seeds 1-3 on fandisk, camel, elephant, mushroom and blobby +0.25-0.5 deg
// (fandisk's error +0.2e-3 there, at CGAL's). Curve vertices keep the strict rule (try_move).
// No floor at all gave
// +0.6-0.8 deg but min angles 0.4-1.8 deg lower and blobby's error 7.6e-3 on seed 2; 30 deg the
// same error; 45 and 50 deg +0.3 and +0.15 deg.
constexpr double kBestAngleFloorRad = 40.0 * M_PI / 180.0;
// The sliver moves' second call lets each face of a star that already fails the fidelity test
// end up to this fraction worse than the star's worst (MoveOptions::no_worse_tolerance), its gap
// to M_O still bounded. The helmet's worst faces were caps at input vertices of sharp rounded
// rims (one-ring normals 90-150 deg apart) whose every move made one face a little worse (1.918
// -> 1.938 at a step of 1 % of the star). Seeds 1-8, min angle: helmet 11.8 -> 16.6 deg (paper
// 14.8; seeds 9-16 13.7), cow 11.9 -> 12.8, triceratops 6.1 -> 7.5, horse 9.4 -> 11.6, feline
// 9.3 -> 10.7; Hausdorff errors and the irregular share unchanged (within 0.05e-3 and 0.05
// points). 0.15 gave 16.5 deg on the helmet, 0.6 and 1.0 no more than 0.3. In one phase with
// the tolerance from the start the greedy moves blocked each other (cow seed 1: 14.2 -> 12.3).
constexpr double kSliverWorseningTolerance = 0.3;

constexpr double kSliverErrorBudget = 0.5;
// The sliver moves' second try (MoveOptions::relaxed_gap_fraction): 0.1 keeps every Hausdorff
// error of seeds 1-6 on the paper models as it was; 0.2 raised the cow's to 6.4e-3 on seed 2
// (5.9 before).
constexpr double kRelaxedGapFraction = 0.1;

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
        // was often refused where a shorter or sideways step passed (seeds 1-8, min angle:
        // helmet 16.6 -> 18.2 deg over seeds 1-16, triceratops 7.5 -> 9.7, horse 11.6 -> 12.6,
        // feline 10.7 -> 12.4, camel 6.5 -> 12.4, cow 12.8 -> 13.9; errors and irregular share
        // unchanged)
        const double now = star_min_angle(star, Eigen::Vector2d::Zero());
        ranked.clear();
        for (const auto& cand : candidates) {
            const double angle = star_min_angle(star, cand);
            if (angle > now + 1e-3) ranked.emplace_back(angle, cand);
        }
        if (ranked.empty()) continue;  // nothing to try: spare the star's fidelity errors
        std::stable_sort(ranked.begin(), ranked.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
        // The star's worst fidelity error (err of §4.1, admissible up to 1) may grow only up to
        // kSliverErrorBudget: admissible moves chosen by angle alone raised triceratops'
        // Hausdorff error from 4.7 to 7.4e-3 (seed 1); never raising it kept fandisk's min
        // angle at 16.8 deg (3 seeds), this budget 19.8 with the same errors.
        auto worst_error = [&] {
            double e = 0.0;
            for (auto f : m.vf_range(v)) e = std::max(e, ctx.ops.face_error(f));
            return e;
        };
        const double allowed =
            std::max(worst_error() * (1.0 + move.no_worse_tolerance), kSliverErrorBudget);
        for (const auto& candidate : ranked) {
            const SurfacePoint old_point = ctx.work.surface(v);
            const Vec3 old_normal = ctx.work.surface_normal(v), old_x = m.point(v);
            const double old_arc = ctx.work.arc(v);
            if (move_vertex(ctx.work, ctx.map, star, candidate.second, move, stats) != MoveRefusal::None) continue;
            if (worst_error() <= allowed) break;
            ctx.work.set_surface(v, old_point, old_normal);
            if (ctx.work.type(v) == VertexType::Curve) ctx.work.set_curve_position(v, ctx.work.curve(v), old_arc);
            m.point(v) = old_x;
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
            if (ctx.ops.collapse(h, true) == OpRefusal::None) {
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
        if (ctx.ops.flip(edges.front().second, true, kDelaunayMinGainRad, true) == OpRefusal::None ||
            ctx.ops.collapse_edge(edges.back().second, true) == OpRefusal::None)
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
    // gap to M_O stays small. Over seeds 1-6, min angle: cow 8.0 -> 9.2 deg, helmet 9.1 ->
    // 10.2, triceratops 5.1 -> 5.8, horse 10.9 -> 11.1, feline 5.8 -> 5.9; irregular share and
    // Hausdorff errors unchanged (within 0.07 points and 0.04e-3); fandisk, camel, elephant,
    // mushroom and the open meshes within 0.3 deg.
    move.relaxed_gap_fraction = kRelaxedGapFraction;
    move.no_worse_tolerance = worsening_tolerance;
    MoveStats stats;
    for (int round = 0; round < rounds; ++round)
        if (improve_sliver_round(ctx, max_angle_rad, move, stats) == 0) break;
    ctx.moves += stats;
    return stats.moved;
}

void final_repair(StageContext& ctx)
{
    // valence-3 vertices that fidelity kept through regularization (3 seeds: feline min angle
    // 5.2 -> 5.9 deg, the rest unchanged); then the slivers that smoothing and flips left (a
    // little: cow min angle 1.5 -> 1.9 deg)
    const std::size_t threes = remove_valence_three(ctx);
    if (remove_slivers(ctx, kSliverAngleRad) + threes > 0) {
        ctx.work.mesh.garbage_collection();
        angle_based_smoothing(ctx, 2, true, kFinalRepairAngleRad);
    } else {
        delaunay_flip_pass(ctx, true, kFinalRepairAngleRad);
    }
    // then every vertex to the best of a few nearby points by its star's angles (kBestAnglePasses)
    MoveOptions monotone = ctx.move;
    monotone.keep_min_angle = true;  // the star's smallest angle never falls below 40 deg
    monotone.min_angle_floor_rad = kBestAngleFloorRad;
    for (int i = 0; i < kBestAnglePasses; ++i) relocation_pass(ctx, RelocationMode::BestAngle, monotone);
    // and last the vertices of the faces still under 20 deg move where their smallest angle grows
    // (3 seeds: fandisk min angle 14.8 -> 19.8 deg, horse 9.0 -> 10.8, feline 4.1 -> 5.2,
    // blobby 14.1 -> 20.2; irregular share and Hausdorff error unchanged)
    // (kSliverWorseningTolerance: first strict, then loosened)
    for (double tolerance : {0.0, kSliverWorseningTolerance})
        if (improve_slivers(ctx, kImproveAngleRad, 3, tolerance) > 0) delaunay_flip_pass(ctx, true, kFinalRepairAngleRad);
}

}  // namespace esr
