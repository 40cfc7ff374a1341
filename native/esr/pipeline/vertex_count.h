// esr/pipeline/vertex_count.h: stage 1 of paper §3.4 (docs/DESIGN.md#vertex-count): refine the regions that
// violate the fidelity criteria, then reach the requested vertex count by rounds of splits or
// collapses on independent edge sets, with one area-remeshing step before every round.
#pragma once

#include "esr/core/stats_fields.h"
#include "esr/pipeline/stage_context.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace esr {

/// The local target edge length: equilateral triangles of area s x Psi, with s chosen so that
/// the surface holds about 2 N faces (paper §3.3.3: Psi is a relative area).
class SizeField {
public:
    SizeField(const TriMesh& original, const Density& density, std::int64_t target_vertex_count);
    /// Target length at an edge of M (Psi averaged at its two ends).
    double target_length(const WorkMesh& work, TriMesh::EdgeHandle e) const;
    /// An edge's length over its target length.
    double length_ratio(const WorkMesh& work, TriMesh::EdgeHandle e) const
    {
        return std::sqrt(work.mesh.calc_edge_sqr_length(e)) / target_length(work, e);
    }
    /// N, the vertex count the field is made for (at least 1).
    std::size_t target_vertex_count() const { return target_; }

private:
    const TriMesh& original_;
    const Density& density_;
    std::size_t target_;  // N
    double scale_ = 1.0;  // s
};

struct VertexCountStats {
    int rounds = 0;
    std::size_t splits = 0, collapses = 0;
    std::size_t refinement_splits = 0;       // refine_violating_regions
    std::size_t long_splits = 0;             // split_long_edges
    std::size_t inadmissible_faces_before = 0, inadmissible_faces_after = 0;
    bool reached = false;
    bool redistributed = false;  // redistribute ran (the input was unevenly sampled)
    std::size_t restore_splits = 0, restore_collapses = 0;  // restore_vertex_count, after the repairs
    // Where the count stalled above the target under the options' fidelity thresholds
    // (docs/DESIGN.md#stalled-decimation): |V| then, 0 when it did not stall; the relaxation
    // step stage 1 ended at and its thresholds, 0 when not relaxed.
    std::size_t stalled_vertices = 0;
    int fidelity_relaxation_step = 0;
    double fidelity_relaxed_smoothness_deg = 0.0, fidelity_relaxed_distance_deg = 0.0;
    // When stage 1 ends above the target even so: |V| then, and how many of those are corners
    // (never removed) and curve vertices; 0 otherwise.
    std::size_t stopped_vertices = 0, stopped_corners = 0, stopped_curve_vertices = 0;

    template <class Visit>
    static void for_each_field(Visit&& visit)
    {
        using S = VertexCountStats;
        visit("rounds", &S::rounds);
        visit("splits", &S::splits);
        visit("collapses", &S::collapses);
        visit("refinement_splits", &S::refinement_splits);
        visit("long_splits", &S::long_splits);
        visit("inadmissible_faces_before", &S::inadmissible_faces_before);
        visit("inadmissible_faces_after", &S::inadmissible_faces_after);
        visit("reached", &S::reached);
        visit("redistributed", &S::redistributed);
        visit("restore_splits", &S::restore_splits);
        visit("restore_collapses", &S::restore_collapses);
        visit("stalled_vertices", &S::stalled_vertices, Combine::Last);
        visit("fidelity_relaxation_step", &S::fidelity_relaxation_step, Combine::Last);
        visit("fidelity_relaxed_smoothness_deg", &S::fidelity_relaxed_smoothness_deg, Combine::Last);
        visit("fidelity_relaxed_distance_deg", &S::fidelity_relaxed_distance_deg, Combine::Last);
        visit("stopped_vertices", &S::stopped_vertices, Combine::Last);
        visit("stopped_corners", &S::stopped_corners, Combine::Last);
        visit("stopped_curve_vertices", &S::stopped_curve_vertices, Combine::Last);
    }
};

/// Up to 3 rounds: split the longest non-feature edge of every inadmissible face when that
/// lowers the error of every face it touches; at most 0.5 |V| splits in all.
void refine_violating_regions(StageContext& ctx, VertexCountStats& stats);

/// Collapses edges shorter than min_ratio x the size field's length, shortest first, whatever
/// the vertex count: an input's over-sampled curves give up their extra vertices before long
/// edges are split (split_long_edges would otherwise split every spoke of an n-gon's fan down
/// to the target length).
void collapse_short_edges(StageContext& ctx, const SizeField& size, double min_ratio, VertexCountStats& stats);

/// What split_long_edges does after each split.
enum class AfterSplit {
    Nothing,
    RepairNeedles,  // the flips around the new vertex that repair its needles, for inputs whose
                    // long edges are the spokes of fans (docs/DESIGN.md#uneven-sampling)
};

/// Splits every edge longer than max_ratio x the size field's length, longest first, whatever
/// the vertex count: where the input has more vertices than the target, decimation alone would
/// keep its long edges.
void split_long_edges(StageContext& ctx, const SizeField& size, double max_ratio, VertexCountStats& stats,
                      AfterSplit after = AfterSplit::Nothing);

/// One round of adjust_vertex_count: up to |delta| splits (delta > 0) of the longest edges
/// relative to the size field, or collapses of the shortest, on an independent set of edges
/// (paper §3.4; no two share a face or its neighbours). Appends the vertices around each
/// operation to `touched`; returns the number of operations.
std::size_t count_round(StageContext& ctx, const SizeField& size, std::int64_t delta,
                        std::vector<TriMesh::VertexHandle>& touched, VertexCountStats& stats);

/// Splits or collapses until |V| = target (or no operation is possible); longest edges
/// relative to the size field are split first, shortest collapsed first.
void adjust_vertex_count(StageContext& ctx, const SizeField& size, std::int64_t target, VertexCountStats& stats);

/// The fidelity thresholds of relaxation step `step` (0: the options' own) of
/// Tuning::fidelity_relaxation_steps equal steps up to Tuning::loosest_smoothness_deg and
/// loosest_distance_deg (never tighter than the options').
FidelityThresholds relaxed_fidelity(const RemeshOptions& options, const Tuning& tuning, int step);

/// When adjust_vertex_count ended above the target by more than the count tolerance: the
/// fidelity thresholds of ctx.ops and ctx.move are relaxed one step at a time (relaxed_fidelity),
/// adjust_vertex_count running again after each, until the count is within tolerance or the
/// last step is spent; the thresholds reached stay for the rest of the run. Records the stall
/// and the step in `stats` (docs/DESIGN.md#stalled-decimation). Does nothing where the count was
/// reached: those runs are unchanged.
void relax_stalled_count(StageContext& ctx, const SizeField& size, std::int64_t target, VertexCountStats& stats);

/// The warning for a run that reached its count only with relaxed thresholds, naming them and
/// what they cost; empty when stage 1 did not relax them or still stopped above the target.
std::string relaxation_warning(const VertexCountStats& stats, const RemeshOptions& options);

/// Why stage 1 stopped above the target even at the last step: the fidelity test at that step
/// and the corners and curve vertices left, and what to ask for instead; empty when it did not.
std::string count_stop_reason(const VertexCountStats& stats);

}  // namespace esr
