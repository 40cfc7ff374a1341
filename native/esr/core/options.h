// esr/core/options.h: RemeshOptions, the one set of parameters of the method, and the one
// definition of each of them (for_each_option): its range, label, description, unit and level.
// validate(), the Python module's RemeshOptions.field_info(), the Blender add-on's properties
// and panels, the CLI's usage text and the README's settings table are all made from it, so a
// new option is a field here, its definition below, and its use in the core.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

namespace esr {

struct RemeshOptions {
    std::int64_t target_vertex_count = 0;  // N_target, §3.4; 0 keeps the input's count
    double feature_angle_rad = 1.0471975511965976;  // theta_feat 60 deg: crease if face normals differ more
    bool keep_boundaries = true;  // sharp turns of open boundaries stay as fixed corners
    // theta_smth 54 deg (Eq. 1) and theta_dist 72 deg (Eq. 2): measured against 45 / 60 deg
    // (README "Fidelity thresholds"): fewer irregular vertices and larger angles on every paper
    // model, the cow's Hausdorff error still below the paper's on six seeds
    double smoothness_angle_rad = 0.9424777960769379;
    double distance_angle_rad = 1.2566370614359172;
    double curvature_alpha = 0.5;        // alpha in Psi = 1/(alpha|K| + beta H^2), beta = 1 - alpha
    double density_contrast = 0.0;       // gamma in Psi^gamma; 0 = uniform sampling
    double painted_density_ratio = 4.0;  // vertex density at painted weight 1 over weight 0
    int density_smoothing_iterations = 5;  // k_smooth Laplacian passes on Psi
    int area_steps = 6;                  // n_step, paper 5-10
    int area_iterations_per_step = 2;    // n_area, paper 1-3
    bool regularize = true;              // §5 connectivity regularization
    int angle_iterations = 6;            // m_step, paper 5-10
    int regularization_rounds = 3;       // stage 3 + stage 4 alternations (paper: one; README)
    double patch_lifetime_factor = 1.0;  // tau, §4.4: x result face count (paper 0.1-0.3; 1 measured 2x faster)
    std::uint64_t random_seed = 42;      // walks and visiting orders are reproducible
    double corner_angle_rad = 0.7853981633974483;  // theta_corner 45 deg: a feature curve turning more has a corner
};

constexpr double kRadiansPerDegree = 3.14159265358979323846 / 180.0;

/// What an option's number measures: how interfaces show it (and Blender's property subtype).
enum class OptionUnit {
    Plain,  // a factor, a ratio, a switch or a seed
    Count,  // a number of vertices, passes or rounds
    Angle,  // radians in the core and the Python module; degrees on screen
};

/// Where an interface shows an option: up front, or under "Advanced".
enum class OptionLevel { Basic, Advanced };

/// The definition of one RemeshOptions field. `option(...)` starts one with the names and the
/// text; `.count`, `.plain` or `.degrees` give its unit and range, `.slider` its usual range
/// and `.basic()` its level.
template <class T>
struct OptionSpec {
    const char* name;          // the field: C++, the Python module, the CLI's --set NAME=VALUE
    T RemeshOptions::*member;
    const char* keyword;       // the Blender property and the keyword of api.remesh_object
    const char* label;         // a short title: the Blender property's name
    const char* description;   // what it does, with the paper's section where it has one
    OptionUnit unit = OptionUnit::Plain;
    OptionLevel level = OptionLevel::Advanced;
    T min = std::numeric_limits<T>::lowest();  // validate() accepts [min, max]
    T max = std::numeric_limits<T>::max();
    T soft_min = std::numeric_limits<T>::lowest();  // the usual range, inside [min, max]: where
    T soft_max = std::numeric_limits<T>::max();     // a slider ends (larger values can be typed)

    constexpr OptionSpec count(T lo, T hi) const { return ranged(OptionUnit::Count, lo, hi); }
    constexpr OptionSpec plain(T lo, T hi) const { return ranged(OptionUnit::Plain, lo, hi); }
    /// An angle given here in degrees; stored, checked and passed on in radians.
    constexpr OptionSpec degrees(double lo, double hi) const
    {
        return ranged(OptionUnit::Angle, lo * kRadiansPerDegree, hi * kRadiansPerDegree);
    }
    constexpr OptionSpec slider(T lo, T hi) const
    {
        OptionSpec s = *this;
        s.soft_min = lo;
        s.soft_max = hi;
        return s;
    }
    constexpr OptionSpec basic() const
    {
        OptionSpec s = *this;
        s.level = OptionLevel::Basic;
        return s;
    }
    /// In [min, max]; false for NaN.
    constexpr bool accepts(T value) const { return value >= min && value <= max; }

private:
    constexpr OptionSpec ranged(OptionUnit u, T lo, T hi) const
    {
        OptionSpec s = *this;
        s.unit = u;
        s.min = s.soft_min = lo;
        s.max = s.soft_max = hi;
        return s;
    }
};

template <class T>
constexpr OptionSpec<T> option(const char* name, T RemeshOptions::*member, const char* keyword,
                               const char* label, const char* description)
{
    return OptionSpec<T>{name, member, keyword, label, description};
}

/// Calls `visit(spec)` with the OptionSpec of every field, in declaration order. validate(), the
/// Python bindings and the CLI use it: a field without a definition here would be neither
/// checked nor reachable from Python, Blender or the CLI (Options.EveryFieldIsDefinedOnce...
/// counts the struct's fields).
template <class Visitor>
void for_each_option(Visitor&& visit)
{
    using O = RemeshOptions;
    constexpr std::int64_t kMaxCount = std::numeric_limits<std::int64_t>::max();
    visit(option("target_vertex_count", &O::target_vertex_count, "target_vertices", "Vertices",
                 "Number of output vertices (N_target, paper 3.4); 0 keeps the input's count")
              .count(0, kMaxCount)
              .slider(0, 1'000'000)
              .basic());
    visit(option("feature_angle_rad", &O::feature_angle_rad, "feature_angle", "Feature Angle",
                 "An edge is a crease, kept sharp, when its two face normals differ by more "
                 "(paper 2)")
              .degrees(1.0, 180.0)
              .basic());
    visit(option("keep_boundaries", &O::keep_boundaries, "keep_boundaries", "Keep Boundary Corners",
                 "Open boundaries are always kept; with this on, their turns sharper than the "
                 "corner angle stay fixed corners, off, a boundary is smoothed as one curve")
              .basic());
    visit(option("smoothness_angle_rad", &O::smoothness_angle_rad, "smoothness_angle",
                 "Smoothness Angle",
                 "theta_smth of Eq. 1 (paper 2.2): the largest angle between a new face's normal "
                 "and the surface normals at its corners")
              .degrees(1.0, 179.0));
    visit(option("distance_angle_rad", &O::distance_angle_rad, "distance_angle", "Distance Angle",
                 "theta_dist of Eq. 2 (paper 2.2): the largest angle between the surface normals "
                 "at a new face's corners")
              .degrees(1.0, 179.0));
    visit(option("curvature_alpha", &O::curvature_alpha, "curvature_alpha", "Curvature Alpha",
                 "alpha in Psi = 1/(alpha|K| + (1-alpha)H^2) (paper 3.3.3): the weight of Gaussian "
                 "against mean curvature in the density")
              .plain(0.0, 1.0));
    visit(option("density_contrast", &O::density_contrast, "density_contrast", "Density Contrast",
                 "gamma, the contrast Psi^gamma (paper 3.3.3): 0 samples uniformly, 0.5-1.5 puts "
                 "more vertices where the surface is curved")
              .plain(0.0, 4.0)
              .slider(0.0, 1.5)
              .basic());
    visit(option("painted_density_ratio", &O::painted_density_ratio, "painted_density_ratio",
                 "Painted Density",
                 "Vertex density where the painted weight (Blender: the density group) is 1, "
                 "relative to weight 0")
              .plain(1.0, 100.0)
              .slider(1.0, 16.0)
              .basic());
    visit(option("density_smoothing_iterations", &O::density_smoothing_iterations,
                 "density_smoothing_iterations", "Density Smoothing",
                 "k_smooth, Laplacian smoothing passes over the density Psi (paper 3.3.3)")
              .count(0, 1000)
              .slider(0, 50));
    visit(option("area_steps", &O::area_steps, "area_steps", "Area Steps",
                 "n_step, alternations of area equalization and Delaunay flips (paper 3.3.1, "
                 "5-10)")
              .count(1, 1000)
              .slider(1, 20));
    visit(option("area_iterations_per_step", &O::area_iterations_per_step, "area_iterations_per_step",
                 "Area Iterations", "n_area, area-relocation passes per step (paper 3.3.1, 1-3)")
              .count(1, 1000)
              .slider(1, 10));
    visit(option("regularize", &O::regularize, "regularize", "Regularize",
                 "Make almost every vertex valence 6 by the connectivity regularization of paper 5"));
    visit(option("angle_iterations", &O::angle_iterations, "angle_iterations", "Angle Iterations",
                 "m_step, final angle-based smoothing passes (paper 3, 5-10)")
              .count(0, 1000)
              .slider(0, 20));
    visit(option("regularization_rounds", &O::regularization_rounds, "regularization_rounds",
                 "Regularization Rounds",
                 "Rounds of connectivity regularization, each followed by angle smoothing; the "
                 "paper does one, later ones find the easy and drifting edges smoothing uncovered")
              .count(1, 20)
              .slider(1, 6));
    visit(option("patch_lifetime_factor", &O::patch_lifetime_factor, "patch_lifetime_factor",
                 "Patch Lifetime",
                 "tau of paper 4.4: a parameterized patch unused for tau x (result face count) "
                 "look-ups is freed")
              .plain(0.001, 10.0)
              .slider(0.01, 2.0));
    visit(option("random_seed", &O::random_seed, "random_seed", "Seed",
                 "Seed of every random choice: equal seeds give equal results")
              .plain(0, std::numeric_limits<std::uint64_t>::max()));
    visit(option("corner_angle_rad", &O::corner_angle_rad, "corner_angle", "Corner Angle",
                 "A vertex where a feature curve (a crease or a boundary) turns by more stays a "
                 "fixed corner; gentler bends are smoothed along the curve (paper 2)")
              .degrees(1.0, 180.0));
}

/// Throws InvalidInputError naming the first field out of its range, e.g.
/// "area_steps must be in [1, 1000], got 0".
void validate(const RemeshOptions& options);

/// The range of an option as text, e.g. "in [1, 1000]", ">= 0", "in [0.0174533, 3.14159] radians
/// (1 to 180 degrees)", "true or false".
template <class T>
std::string range_text(const OptionSpec<T>& spec);

/// A value of an option as text; angles also in degrees, e.g. "1.0472 (60 degrees)".
template <class T>
std::string value_text(const OptionSpec<T>& spec, T value);

}  // namespace esr
