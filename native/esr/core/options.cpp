#include "esr/core/options.h"

#include "esr/core/errors.h"

#include <cmath>
#include <sstream>

namespace esr {
namespace {

constexpr double kPi = 3.14159265358979323846;

template <class T>
void require(bool ok, const char* name, const char* rule, T value)
{
    if (!ok) {
        std::ostringstream s;
        s << name << " must be " << rule << ", got " << value;
        throw InvalidInputError(s.str());
    }
}

bool in_open_angle_range(double a) { return std::isfinite(a) && a > 0.0 && a < kPi; }

}  // namespace

void validate(const RemeshOptions& o)
{
    require(o.target_vertex_count >= 0, "target_vertex_count", ">= 0 (0 keeps the input's count)",
            o.target_vertex_count);
    require(std::isfinite(o.feature_angle_rad) && o.feature_angle_rad > 0.0 &&
                o.feature_angle_rad <= kPi,
            "feature_angle_rad", "in (0, pi]", o.feature_angle_rad);
    require(in_open_angle_range(o.smoothness_angle_rad), "smoothness_angle_rad", "in (0, pi)",
            o.smoothness_angle_rad);
    require(in_open_angle_range(o.distance_angle_rad), "distance_angle_rad", "in (0, pi)",
            o.distance_angle_rad);
    require(std::isfinite(o.curvature_alpha) && o.curvature_alpha >= 0.0 && o.curvature_alpha <= 1.0,
            "curvature_alpha", "in [0, 1]", o.curvature_alpha);
    require(std::isfinite(o.density_contrast) && o.density_contrast >= 0.0 &&
                o.density_contrast <= 4.0,
            "density_contrast", "in [0, 4]", o.density_contrast);
    require(std::isfinite(o.painted_density_ratio) && o.painted_density_ratio >= 1.0 &&
                o.painted_density_ratio <= 100.0,
            "painted_density_ratio", "in [1, 100]", o.painted_density_ratio);
    require(o.density_smoothing_iterations >= 0 && o.density_smoothing_iterations <= 1000,
            "density_smoothing_iterations", "in [0, 1000]", o.density_smoothing_iterations);
    require(o.area_steps >= 1 && o.area_steps <= 1000, "area_steps", "in [1, 1000]", o.area_steps);
    require(o.area_iterations_per_step >= 1 && o.area_iterations_per_step <= 1000,
            "area_iterations_per_step", "in [1, 1000]", o.area_iterations_per_step);
    require(o.angle_iterations >= 0 && o.angle_iterations <= 1000, "angle_iterations",
            "in [0, 1000]", o.angle_iterations);
    require(o.regularization_rounds >= 1 && o.regularization_rounds <= 20, "regularization_rounds",
            "in [1, 20]", o.regularization_rounds);
    require(std::isfinite(o.patch_lifetime_factor) && o.patch_lifetime_factor > 0.0 &&
                o.patch_lifetime_factor <= 10.0,
            "patch_lifetime_factor", "in (0, 10]", o.patch_lifetime_factor);
}

}  // namespace esr
