#pragma once
/// Time in alight: one integer count of nanoseconds of the run's clock.
///
/// With the `sim` clock that is virtual time from the start of the run; with the
/// `realtime` clock it is CLOCK_MONOTONIC. Stages never read the system clock
/// themselves: they ask their Context, so the same stage runs under both clocks.

#include <chrono>
#include <cmath>
#include <compare>
#include <cstdint>

namespace alight {

using Duration = std::chrono::nanoseconds;

/// A point in time of the run's clock.
struct Time {
  int64_t ns = 0;

  static constexpr Time from_ns(int64_t ns) { return Time{ns}; }
  static Time from_seconds(double s) { return Time{static_cast<int64_t>(std::llround(s * 1e9))}; }
  constexpr double seconds() const { return static_cast<double>(ns) * 1e-9; }

  friend constexpr auto operator<=>(Time, Time) = default;
  friend constexpr Time operator+(Time t, Duration d) { return Time{t.ns + d.count()}; }
  friend constexpr Time operator-(Time t, Duration d) { return Time{t.ns - d.count()}; }
  friend constexpr Duration operator-(Time a, Time b) { return Duration{a.ns - b.ns}; }
};

/// Seconds as a double, for arithmetic in stages: `seconds(ctx.now() - last)`.
constexpr double seconds(Duration d) { return static_cast<double>(d.count()) * 1e-9; }

/// A Duration from seconds (rounded to the nearest nanosecond).
inline Duration from_seconds(double s) { return Duration{static_cast<int64_t>(std::llround(s * 1e9))}; }

}  // namespace alight
