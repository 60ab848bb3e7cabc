#pragma once
/// The paper's IMU prefilter: gyro (200 Hz) and accelerometer (66 Hz) outputs
/// are low-pass filtered at 25 Hz before the 50 Hz filter samples them, "to take
/// into account the information available between the filter samples".

#include <Eigen/Core>

#include <array>
#include <cstdint>

namespace nav {

/// Second-order Butterworth low-pass on a 3-vector, by the bilinear transform
/// with the cutoff pre-warped: H(s) = ω² / (s² + √2 ω s + ω²), ω = 2 f_c.
/// Unit gain at DC, −3 dB at f_c. The first sample initialises the state (no start-up transient).
class Butterworth2 {
 public:
  /// Precondition: 0 < cutoff_hz < sample_hz / 2.
  Butterworth2(double cutoff_hz, double sample_hz);
  Eigen::Vector3d step(const Eigen::Vector3d& x);
  const Eigen::Vector3d& value() const { return y1_; }
  bool started() const { return started_; }

 private:
  double b0_, b1_, b2_, a1_, a2_;
  Eigen::Vector3d x1_ = Eigen::Vector3d::Zero(), x2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d y1_ = Eigen::Vector3d::Zero(), y2_ = Eigen::Vector3d::Zero();
  bool started_ = false;
};

/// Beyond the paper: an IMU's single-sample spikes (a bit error on the bus, an
/// electrical glitch) taken out before the low-pass spreads them. A sample of
/// which one axis lies further than `threshold` from the median of the last
/// five samples (itself included) is replaced by that median; a real change
/// of the signal passes once it has lasted three samples. Preconditions:
/// threshold > 0; samples finite.
class SpikeRejector {
 public:
  explicit SpikeRejector(double threshold) : threshold_(threshold) {}
  Eigen::Vector3d step(const Eigen::Vector3d& x);
  uint64_t rejected() const { return rejected_; }

 private:
  static constexpr int kWindow = 5;
  double threshold_;
  std::array<Eigen::Vector3d, kWindow> window_{};
  int filled_ = 0, next_ = 0;
  uint64_t rejected_ = 0;
};

}  // namespace nav
