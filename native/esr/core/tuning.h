// esr/core/tuning.h: the method's tuning values, in one place. Each was chosen by measurement
// (docs/DESIGN.md gives the one that decided it); they are not user options (the Blender panel
// and the Python module do not show them), but `esr-remesh --set NAME=VALUE` sets them, so the
// benchmark can measure another value without a rebuild. Angles are in degrees here.
#pragma once

#include <cstddef>

namespace esr {

struct Tuning {
    // --- features of M_O (paper §2), docs/DESIGN.md#features
    /// Detected creases that end in the open within this many edges are dropped: on scanned and
    /// sculpted meshes they are folds of single slivers. docs/DESIGN.md#noise-chains
    int noise_chain_edges = 4;
    /// Two detected creases meeting in one face under this angle make a wedge no remesh can
    /// widen: the weaker one is dropped. docs/DESIGN.md#wedges
    double wedge_angle_deg = 15.0;
    /// An interior vertex on no crease whose angle deficit exceeds this is a cone tip, kept as a
    /// corner: the largest distances to the input were at such tips. docs/DESIGN.md#cone-tips
    double cone_deficit_deg = 90.0;
    /// Creases touching no other crease and shorter than this many result edges are dropped:
    /// they could only be kept as corners with caps between them. docs/DESIGN.md#isolated-creases
    double isolated_crease_edges = 2.0;
    /// Cone tips closer than this many result edges to another corner stay smooth: every face
    /// between such a pair was a needle. docs/DESIGN.md#cone-tips
    double cone_tip_spacing_edges = 0.5;
    /// A constraint curve turns at a vertex by the angle between its chords to the points this
    /// many result edges away along it; the sharpest vertex of a turn is its corner. Borders of
    /// face sets zig-zag along the input's edges: by the edge rule of creases the cow's plane
    /// cuts had 81 corners of their own, at 4 edges 19 (irregular 11.0 %, at 2-3 edges
    /// 11.8-12.1 %, at 8 11.1 %). docs/DESIGN.md#constraint-curves
    double constraint_turn_edges = 4.0;

    // --- the PN surface (paper §2.1), docs/DESIGN.md#pn-surface
    /// Edge curves bulge off M_O by at most this fraction of the bounding-box diagonal (coarse
    /// inputs: the helmet's unclamped patches sat 4e-2 diagonals off). docs/DESIGN.md#pn-surface
    double pn_max_bulge_over_diagonal = 0.01;
    /// ... and follow a corner normal tilted at most this far against the edge (the same clamp,
    /// relative to the edge). docs/DESIGN.md#pn-surface
    double pn_max_tilt_deg = 15.0;
    /// Edges whose faces' normals differ by more than this stay straight: sharp edges that are
    /// not creases would bulge far off the mesh. docs/DESIGN.md#pn-surface
    double pn_straight_edge_deg = 30.0;

    // --- the density Psi (paper §3.3.3), docs/DESIGN.md#density
    /// The target areas may differ at most this many times before the contrast (rho_max): at
    /// 100 the flat half of the cow was starved. docs/DESIGN.md#density-truncation
    double density_max_ratio = 30.0;
    /// Curvature values are truncated to these percentiles of the smooth vertices' values, as
    /// the paper asks (extreme values of the discrete curvature are noise).
    /// docs/DESIGN.md#density-truncation
    double density_low_percentile = 0.05;
    double density_high_percentile = 0.95;
    /// lambda of each Laplacian smoothing step of Psi (a plain low-pass filter, paper §3.3.3).
    /// docs/DESIGN.md#density
    double density_smoothing_step = 0.5;

    // --- tracking (paper §4), docs/DESIGN.md#tracking
    /// P_max: faces a patch may hold before the build gives up, a bound far above what the
    /// models need (the feline's largest patch has 257 interior vertices). docs/DESIGN.md#tracking
    std::size_t patch_max_faces = 2000;

    // --- relocation (paper §3.1-3.2), docs/DESIGN.md#relocation
    /// A target outside the star's kernel is halved towards the centre at most this often.
    /// docs/DESIGN.md#relocation
    int kernel_halvings = 4;
    /// A step refused for fidelity or angle is retried this often at half length.
    /// docs/DESIGN.md#step-halvings
    int refused_step_halvings = 2;
    /// A curve edge may pass at most this fraction of its length from its input curve (a circular
    /// arc turning 45 deg, the corner angle, has 0.1). docs/DESIGN.md#curve-chords
    double curve_chord_gap = 0.1;
    /// Relocation passes cut M into at most this many slabs, each moved with its own surface
    /// map, on however many threads there are: a fixed count, so the result is the same on any
    /// machine (fewer where slabs would be thinner than M's edges). Two, until a map shares the
    /// patches another built: eight cost 7 % more instructions and 65 bytes an input face a
    /// slab on two cores. docs/DESIGN.md#slabs
    std::size_t relocation_slabs = 2;

    // --- local operations, docs/DESIGN.md#local-operations
    /// A Delaunay flip must raise the smallest of its six angles by more than this (radians), so
    /// that rounding cannot make two flips undo each other. docs/DESIGN.md#local-operations
    double delaunay_min_gain_rad = 1e-3;
    /// An edge shorter than this times the mean of its removed end's other edges joins two
    /// points of one place (seams): it collapses on topology and fold-over alone.
    /// docs/DESIGN.md#tiny-edges
    double tiny_edge_ratio = 0.05;

    // --- stage 1, the vertex count (paper §3.4), docs/DESIGN.md#vertex-count
    /// Where the input has more vertices than the target, edges longer than this times the size
    /// field's length are split before decimating (CGAL's 4/3). docs/DESIGN.md#long-edges
    double long_edge_ratio = 4.0 / 3.0;
    /// Stage 1's queue keys are scaled by 1 +- this / 2 per edge and seed, so that seeds sample
    /// its close calls. docs/DESIGN.md#stage-1-orders
    double order_jitter = 0.02;
    /// Stage 1 redistributes the input when a region between creases holds less than this share
    /// of the free vertices the size field asks for there, which relocation cannot bring in (at
    /// their own counts the paper models' regions hold 0.69 or more, n-gon-capped cylinders 0).
    /// docs/DESIGN.md#uneven-sampling
    double undersampled_share = 0.5;
    /// ... and asks for at least this many: a CAD facet a few target edges wide is well meshed
    /// by its border alone. docs/DESIGN.md#uneven-sampling
    double undersampled_min_wanted = 4.0;
    /// Redistribution first collapses edges shorter than this times the size field's length:
    /// merging two such edges of a curve leaves one still shorter than the target, so the
    /// collapses make no long edges (CGAL's 0.8 measured the same). docs/DESIGN.md#uneven-sampling
    double short_edge_ratio = 0.5;
    /// Around each of its splits, a link edge with a face angle under this is flipped if that
    /// raises the angle: a fan's spokes split again and again kept faces of 1e-9 deg.
    /// docs/DESIGN.md#uneven-sampling
    double split_repair_angle_deg = 1.0;
    /// Those flips around one split, at most (each adds an edge to the new vertex).
    /// docs/DESIGN.md#uneven-sampling
    int split_repair_flips = 64;
    /// When stage 1 ends above the target under the fidelity thresholds of the options (thin
    /// parts, where every collapse tilts a face past theta_smth), both thresholds are relaxed in
    /// this many equal steps up to the loosest values below, stage 1's collapses running again
    /// after each step, until the count is reached (0: never relaxed). The paper's 54/72 deg go
    /// 66/88, 78/104, 90/120. docs/DESIGN.md#stalled-decimation
    int fidelity_relaxation_steps = 3;
    double loosest_smoothness_deg = 90.0;
    double loosest_distance_deg = 120.0;

    // --- stage 3, regularization (paper §5), docs/DESIGN.md#regularization
    /// Depth of the flip search that finishes walks. docs/DESIGN.md#flip-search
    int flip_search_depth = 5;
    /// Checked flips one search may try: the depth alone bounds it only exponentially (the most
    /// any search used on five models was 95). docs/DESIGN.md#flip-search
    int flip_search_budget = 500;
    /// A corner keeps at most (its angle sum) / this many faces. docs/DESIGN.md#corner-fans
    double corner_fan_angle_deg = 24.0;
    /// Steps a walk that moves an isolated irregular vertex may take (§5.3).
    /// docs/DESIGN.md#isolated-vertices
    int isolated_walk_steps = 12;
    /// kappa: accepted operations per vertex before the stage stops, a bound that makes it
    /// terminate; normally its queue runs empty first. docs/DESIGN.md#regularization
    int regularization_budget_per_vertex = 10;
    /// Splits and collapses only while |V| stays within this fraction of the target, which the
    /// paper asks the stage to keep ("only a small change in the total number of vertices").
    /// docs/DESIGN.md#regularization
    double regularization_count_slack = 0.005;
    /// The stage stops when |V| has drifted by this fraction of its start. docs/DESIGN.md#regularization
    double regularization_max_drift = 0.02;

    // --- stage 4, angle-based smoothing (paper §3.4), docs/DESIGN.md#angle-smoothing
    /// The smoothing rounds' Delaunay passes make a flip that raises R only to repair a face
    /// with a smallest angle under this. docs/DESIGN.md#repair-angles
    double round_repair_angle_deg = 10.0;
    /// A smoothing move refused for fidelity gets a second try if the star's gap to M_O stays
    /// under this fraction of its mean radius. docs/DESIGN.md#frozen-stars
    double smoothing_gap_fraction = 0.01;

    // --- the final repair, docs/DESIGN.md#final-repair
    /// Triangles with a smallest angle under this are flipped or collapsed away (the paper's
    /// bar for a high-quality mesh, §6). docs/DESIGN.md#final-repair
    double sliver_angle_deg = 10.0;
    /// The final repair's Delaunay passes repair faces under this. docs/DESIGN.md#repair-angles
    double final_repair_angle_deg = 13.5;
    /// Monotone smoothing passes after the slivers were removed (an angle and a centroid pass).
    /// docs/DESIGN.md#final-repair
    int final_smoothing_passes = 2;
    /// Passes that move each vertex to the best of a few nearby points by its star's angles.
    /// docs/DESIGN.md#best-angle-passes
    int best_angle_passes = 5;
    /// In those passes a move may lower its star's smallest angle while it stays above this
    /// (strictly monotone passes refused most of their moves). docs/DESIGN.md#best-angle-passes
    double best_angle_floor_deg = 40.0;
    /// The vertices of faces still under this angle move where their smallest angle grows.
    /// docs/DESIGN.md#sliver-moves
    double sliver_move_angle_deg = 20.0;
    /// Rounds of those moves, at most (they stop when a round moves nothing).
    /// docs/DESIGN.md#sliver-moves
    int sliver_move_rounds = 3;
    /// In their second call a face may end this fraction worse than its star's worst.
    /// docs/DESIGN.md#worsening-tolerance
    double sliver_worsening_tolerance = 0.3;
    /// A sliver move may raise its star's worst fidelity error up to this (admissible: 1):
    /// moves chosen by angle alone raised the Hausdorff error. docs/DESIGN.md#sliver-moves
    double sliver_error_budget = 0.5;
    /// A sliver move refused for fidelity gets a second try if the star's gap to M_O stays under
    /// this fraction of its mean radius. docs/DESIGN.md#frozen-stars
    double sliver_gap_fraction = 0.1;
    /// When the repairs took the vertex count out of tolerance, rounds of independent splits or
    /// collapses bring it back: at most this many (a round applies at least one; the cylinders
    /// needed 3). docs/DESIGN.md#uneven-sampling
    int restore_rounds = 20;
    /// Sweeps of R-lowering flips around the vertices a round touched, at most (a split's new
    /// vertex of valence 4 became regular within 3). docs/DESIGN.md#uneven-sampling
    int restore_flip_sweeps = 8;

    // --- the result check, docs/DESIGN.md#result-check
    /// The count promise: the result has the target's vertex count within this fraction of it,
    /// or within one vertex where that is more (targets under 100: the last repairs may take one
    /// away or put one back on a small mesh). A result farther off is refused, not returned.
    /// docs/DESIGN.md#result-check
    double vertex_count_tolerance = 0.01;
};

/// Calls `visit(name, member_pointer)` for every field, in declaration order (esr-remesh's
/// `--set` finds the fields by these names).
template <class Visitor>
void for_each_tuning(Visitor&& visit)
{
    using T = Tuning;
    visit("noise_chain_edges", &T::noise_chain_edges);
    visit("wedge_angle_deg", &T::wedge_angle_deg);
    visit("cone_deficit_deg", &T::cone_deficit_deg);
    visit("isolated_crease_edges", &T::isolated_crease_edges);
    visit("cone_tip_spacing_edges", &T::cone_tip_spacing_edges);
    visit("constraint_turn_edges", &T::constraint_turn_edges);
    visit("pn_max_bulge_over_diagonal", &T::pn_max_bulge_over_diagonal);
    visit("pn_max_tilt_deg", &T::pn_max_tilt_deg);
    visit("pn_straight_edge_deg", &T::pn_straight_edge_deg);
    visit("density_max_ratio", &T::density_max_ratio);
    visit("density_low_percentile", &T::density_low_percentile);
    visit("density_high_percentile", &T::density_high_percentile);
    visit("density_smoothing_step", &T::density_smoothing_step);
    visit("patch_max_faces", &T::patch_max_faces);
    visit("kernel_halvings", &T::kernel_halvings);
    visit("refused_step_halvings", &T::refused_step_halvings);
    visit("curve_chord_gap", &T::curve_chord_gap);
    visit("relocation_slabs", &T::relocation_slabs);
    visit("delaunay_min_gain_rad", &T::delaunay_min_gain_rad);
    visit("tiny_edge_ratio", &T::tiny_edge_ratio);
    visit("long_edge_ratio", &T::long_edge_ratio);
    visit("order_jitter", &T::order_jitter);
    visit("undersampled_share", &T::undersampled_share);
    visit("undersampled_min_wanted", &T::undersampled_min_wanted);
    visit("short_edge_ratio", &T::short_edge_ratio);
    visit("split_repair_angle_deg", &T::split_repair_angle_deg);
    visit("split_repair_flips", &T::split_repair_flips);
    visit("fidelity_relaxation_steps", &T::fidelity_relaxation_steps);
    visit("loosest_smoothness_deg", &T::loosest_smoothness_deg);
    visit("loosest_distance_deg", &T::loosest_distance_deg);
    visit("flip_search_depth", &T::flip_search_depth);
    visit("flip_search_budget", &T::flip_search_budget);
    visit("corner_fan_angle_deg", &T::corner_fan_angle_deg);
    visit("isolated_walk_steps", &T::isolated_walk_steps);
    visit("regularization_budget_per_vertex", &T::regularization_budget_per_vertex);
    visit("regularization_count_slack", &T::regularization_count_slack);
    visit("regularization_max_drift", &T::regularization_max_drift);
    visit("round_repair_angle_deg", &T::round_repair_angle_deg);
    visit("smoothing_gap_fraction", &T::smoothing_gap_fraction);
    visit("sliver_angle_deg", &T::sliver_angle_deg);
    visit("final_repair_angle_deg", &T::final_repair_angle_deg);
    visit("final_smoothing_passes", &T::final_smoothing_passes);
    visit("best_angle_passes", &T::best_angle_passes);
    visit("best_angle_floor_deg", &T::best_angle_floor_deg);
    visit("sliver_move_angle_deg", &T::sliver_move_angle_deg);
    visit("sliver_move_rounds", &T::sliver_move_rounds);
    visit("sliver_worsening_tolerance", &T::sliver_worsening_tolerance);
    visit("sliver_error_budget", &T::sliver_error_budget);
    visit("sliver_gap_fraction", &T::sliver_gap_fraction);
    visit("restore_rounds", &T::restore_rounds);
    visit("restore_flip_sweeps", &T::restore_flip_sweeps);
    visit("vertex_count_tolerance", &T::vertex_count_tolerance);
}

/// Throws InvalidInputError naming the first value out of range: every value finite and not
/// negative, counts at most a million, angles at most 180 degrees, percentiles at most 1, the
/// density ratio and the patch size at least 1, the slabs from 1 to 64 (a surface map each).
void validate(const Tuning& tuning);

}  // namespace esr
