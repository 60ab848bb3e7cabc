#pragma once
/// A stepper-motor pan/tilt unit (the paper's: ±180° pan, 111° tilt, 300 °/s,
/// 0.051° resolution). Angles as landing::R_b_c defines them: pan about body z
/// (0 forward, positive to the right), tilt 0 forward, +90° straight down.
///
/// A command issued at t takes effect at t + latency (serial link and
/// controller). Its angles are rounded to whole motor steps and clamped to the
/// mechanical range; each axis then moves time-optimally under its acceleration
/// and rate limits and stops exactly on the step (docs/sim.md). The unit reports
/// its step count: the measured angle is a whole number of steps.
///
///     sim::PtuModel ptu(sim::PtuParams{}, 0.0, sim::deg_to_rad(45));
///     ptu.command(t, pan, tilt);
///     ptu.advance(t + 0.01);
///     ptu.measured_pan(), ptu.tilt_rate() ...

#include <sim/units.hpp>

#include <array>
#include <cstddef>

namespace sim {

struct PtuParams {
  double pan_min = -kPi, pan_max = kPi;                          ///< mechanical pan range [rad]
  double tilt_min = deg_to_rad(-15), tilt_max = deg_to_rad(96);  ///< mechanical tilt range [rad]
  double max_rate = deg_to_rad(300);                             ///< [rad/s]
  double max_accel = deg_to_rad(3000);                           ///< [rad/s²]
  double resolution = deg_to_rad(0.051);                         ///< one motor step [rad]
  double latency = 0.02;                                         ///< command to motion [s]
  double substep = 0.0005;                                       ///< integration step [s]
};

/// One axis: where it is, how fast it moves, where it goes.
struct PtuAxis {
  double position = 0;  ///< [rad]
  double velocity = 0;  ///< [rad/s]
  double target = 0;    ///< a whole number of steps inside the range [rad]
};

class PtuModel {
 public:
  /// Starts at rest at (pan, tilt), rounded to steps and clamped to the range.
  /// Precondition: ranges non-empty, rate, acceleration, resolution, substep > 0, latency ≥ 0.
  PtuModel(const PtuParams& params, double pan, double tilt);

  /// A command issued at time t [s] (not before the last one). If more than
  /// the queue holds are in flight, the oldest pending one is dropped.
  void command(double t, double pan, double tilt);
  /// Integrates the motion up to time t [s] (no-op if t is not later than now).
  void advance(double t);

  double time() const { return t_; }
  const PtuAxis& pan() const { return pan_; }
  const PtuAxis& tilt() const { return tilt_; }
  /// The angles as the unit reports them: whole steps [rad].
  double measured_pan() const { return quantise(pan_.position); }
  double measured_tilt() const { return quantise(tilt_.position); }
  double pan_rate() const { return pan_.velocity; }
  double tilt_rate() const { return tilt_.velocity; }
  const PtuParams& params() const { return params_; }
  /// Commands dropped because too many were in flight.
  size_t dropped() const { return dropped_; }

  /// `angle` rounded to a whole step inside [lo, hi].
  double to_step(double angle, double lo, double hi) const;

 private:
  struct Pending {
    double at = 0, pan = 0, tilt = 0;
  };
  double quantise(double a) const;
  void move(PtuAxis& axis, double h, double lo, double hi) const;

  PtuParams params_;
  PtuAxis pan_, tilt_;
  double t_ = 0;
  static constexpr size_t kQueue = 32;
  std::array<Pending, kQueue> queue_{};
  size_t head_ = 0, count_ = 0, dropped_ = 0;
};

}  // namespace sim
