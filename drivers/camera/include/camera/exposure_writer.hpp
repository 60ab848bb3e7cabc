#pragma once
/// Exposure commands written to a camera off the caller's thread: setting a
/// control may wait on the device (a UVC camera's is a USB control transfer),
/// and the graph's thread never waits on a camera. The caller posts the
/// newest command and reads back what the device took; a command posted while
/// one is being written replaces any not yet started.

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace camera {

class ExposureWriter {
 public:
  /// Sets one control to a value; returns the value the device took, or
  /// nullopt with `error` saying why not (V4l2Controls::set_shutter, set_gain).
  using Setter = std::function<std::optional<double>(double value, std::string& error)>;

  /// What the device has taken so far.
  struct Applied {
    std::optional<double> shutter_s, gain;  ///< the last values set; nullopt: none yet
    uint64_t commands = 0;                  ///< commands written (one or both controls set)
  };

  ExposureWriter(Setter set_shutter, Setter set_gain);
  ~ExposureWriter();  ///< finishes the write under way, drops one waiting
  ExposureWriter(const ExposureWriter&) = delete;
  ExposureWriter& operator=(const ExposureWriter&) = delete;

  /// Hands over a command; never waits for the device.
  void post(double shutter_s, double gain);
  Applied applied() const;
  /// Problems met, each kind once ("shutter commands ignored: ..."), for the
  /// caller to tell; each returned once.
  std::vector<std::string> take_warnings();
  /// Waits until no command is waiting or being written (for tests and stop).
  void flush();

 private:
  void run();

  const Setter set_shutter_, set_gain_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<std::pair<double, double>> pending_;
  bool busy_ = false, stopping_ = false;
  bool shutter_warned_ = false, gain_warned_ = false;
  Applied applied_;
  std::vector<std::string> warnings_;
  std::thread thread_;  // last: started once the members above exist
};

}  // namespace camera
