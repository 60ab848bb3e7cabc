#pragma once
/// A V4L2 camera's exposure time and gain, set through libv4l2 while a
/// pipeline (v4l2src) streams from the same device: V4L2 lets any open file
/// handle of a device set its controls.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace camera {

/// What VIDIOC_QUERYCTRL says of an integer control.
struct ControlRange {
  int32_t minimum = 0, maximum = 0, step = 1, default_value = 0;
};

/// The control value nearest to `physical × units_per_physical` that the
/// range allows: clamped to [minimum, maximum], on the grid minimum + k·step.
/// Precondition: minimum <= maximum, step >= 1 (a step of 0 is taken as 1).
int32_t control_value(double physical, double units_per_physical, const ControlRange& range);

class V4l2Controls {
 public:
  /// V4L2_CID_EXPOSURE_ABSOLUTE counts in units of 100 µs.
  static constexpr double kExposureUnit_s = 100e-6;

  /// Opens `device` (v4l2_open) and looks up its exposure and gain controls;
  /// nullptr with `error` naming the device when it cannot be opened or is
  /// not a V4L2 capture device. A device without the controls opens.
  static std::unique_ptr<V4l2Controls> open(const std::string& device, std::string& error);
  ~V4l2Controls();
  V4l2Controls(const V4l2Controls&) = delete;
  V4l2Controls& operator=(const V4l2Controls&) = delete;

  const std::string& device() const { return device_; }
  bool has_exposure() const { return exposure_.has_value(); }
  bool has_gain() const { return gain_.has_value(); }

  /// Sets the exposure time (manual exposure first, where the device has
  /// V4L2_CID_EXPOSURE_AUTO); returns the time set [s] (rounded to the
  /// device's units and clamped to its range), or nullopt with `error`.
  std::optional<double> set_shutter(double shutter_s, std::string& error);
  /// Sets V4L2_CID_GAIN to gain × unity_gain, where `unity_gain` is the
  /// control's value for a gain factor of 1 (≤ 0: the control's default
  /// value); returns the factor set, or nullopt with `error`.
  std::optional<double> set_gain(double gain, double unity_gain, std::string& error);

 private:
  V4l2Controls(int fd, std::string device) : fd_(fd), device_(std::move(device)) {}
  std::optional<ControlRange> query(uint32_t id) const;
  bool set(uint32_t id, int32_t value, std::string& error);

  int fd_ = -1;
  std::string device_;
  std::optional<ControlRange> exposure_, gain_;
  bool has_auto_exposure_ = false, manual_set_ = false;
};

}  // namespace camera
