// esr/surface/fidelity.h: the fidelity tests E_smth (Eq. 1) and E_dist (Eq. 2) of paper §2.2, with the
// inequalities the right way round (docs/DESIGN.md#fidelity): a face of M is admissible when its
// normal is close to the surface normals at its corners and those normals are close to each other.
#pragma once

#include "esr/core/mesh.h"
#include "esr/core/options.h"

#include <cmath>
#include <cstddef>

namespace esr {

struct FidelityThresholds {
    // defaults are RemeshOptions' (one source): theta_smth 54 deg, theta_dist 72 deg
    double theta_smoothness_rad = RemeshOptions{}.smoothness_angle_rad;
    double theta_distance_rad = RemeshOptions{}.distance_angle_rad;
    double cos_smoothness = std::cos(theta_smoothness_rad);
    double cos_distance = std::cos(theta_distance_rad);

    static FidelityThresholds from_angles(double smoothness_rad, double distance_rad)
    {
        FidelityThresholds t;
        t.theta_smoothness_rad = smoothness_rad;
        t.theta_distance_rad = distance_rad;
        t.cos_smoothness = std::cos(smoothness_rad);
        t.cos_distance = std::cos(distance_rad);
        return t;
    }
};

/// A candidate face of M: its corner positions and the original surface's unit normals there
/// (sector normals at feature vertices, on the side of the face).
struct FaceSample {
    Vec3 x[3];
    Vec3 n[3];
};

/// min_i <N_f, N_i> >= cos theta_smth, min_i <N_i, N_i+1> >= cos theta_dist, and the face is
/// not degenerate (|cross| > min_twice_area). Relative thresholds: the caller passes
/// min_twice_area scaled to its local edge length.
bool is_admissible(const FaceSample& face, const FidelityThresholds& t, double min_twice_area);

/// err(f), the fidelity error: the larger of the two ratios (largest angle / its threshold) of
/// Eq. 1 and 2, so admissible => err <= 1 (docs/DESIGN.md#fidelity).
/// A degenerate face has an infinite error.
double fidelity_error(const FaceSample& face, const FidelityThresholds& t);

/// The predicate over a set of faces: all admissible.
template <class Range>
bool all_admissible(const Range& faces, const FidelityThresholds& t, double min_twice_area)
{
    for (const FaceSample& f : faces)
        if (!is_admissible(f, t, min_twice_area)) return false;
    return true;
}

}  // namespace esr
