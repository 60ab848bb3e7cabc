#pragma once
/// The autopilot's clock on ours. A message stamped t by the autopilot
/// arrives at a on our clock, a = t + offset + delay with delay ≥ 0: the
/// smallest a − t seen (the least delayed message's) is the offset to within
/// that message's delay. Taken over a sliding window, so that the two clocks'
/// drift is followed; a sender's clock that jumps back (a reboot) restarts it.

#include <cstdint>
#include <deque>

namespace mavlink {

class ClockMap {
 public:
  /// window_s: how long the smallest offset is kept; jump_s: an offset this much
  /// above the smallest means the sender's clock went back, and starts anew.
  explicit ClockMap(double window_s = 10.0, double jump_s = 1.0)
      : window_ns_(static_cast<int64_t>(window_s * 1e9)), jump_ns_(static_cast<int64_t>(jump_s * 1e9)) {}

  /// Notes a message stamped `remote_ns` by the sender that arrived at `arrival_ns`
  /// (ours) and returns its stamp on our clock: never later than its arrival.
  int64_t map(int64_t remote_ns, int64_t arrival_ns);
  bool empty() const { return window_.empty(); }

 private:
  struct Seen {
    int64_t arrival, offset;
  };
  int64_t window_ns_, jump_ns_;
  std::deque<Seen> window_;  // offsets increasing from the front: the front is the smallest
};

}  // namespace mavlink
