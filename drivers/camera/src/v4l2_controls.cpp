#include <camera/v4l2_controls.hpp>

#include <libv4l2.h>
#include <linux/videodev2.h>

#include <fcntl.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

namespace camera {

int32_t control_value(double physical, double units_per_physical, const ControlRange& range) {
  const double step = std::max(range.step, 1);
  const double wanted = physical * units_per_physical;
  if (!(wanted > range.minimum)) return range.minimum;  // also NaN
  const double steps = std::round((wanted - range.minimum) / step);
  const double value = range.minimum + steps * step;
  if (value >= range.maximum) return range.maximum;
  return static_cast<int32_t>(value);
}

std::unique_ptr<V4l2Controls> V4l2Controls::open(const std::string& device, std::string& error) {
  const int fd = v4l2_open(device.c_str(), O_RDWR | O_NONBLOCK);
  if (fd < 0) {
    // libv4l2 asks the device what it is as it opens it.
    error = device + (errno == ENOTTY ? std::string(": not a V4L2 device")
                                      : ": " + std::string(std::strerror(errno)));
    return nullptr;
  }
  v4l2_capability cap{};
  if (v4l2_ioctl(fd, VIDIOC_QUERYCAP, &cap) < 0) {
    error = device + ": not a V4L2 device (VIDIOC_QUERYCAP: " + std::strerror(errno) + ")";
    v4l2_close(fd);
    return nullptr;
  }
  std::unique_ptr<V4l2Controls> controls(new V4l2Controls(fd, device));
  controls->exposure_ = controls->query(V4L2_CID_EXPOSURE_ABSOLUTE);
  controls->gain_ = controls->query(V4L2_CID_GAIN);
  controls->has_auto_exposure_ = controls->query(V4L2_CID_EXPOSURE_AUTO).has_value();
  return controls;
}

V4l2Controls::~V4l2Controls() {
  if (fd_ >= 0) v4l2_close(fd_);
}

std::optional<ControlRange> V4l2Controls::query(uint32_t id) const {
  v4l2_queryctrl q{};
  q.id = id;
  if (v4l2_ioctl(fd_, VIDIOC_QUERYCTRL, &q) < 0 || (q.flags & V4L2_CTRL_FLAG_DISABLED))
    return std::nullopt;
  return ControlRange{
      .minimum = q.minimum, .maximum = q.maximum, .step = q.step, .default_value = q.default_value};
}

bool V4l2Controls::set(uint32_t id, int32_t value, std::string& error) {
  v4l2_control c{};
  c.id = id;
  c.value = value;
  if (v4l2_ioctl(fd_, VIDIOC_S_CTRL, &c) == 0) return true;
  error = device_ + ": VIDIOC_S_CTRL: " + std::strerror(errno);
  return false;
}

std::optional<double> V4l2Controls::set_shutter(double shutter_s, std::string& error) {
  if (!exposure_) {
    error = device_ + " has no control exposure_time_absolute (V4L2_CID_EXPOSURE_ABSOLUTE)";
    return std::nullopt;
  }
  if (has_auto_exposure_ && !manual_set_) {
    if (!set(V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_MANUAL, error)) return std::nullopt;
    manual_set_ = true;
  }
  const int32_t value = control_value(shutter_s, 1 / kExposureUnit_s, *exposure_);
  if (!set(V4L2_CID_EXPOSURE_ABSOLUTE, value, error)) return std::nullopt;
  return value * kExposureUnit_s;
}

std::optional<double> V4l2Controls::set_gain(double gain, double unity_gain, std::string& error) {
  if (!gain_) {
    error = device_ + " has no control gain (V4L2_CID_GAIN)";
    return std::nullopt;
  }
  const double unity = unity_gain > 0 ? unity_gain : gain_->default_value;
  if (!(unity > 0)) {
    error = device_ + ": the gain control's default is " + std::to_string(gain_->default_value) +
            ": give the value of unity gain (v4l2_unity_gain)";
    return std::nullopt;
  }
  const int32_t value = control_value(gain, unity, *gain_);
  if (!set(V4L2_CID_GAIN, value, error)) return std::nullopt;
  return value / unity;
}

}  // namespace camera
