#pragma once
/// The offset between two clocks, measured by reading one between two reads of
/// the other (the way NTP and PTP estimate an offset from a round trip).
///
/// For each sample i: a_i = reference(), b_i = other(), c_i = reference().
/// Then, if `other` was read at some instant within [a_i, c_i],
///     offset = reference − other ∈ [a_i − b_i, c_i − b_i],
/// and the estimate (a_i + c_i)/2 − b_i is wrong by at most (c_i − a_i)/2.
/// Of all samples the one with the narrowest bracket is kept: preemption
/// between two reads widens a bracket but cannot hide in a narrow one.

#include <cstdint>
#include <functional>

namespace camera {

struct ClockOffset {
  int64_t offset_ns = 0;       ///< reference time − other time [ns]
  int64_t uncertainty_ns = 0;  ///< half the narrowest bracket: the bound on the error [ns]
  int samples = 0;
};

/// Precondition: samples >= 1; both clocks in nanoseconds.
ClockOffset measure_clock_offset(const std::function<int64_t()>& reference,
                                 const std::function<int64_t()>& other, int samples);

}  // namespace camera
