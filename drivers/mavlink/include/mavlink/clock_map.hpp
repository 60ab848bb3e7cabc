#pragma once
/// The autopilot's clock on ours. A message stamped t by the autopilot
/// arrives at a on our clock, a = t + offset + delay with delay ≥ 0: the
/// smallest a − t seen (the least delayed message's) is the offset to within
/// that message's delay. Taken over a sliding window, so that the two clocks'
/// drift is followed; a sender's clock that steps back (a reboot: by more than
/// a reordered datagram would), or whose offset jumps up by more than any
/// delay would, restarts it.
///
/// Nothing is assumed of either clock's epoch: the autopilot's may be ahead of
/// ours or behind it by any amount. A sender's counter that wraps (MAVLink's
/// time_boot_ms: 2^32 ms, 49.7 days) is unwrapped first: a step back across
/// the wrap that matches the time passed since its last message is a wrap,
/// any other step back a reboot.

#include <cstdint>
#include <deque>

namespace mavlink {

class ClockMap {
 public:
  /// window_s: how long the smallest offset is kept; jump_s: an offset this much
  /// above the smallest means the sender's clock went back, and starts anew;
  /// wrap_ns: the period of the sender's counter (0: it does not wrap);
  /// back_s: a stamp this much before the last one means the same.
  explicit ClockMap(double window_s = 10.0, double jump_s = 1.0, int64_t wrap_ns = 0,
                    double back_s = 0.1)
      : window_ns_(static_cast<int64_t>(window_s * 1e9)),
        jump_ns_(static_cast<int64_t>(jump_s * 1e9)),
        back_ns_(static_cast<int64_t>(back_s * 1e9)),
        wrap_ns_(wrap_ns) {}

  /// Notes a message stamped `remote_ns` by the sender that arrived at `arrival_ns`
  /// (ours) and returns its stamp on our clock: never later than its arrival.
  /// Precondition: 0 ≤ remote_ns < wrap_ns when the counter wraps.
  int64_t map(int64_t remote_ns, int64_t arrival_ns);
  bool empty() const { return window_.empty(); }

 private:
  /// `remote_ns` continued past the counter's wraps seen so far.
  int64_t unwrap(int64_t remote_ns, int64_t arrival_ns);

  struct Seen {
    int64_t arrival, offset;
  };
  int64_t window_ns_, jump_ns_, back_ns_, wrap_ns_;
  std::deque<Seen> window_;  // offsets increasing from the front: the front is the smallest
  int64_t wraps_ = 0;        // of the sender's counter
  int64_t last_remote_ = 0, last_arrival_ = 0;  // unwrapped; of the last message
};

/// MAVLink's time_boot_ms as a ClockMap's period: 2^32 ms [ns].
inline constexpr int64_t kBootMsWrapNs = (int64_t{1} << 32) * 1'000'000;

}  // namespace mavlink
