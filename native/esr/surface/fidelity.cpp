#include "esr/surface/fidelity.h"

#include "esr/core/angles.h"

#include <algorithm>
#include <limits>

namespace esr {

bool is_admissible(const FaceSample& f, const FidelityThresholds& t, double min_twice_area)
{
    const Vec3 cross = (f.x[1] - f.x[0]) % (f.x[2] - f.x[0]);
    const double twice_area = cross.norm();
    if (!(twice_area > min_twice_area)) return false;
    const Vec3 nf = cross / twice_area;
    for (int i = 0; i < 3; ++i) {
        if ((nf | f.n[i]) < t.cos_smoothness) return false;          // Eq. 1
        if ((f.n[i] | f.n[(i + 1) % 3]) < t.cos_distance) return false;  // Eq. 2
    }
    return true;
}

double fidelity_error(const FaceSample& f, const FidelityThresholds& t)
{
    const Vec3 cross = (f.x[1] - f.x[0]) % (f.x[2] - f.x[0]);
    const double twice_area = cross.norm();
    if (!(twice_area > 0.0)) return std::numeric_limits<double>::infinity();
    const Vec3 nf = cross / twice_area;
    double smooth = 0.0, distance = 0.0;
    for (int i = 0; i < 3; ++i) {
        smooth = std::max(smooth, angle_between(nf, f.n[i]));
        distance = std::max(distance, angle_between(f.n[i], f.n[(i + 1) % 3]));
    }
    return std::max(smooth / t.theta_smoothness_rad, distance / t.theta_distance_rad);
}

}  // namespace esr
