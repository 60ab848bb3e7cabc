#include <camera/frame_queue.hpp>

#include <cstdio>
#include <cstdlib>

namespace camera {

FrameQueue::FrameQueue(size_t capacity, WhenFull when_full)
    : capacity_(capacity), when_full_(when_full) {
  if (capacity_ == 0) {
    std::fprintf(stderr, "%s:%d: FrameQueue: capacity 0\n", __FILE__, __LINE__);
    std::abort();
  }
}

bool FrameQueue::push(CapturedFrame frame) {
  std::unique_lock lock(mutex_);
  if (when_full_ == WhenFull::kWait)
    changed_.wait(lock, [&] { return closed_ || frames_.size() < capacity_; });
  if (closed_) return false;
  if (frames_.size() == capacity_) {
    frames_.pop_front();
    ++dropped_;
  }
  frames_.push_back(std::move(frame));
  lock.unlock();
  changed_.notify_all();
  return true;
}

std::optional<CapturedFrame> FrameQueue::pop() {
  return pop_wait(std::chrono::nanoseconds::zero());
}

std::optional<CapturedFrame> FrameQueue::pop_wait(std::chrono::nanoseconds timeout) {
  std::unique_lock lock(mutex_);
  if (timeout > std::chrono::nanoseconds::zero())
    changed_.wait_for(lock, timeout, [&] { return closed_ || !frames_.empty(); });
  if (frames_.empty()) return std::nullopt;
  CapturedFrame frame = std::move(frames_.front());
  frames_.pop_front();
  lock.unlock();
  changed_.notify_all();
  return frame;
}

void FrameQueue::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

size_t FrameQueue::size() const {
  std::lock_guard lock(mutex_);
  return frames_.size();
}

uint64_t FrameQueue::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

}  // namespace camera
