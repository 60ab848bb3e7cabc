#include <nav/prefilter.hpp>

#include <algorithm>

#include <cmath>
#include <numbers>

namespace nav {

Butterworth2::Butterworth2(double cutoff_hz, double sample_hz) {
  const double k =
      std::tan(std::numbers::pi * cutoff_hz / sample_hz);  // pre-warped analogue cutoff, normalised
  const double norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
  b0_ = k * k * norm;
  b1_ = 2 * b0_;
  b2_ = b0_;
  a1_ = 2 * (k * k - 1) * norm;
  a2_ = (1 - std::sqrt(2.0) * k + k * k) * norm;
}

Eigen::Vector3d Butterworth2::step(const Eigen::Vector3d& x) {
  if (!started_) {
    x1_ = x2_ = y1_ = y2_ = x;
    started_ = true;
    return x;
  }
  Eigen::Vector3d y = b0_ * x + b1_ * x1_ + b2_ * x2_ - a1_ * y1_ - a2_ * y2_;
  x2_ = x1_;
  x1_ = x;
  y2_ = y1_;
  y1_ = y;
  return y;
}

Eigen::Vector3d SpikeRejector::step(const Eigen::Vector3d& x) {
  window_[next_] = x;
  next_ = (next_ + 1) % kWindow;
  if (filled_ < kWindow) {
    ++filled_;
    return x;  // too few to tell a spike from the signal
  }
  Eigen::Vector3d median;
  for (int axis = 0; axis < 3; ++axis) {
    std::array<double, kWindow> v;
    for (int i = 0; i < kWindow; ++i) v[i] = window_[i][axis];
    std::nth_element(v.begin(), v.begin() + kWindow / 2, v.end());
    median[axis] = v[kWindow / 2];
  }
  if (((x - median).cwiseAbs().array() > threshold_).any()) {
    ++rejected_;
    return median;
  }
  return x;
}

}  // namespace nav
