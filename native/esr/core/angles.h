// esr/core/angles.h: angles between vectors and in triangles, the one place that evaluates atan2.
// Angles come from atan2(|a x b|, a . b), accurate near 0 and pi where acos is not. They are the
// remesher's most frequent computation (about 1 in 8 of the cow's CPU samples went to libm's
// atan2), hence an inline atan2 of the same accuracy (docs/DESIGN.md#speed).
#pragma once

#include "esr/core/mesh.h"
#include "esr/core/units.h"

#include <cmath>

namespace esr {

/// atan2(y, x) within 2 ulp of libm's (tests Angles.* in metrics_test.cpp), with the same
/// results at zeros, infinities and NaN. Cephes' atan: the ratio t of the smaller to the larger
/// magnitude, reduced to |t| <= 0.42 by atan t = pi/4 + atan((t - 1)/(t + 1)) above 0.66, then a
/// (4, 5) rational in t^2. About 1.5 times as fast as libm's here (30 against 45 ns a call).
inline double fast_atan2(double y, double x)
{
    const double ax = std::fabs(x), ay = std::fabs(y);
    const double hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
    if (!(hi > 0.0) || std::isinf(hi)) return std::atan2(y, x);  // zeros, infinities, NaN
    double t = lo / hi;  // in [0, 1]
    double base = 0.0, more_bits = 0.0;
    if (t > 0.66) {
        t = (lo - hi) / (lo + hi);
        base = M_PI_4;
        more_bits = 0.5 * 6.123233995736765886130e-17;  // pi/4's next 53 bits (Cephes MOREBITS/2)
    }
    const double z = t * t;
    const double p = (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z - 7.500855792314704667340e1) * z -
                      1.228866684490136173410e2) * z - 6.485021904942025371773e1;
    const double q = ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z + 4.328810604912902668951e2) * z +
                      4.853903996359136964868e2) * z + 1.945506571482613964425e2;
    double r = base + (t * (z * p / q) + t + more_bits);  // atan(lo / hi) in [0, pi/4]
    if (ay > ax) r = M_PI_2 - r;
    if (std::signbit(x)) r = M_PI - r;
    return std::copysign(r, y);
}

/// The angle between a and b in [0, pi] (0 if either is zero).
inline double angle_between(const Vec3& a, const Vec3& b) { return fast_atan2((a % b).norm(), a | b); }

/// The two sides (u, v) of triangle (a, b, c) at the corner opposite its shortest side, whose
/// angle is the triangle's smallest (ties in the order bc, ca, ab).
inline void smallest_corner_sides(const Vec3& a, const Vec3& b, const Vec3& c, Vec3& u, Vec3& v)
{
    const double ab = (b - a).sqrnorm(), bc = (c - b).sqrnorm(), ca = (a - c).sqrnorm();
    if (bc <= ab && bc <= ca) u = b - a, v = c - a;
    else if (ca <= ab && ca <= bc) u = c - b, v = a - b;
    else u = a - c, v = b - c;
}

/// The smallest interior angle of triangle (a, b, c), radians: the angle opposite the shortest
/// side (law of sines), so one atan2 and not three.
inline double min_triangle_angle(const Vec3& a, const Vec3& b, const Vec3& c)
{
    Vec3 u, v;
    smallest_corner_sides(a, b, c, u, v);
    return angle_between(u, v);
}

/// tan of the smallest interior angle of (a, b, c), which orders triangles as
/// min_triangle_angle does (the smallest angle is at most 60 deg, where tan increases) for a
/// division instead of an atan2: for comparisons, where most of the remesher's angles go. 0 for a
/// degenerate triangle.
inline double min_angle_tan(const Vec3& a, const Vec3& b, const Vec3& c)
{
    Vec3 u, v;
    smallest_corner_sides(a, b, c, u, v);
    const double dot = u | v;
    return dot > 0.0 ? (u % v).norm() / dot : 0.0;
}

/// The min_angle_tan of a smallest angle of x radians: infinite from 90 deg on, which no
/// smallest angle reaches, so that "below x" holds for every triangle.
inline double min_angle_tan_bound(double x) { return x >= M_PI_2 ? HUGE_VAL : x > 0.0 ? std::tan(x) : 0.0; }

}  // namespace esr
