// esr/core/options.h: RemeshOptions, the one set of parameters of the method, mirrored one to one by
// the Python module and the Blender add-on. Defaults are the paper's where it gives them, else
// measured (docs/DESIGN.md#defaults-that-differ-from-the-paper).
#pragma once

#include <cstdint>

namespace esr {

struct RemeshOptions {
    std::int64_t target_vertex_count = 0;  // N_target, paper §3.4; 0 keeps the input's count
    double feature_angle_rad = 1.0471975511965976;    // theta_feat 60 deg: crease if face normals differ more
    bool keep_boundaries = true;         // sharp turns of open boundaries stay as fixed corners
    // theta_smth 54 deg (Eq. 1) and theta_dist 72 deg (Eq. 2), measured against 45 / 60 deg and
    // others (docs/DESIGN.md#fidelity-thresholds)
    double smoothness_angle_rad = 0.9424777960769379;
    double distance_angle_rad = 1.2566370614359172;
    double curvature_alpha = 0.5;        // alpha in Psi = 1/(alpha|K| + beta H^2), beta = 1 - alpha
    double density_contrast = 0.0;       // gamma in Psi^gamma; 0 = uniform sampling
    double painted_density_ratio = 4.0;  // vertex density at painted weight 1 over weight 0
    int density_smoothing_iterations = 5;  // k_smooth Laplacian passes on Psi
    int area_steps = 6;                  // n_step, paper 5-10
    int area_iterations_per_step = 2;    // n_area, paper 1-3
    bool regularize = true;              // paper §5 connectivity regularization
    int angle_iterations = 6;            // m_step, paper 5-10
    int regularization_rounds = 3;       // stage 3 + stage 4 alternations (paper: one; docs/DESIGN.md#rounds)
    double patch_lifetime_factor = 1.0;  // tau, paper §4.4: x result face count (paper 0.1-0.3; docs/DESIGN.md#patch-lifetime)
    std::uint64_t random_seed = 42;      // walks and visiting orders are reproducible
};

/// Throws InvalidInputError naming the first field out of range, e.g.
/// "area_steps must be >= 1, got 0".
void validate(const RemeshOptions& options);

/// Calls `visit(name, member_pointer, doc)` for every field, in declaration order. The Python
/// bindings and the CLI use it, so a new field needs adding here once and nowhere else.
template <class Visitor>
void for_each_option(Visitor&& visit)
{
    using O = RemeshOptions;
    visit("target_vertex_count", &O::target_vertex_count,
          "Number of output vertices (N_target, paper 3.4); 0 keeps the input's count.");
    visit("feature_angle_rad", &O::feature_angle_rad,
          "An edge is a crease when its two face normals differ by more (radians).");
    visit("keep_boundaries", &O::keep_boundaries,
          "Boundaries are always kept; with this set, their sharp turns (over 45 deg) are fixed "
          "corners too, else the boundary is smoothed as one curve.");
    visit("smoothness_angle_rad", &O::smoothness_angle_rad,
          "theta_smth of Eq. 1: largest angle between a new face's normal and the surface normal "
          "at its corners (radians).");
    visit("distance_angle_rad", &O::distance_angle_rad,
          "theta_dist of Eq. 2: largest angle between the surface normals at a new face's corners "
          "(radians).");
    visit("curvature_alpha", &O::curvature_alpha,
          "alpha in Psi = 1/(alpha|K| + (1-alpha)H^2), paper 3.3.3; in [0, 1].");
    visit("density_contrast", &O::density_contrast,
          "gamma, the contrast Psi^gamma; 0 samples uniformly, 0.5-1.5 adapts to curvature.");
    visit("painted_density_ratio", &O::painted_density_ratio,
          "Vertex density where the painted weight is 1, relative to weight 0.");
    visit("density_smoothing_iterations", &O::density_smoothing_iterations,
          "k_smooth, Laplacian smoothing passes over Psi.");
    visit("area_steps", &O::area_steps,
          "n_step, alternations of area equalization and Delaunay flips (paper 5-10).");
    visit("area_iterations_per_step", &O::area_iterations_per_step,
          "n_area, area-relocation passes per alternation (paper 1-3).");
    visit("regularize", &O::regularize, "Run the connectivity regularization of paper 5.");
    visit("angle_iterations", &O::angle_iterations,
          "m_step, final angle-based smoothing passes (paper 5-10).");
    visit("regularization_rounds", &O::regularization_rounds,
          "Rounds of regularization followed by angle smoothing; the paper does one, a second "
          "one finds easy and drifting edges that the smoothing uncovered.");
    visit("patch_lifetime_factor", &O::patch_lifetime_factor,
          "tau of paper 4.4: a patch unused for tau x (result face count) look-ups is freed.");
    visit("random_seed", &O::random_seed, "Seed of every random choice; equal seeds, equal results.");
}

}  // namespace esr
