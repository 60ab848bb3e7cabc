#pragma once
/// The bounded hand-over of frames from a capture thread to the stage that
/// sends them. Either the oldest frame is dropped (and counted) when the
/// queue is full — a live camera never waits for the graph — or the producer
/// waits for room — a file played in lockstep with a simulated clock loses
/// nothing.

#include <camera/captured_frame.hpp>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

namespace camera {

class FrameQueue {
 public:
  enum class WhenFull { kDropOldest, kWait };

  /// Precondition: capacity >= 1.
  FrameQueue(size_t capacity, WhenFull when_full);

  /// Adds a frame. kDropOldest: never waits. kWait: waits for room; returns
  /// false (the frame not added) once the queue is closed.
  bool push(CapturedFrame frame);
  /// The oldest frame, or nullopt at once when there is none.
  std::optional<CapturedFrame> pop();
  /// The oldest frame, waiting up to `timeout` for one (nullopt: none came,
  /// or the queue was closed).
  std::optional<CapturedFrame> pop_wait(std::chrono::nanoseconds timeout);
  /// Wakes every waiter; pushes fail from now on.
  void close();

  size_t size() const;
  uint64_t dropped() const;  ///< frames dropped because the queue was full

 private:
  const size_t capacity_;
  const WhenFull when_full_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<CapturedFrame> frames_;
  uint64_t dropped_ = 0;
  bool closed_ = false;
};

}  // namespace camera
