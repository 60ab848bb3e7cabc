#include <camera/clock_offset.hpp>

#include <cstdio>
#include <cstdlib>
#include <limits>

namespace camera {

ClockOffset measure_clock_offset(const std::function<int64_t()>& reference,
                                 const std::function<int64_t()>& other, int samples) {
  if (samples < 1) {
    std::fprintf(stderr, "%s:%d: measure_clock_offset: %d samples\n", __FILE__, __LINE__, samples);
    std::abort();
  }
  ClockOffset best{
      .offset_ns = 0, .uncertainty_ns = std::numeric_limits<int64_t>::max(), .samples = samples};
  for (int i = 0; i < samples; ++i) {
    const int64_t before = reference();
    const int64_t read = other();
    const int64_t after = reference();
    const int64_t bound = (after - before + 1) / 2;  // rounded up: a bound
    if (bound < best.uncertainty_ns) {
      best.uncertainty_ns = bound;
      best.offset_ns = before + (after - before) / 2 - read;
    }
  }
  return best;
}

}  // namespace camera
