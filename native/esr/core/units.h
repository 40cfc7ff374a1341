// esr/core/units.h: degrees and radians, the one conversion between them. The core works in
// radians; degrees are for people (the panel, the CLI's --feature-angle, tuning values, reports).
#pragma once

#include <cmath>

namespace esr {

/// `deg` degrees in radians, computed as deg x pi / 180.
inline constexpr double radians(double deg) { return deg * M_PI / 180.0; }
/// `rad` radians in degrees, computed as rad x (180 / pi).
inline constexpr double degrees(double rad) { return rad * (180.0 / M_PI); }

}  // namespace esr
