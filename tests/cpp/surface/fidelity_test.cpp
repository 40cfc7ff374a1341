#include "esr/surface/fidelity.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace esr;

namespace {
constexpr double kDeg = M_PI / 180.0;

// A flat face in z = 0 (normal +z) whose corner normals tilt by the given angles about x.
FaceSample tilted(double a0, double a1, double a2)
{
    FaceSample f;
    f.x[0] = Vec3(0, 0, 0);
    f.x[1] = Vec3(1, 0, 0);
    f.x[2] = Vec3(0, 1, 0);
    const double a[3] = {a0, a1, a2};
    for (int i = 0; i < 3; ++i) f.n[i] = Vec3(0, std::sin(a[i]), std::cos(a[i]));
    return f;
}
}  // namespace

TEST(Fidelity, SmoothnessThresholdIsTheAngleToTheFaceNormal)
{
    const auto t = FidelityThresholds::from_angles(20 * kDeg, 30 * kDeg);
    EXPECT_TRUE(is_admissible(tilted(19.9 * kDeg, 0, 0), t, 0.0));
    EXPECT_FALSE(is_admissible(tilted(20.1 * kDeg, 0, 0), t, 0.0));
    EXPECT_LT(fidelity_error(tilted(19.9 * kDeg, 0, 0), t), 1.0);
    EXPECT_GT(fidelity_error(tilted(20.1 * kDeg, 0, 0), t), 1.0);
}

TEST(Fidelity, DistanceThresholdIsTheAngleBetweenCornerNormals)
{
    // corner normals at +-15.1 degrees: each within 20 of N_f, but 30.2 apart
    const auto t = FidelityThresholds::from_angles(20 * kDeg, 30 * kDeg);
    EXPECT_TRUE(is_admissible(tilted(14.9 * kDeg, -14.9 * kDeg, 0), t, 0.0));
    EXPECT_FALSE(is_admissible(tilted(15.1 * kDeg, -15.1 * kDeg, 0), t, 0.0));
    EXPECT_NEAR(fidelity_error(tilted(15.0 * kDeg, -15.0 * kDeg, 0), t), 1.0, 1e-9);
}

TEST(Fidelity, DegenerateAndFlippedFacesAreInadmissible)
{
    const auto t = FidelityThresholds{};
    FaceSample f = tilted(0, 0, 0);
    EXPECT_TRUE(is_admissible(f, t, 1e-12));
    std::swap(f.x[1], f.x[2]);  // now facing -z, against its normals
    EXPECT_FALSE(is_admissible(f, t, 1e-12));
    FaceSample line = tilted(0, 0, 0);
    line.x[2] = Vec3(2, 0, 0);
    EXPECT_FALSE(is_admissible(line, t, 1e-12));
    EXPECT_TRUE(std::isinf(fidelity_error(line, t)));
    const double beyond = t.theta_smoothness_rad + 5 * kDeg;  // past the default theta_smth
    std::vector<FaceSample> set{tilted(0, 0, 0), tilted(beyond, 0, 0)};
    EXPECT_FALSE(all_admissible(set, t, 0.0));
    set.pop_back();
    EXPECT_TRUE(all_admissible(set, t, 0.0));
}
