#pragma once
/// Angles of the landing system: radians in code (DESIGN.md), degrees only at
/// its edges (parameters named `_deg`, reports, CSV). Header-only, so that the
/// plain algorithm libraries use it without linking anything.

#include <cmath>
#include <numbers>

namespace landing {

/// One degree [rad]: `x * kDeg` is x degrees in radians, `a / kDeg` the angle a
/// in degrees.
inline constexpr double kDeg = std::numbers::pi / 180;

/// The angle `a` [rad] wrapped into (−π, π]. Exact: std::remainder rounds
/// nothing, so wrap_angle(a + 2π k) differs from wrap_angle(a) only by the
/// rounding of a + 2π k itself.
inline double wrap_angle(double a) {
  a = std::remainder(a, 2 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2 * std::numbers::pi : a;
}

}  // namespace landing
