#include <camera/exposure_writer.hpp>

namespace camera {

ExposureWriter::ExposureWriter(Setter set_shutter, Setter set_gain)
    : set_shutter_(std::move(set_shutter)),
      set_gain_(std::move(set_gain)),
      thread_([this] { run(); }) {}

ExposureWriter::~ExposureWriter() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void ExposureWriter::post(double shutter_s, double gain) {
  {
    std::lock_guard lock(mutex_);
    pending_ = std::pair(shutter_s, gain);
  }
  changed_.notify_all();
}

ExposureWriter::Applied ExposureWriter::applied() const {
  std::lock_guard lock(mutex_);
  return applied_;
}

std::vector<std::string> ExposureWriter::take_warnings() {
  std::lock_guard lock(mutex_);
  return std::move(warnings_);
}

void ExposureWriter::flush() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return !pending_ && !busy_; });
}

void ExposureWriter::run() {
  std::unique_lock lock(mutex_);
  while (true) {
    changed_.wait(lock, [&] { return stopping_ || pending_; });
    if (stopping_) return;
    const auto [shutter_s, gain] = *pending_;
    pending_.reset();
    busy_ = true;
    lock.unlock();
    std::string shutter_error, gain_error;
    const std::optional<double> shutter_set = set_shutter_(shutter_s, shutter_error);
    const std::optional<double> gain_set = set_gain_(gain, gain_error);
    lock.lock();
    busy_ = false;
    if (shutter_set) applied_.shutter_s = shutter_set;
    if (gain_set) applied_.gain = gain_set;
    if (shutter_set || gain_set) ++applied_.commands;
    if (!shutter_set && !shutter_warned_) {
      shutter_warned_ = true;
      warnings_.push_back("shutter commands ignored: " + shutter_error);
    }
    if (!gain_set && !gain_warned_) {
      gain_warned_ = true;
      warnings_.push_back("gain commands ignored: " + gain_error);
    }
    changed_.notify_all();
  }
}

}  // namespace camera
