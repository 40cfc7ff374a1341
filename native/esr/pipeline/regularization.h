// esr/pipeline/regularization.h: stage 3, connectivity regularization (paper §5,
// docs/DESIGN.md#regularization): the valence "puzzle" solved with easy flips, splits of long
// edges, collapses of short edges and walks of drifting edges, all in one priority queue, with
// budgets that make it terminate. Unlike the paper, no smoothing after each operation
// (docs/DESIGN.md#no-smoothing-after-each-operation).
#pragma once

#include "esr/core/stats_fields.h"
#include "esr/pipeline/stage_context.h"

#include <cstddef>
#include <cstdint>
#include <utility>

namespace esr {

struct RegularizationStats {
    std::size_t easy_flips = 0, long_splits = 0, short_collapses = 0;
    std::size_t drift_walks = 0, drift_flips = 0, drift_failures = 0;
    std::size_t isolated_moves = 0;  // paper §5.3 moves of isolated irregular vertices kept
    std::size_t searched_flips = 0;  // flips kept by the search at the end of walks (flip_search)
    std::size_t corner_collapses = 0;  // ring edges of overfull corner fans collapsed (thin_corner_fans)
    std::size_t refused = 0;   // operations the geometric or fidelity checks refused
    std::size_t pops = 0;      // queue entries processed
    std::int64_t energy_before = 0, energy_after = 0;  // R = sum (d - d_opt)^2 over non-corners
    std::int64_t energy_at_queue_end = 0;  // R when the queue first ran empty (before §5.3 moves)
    bool stopped_by_budget = false, stopped_by_vertex_drift = false;

    /// Rounds combine in order: the energy runs from the first round's start to the last one's end.
    template <class Visit>
    static void for_each_field(Visit&& visit)
    {
        using S = RegularizationStats;
        visit("easy_flips", &S::easy_flips);
        visit("long_splits", &S::long_splits);
        visit("short_collapses", &S::short_collapses);
        visit("drift_walks", &S::drift_walks);
        visit("drift_flips", &S::drift_flips);
        visit("drift_failures", &S::drift_failures);
        visit("isolated_moves", &S::isolated_moves);
        visit("searched_flips", &S::searched_flips);
        visit("corner_collapses", &S::corner_collapses);
        visit("refused", &S::refused);
        visit("pops", &S::pops);
        visit("energy_before", &S::energy_before, Combine::First);
        visit("energy_at_queue_end", &S::energy_at_queue_end, Combine::Last);
        visit("energy_after", &S::energy_after, Combine::Last);
        visit("stopped_by_budget", &S::stopped_by_budget);
        visit("stopped_by_vertex_drift", &S::stopped_by_vertex_drift);
    }
};

/// R(M) of Eq. 5 with d_opt = 6 inside and 4 on the boundary; corners are not counted.
std::int64_t valence_energy(const WorkMesh& work);

/// Change of R when edge e is flipped: its ends lose one valence, the vertices opposite it gain
/// one; corners are not counted. `valence_of(v)`: v's valence (the regularizer keeps them).
template <class ValenceOf>
int flip_energy_change(const WorkMesh& work, TriMesh::EdgeHandle e, ValenceOf&& valence_of)
{
    const TriMesh& m = work.mesh;
    const auto h = m.halfedge_handle(e, 0), o = m.halfedge_handle(e, 1);
    int d = 0;
    for (const auto& [v, dv] : {std::pair{m.from_vertex_handle(h), -1}, std::pair{m.to_vertex_handle(h), -1},
                                std::pair{m.to_vertex_handle(m.next_halfedge_handle(h)), +1},
                                std::pair{m.to_vertex_handle(m.next_halfedge_handle(o)), +1}}) {
        if (work.type(v) == VertexType::Corner) continue;
        const int x = valence_of(v) - optimal_valence(m, v);
        d += (x + dv) * (x + dv) - x * x;
    }
    return d;
}

/// The same, counting the valences on the mesh.
inline int flip_energy_change(const WorkMesh& work, TriMesh::EdgeHandle e)
{
    return flip_energy_change(work, e, [&](TriMesh::VertexHandle v) { return valence(work.mesh, v); });
}

/// Collapses ring edges of corners with more faces than their angle sum allows (one face per
/// 24 deg; the puzzle leaves corners out of R); returns the number of collapses.
std::size_t thin_corner_fans(StageContext& ctx);

/// `target_vertex_count` breaks the tie between long and short edges (short first above it).
void regularize_connectivity(StageContext& ctx, std::int64_t target_vertex_count, RegularizationStats& stats);

}  // namespace esr
