#pragma once
// A first-order low-pass filter: plain C++, no framework types.

#include <cmath>
#include <numbers>

namespace tutorial {

/// y' = (x − y) / τ with τ = 1 / (2π f_c), discretised exactly for a step of
/// length dt with x held constant: y += (1 − e^(−dt/τ)) (x − y). Exact for any
/// dt, so the filter does not care at what rate it is fed.
class LowpassFilter {
 public:
  /// Precondition: cutoff_hz > 0.
  explicit LowpassFilter(double cutoff_hz) : tau_(1.0 / (2.0 * std::numbers::pi * cutoff_hz)) {}

  /// Filters sample `x` taken `dt` seconds after the previous one. The first
  /// sample initialises the output.
  double step(double x, double dt) {
    if (!initialised_) {
      y_ = x;
      initialised_ = true;
    } else if (dt > 0) {
      y_ += (1.0 - std::exp(-dt / tau_)) * (x - y_);
    }
    return y_;
  }
  double value() const { return y_; }

 private:
  double tau_;
  double y_ = 0;
  bool initialised_ = false;
};

}  // namespace tutorial
