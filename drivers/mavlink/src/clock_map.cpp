#include <mavlink/clock_map.hpp>

namespace mavlink {

int64_t ClockMap::map(int64_t remote_ns, int64_t arrival_ns) {
  const int64_t offset = arrival_ns - remote_ns;
  if (!window_.empty() && offset - window_.front().offset > jump_ns_) window_.clear();
  // A sliding-window minimum: an older offset no smaller than this one can never
  // be the smallest again.
  while (!window_.empty() && window_.back().offset >= offset) window_.pop_back();
  window_.push_back({arrival_ns, offset});
  while (window_.front().arrival < arrival_ns - window_ns_) window_.pop_front();
  return remote_ns + window_.front().offset;
}

}  // namespace mavlink
