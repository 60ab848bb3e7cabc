#include <mavlink/clock_map.hpp>

namespace mavlink {

int64_t ClockMap::unwrap(int64_t remote_ns, int64_t arrival_ns) {
  int64_t unwrapped = remote_ns + wraps_ * wrap_ns_;
  if (wrap_ns_ > 0 && !window_.empty() && unwrapped < last_remote_) {
    // Forward across the wrap by about the time that passed: a wrap. (A
    // reordered datagram steps back a little, a reboot to near zero: both
    // leave the count as it is.)
    const int64_t across = unwrapped + wrap_ns_ - last_remote_;
    if (across <= arrival_ns - last_arrival_ + jump_ns_) {
      ++wraps_;
      unwrapped += wrap_ns_;
    }
  }
  last_remote_ = unwrapped;
  last_arrival_ = arrival_ns;
  return unwrapped;
}

int64_t ClockMap::map(int64_t remote_ns, int64_t arrival_ns) {
  const int64_t last = last_remote_;
  remote_ns = unwrap(remote_ns, arrival_ns);
  const int64_t offset = arrival_ns - remote_ns;
  if (!window_.empty() &&
      (remote_ns < last - back_ns_ || offset - window_.front().offset > jump_ns_))
    window_.clear();
  // A sliding-window minimum: an older offset no smaller than this one can never
  // be the smallest again.
  while (!window_.empty() && window_.back().offset >= offset) window_.pop_back();
  window_.push_back({arrival_ns, offset});
  while (window_.front().arrival < arrival_ns - window_ns_) window_.pop_front();
  return remote_ns + window_.front().offset;
}

}  // namespace mavlink
