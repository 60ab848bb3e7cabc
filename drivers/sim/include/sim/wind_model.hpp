#pragma once
/// Wind near the ground: a mean wind, Dryden turbulence with the low-altitude
/// length scales and intensities of MIL-F-8785C / MIL-HDBK-1797, and discrete
/// 1−cos gusts along the mean wind. docs/sim.md gives the equations.
///
///     sim::WindModel wind(sim::WindParams{.mean_speed = sim::kmh_to_mps(30),
///                                         .from_direction = sim::deg_to_rad(270),
///                                         .turbulence_w20 = sim::kmh_to_mps(30),
///                                         .gust_peak_speed = sim::kmh_to_mps(45)}, seed);
///     Eigen::Vector3d w_n = wind.step(dt, altitude_m, v_n);   // air velocity, NED [m/s]

#include <Eigen/Core>

#include <cstdint>
#include <random>

namespace sim {

struct WindParams {
  /// Mean wind speed [m/s] (uniform with height: the paper reports wind on ground).
  double mean_speed = 0;
  /// Meteorological direction the wind blows from, clockwise from north [rad]
  /// (π/2: an east wind, blowing towards the west).
  double from_direction = 0;
  /// W20, the wind speed at 20 ft (6.1 m) that sets the Dryden intensities
  /// (σ_w = 0.1·W20) [m/s]; 0 turns turbulence off.
  double turbulence_w20 = 0;
  /// Peak total wind speed in a discrete gust, as meteorological reports give it
  /// [m/s]; a gust adds (gust_peak_speed − mean_speed) along the mean wind.
  /// Not above mean_speed: no gusts.
  double gust_peak_speed = 0;
  double gust_duration = 3.0;   ///< length of one 1−cos gust [s]
  double gust_interval = 20.0;  ///< mean time between gust starts (Poisson arrivals) [s]
  /// Lowest speed of the vehicle through the air used to turn the turbulence's
  /// spatial scales into time scales (Taylor's frozen field) [m/s].
  double min_airspeed = 1.0;
};

/// Dryden low-altitude scales and intensities at height h (clamped to the
/// model's range, 10–1000 ft).
struct DrydenScales {
  double L_u = 0, L_v = 0, L_w = 0;              ///< length scales [m]
  double sigma_u = 0, sigma_v = 0, sigma_w = 0;  ///< intensities [m/s]
};
DrydenScales dryden_low_altitude(double altitude_m, double w20_mps);

class WindModel {
 public:
  /// Precondition: speeds, durations and intervals not negative.
  WindModel(const WindParams& params, uint64_t seed);

  /// Advances the wind by `dt` [s] for a vehicle at `altitude` above the ground
  /// [m] moving at `v_n` [m/s]; returns the air velocity at the vehicle, NED [m/s].
  const Eigen::Vector3d& step(double dt, double altitude, const Eigen::Vector3d& v_n);

  /// The wind now: mean + turbulence + gust, NED [m/s].
  const Eigen::Vector3d& wind_n() const { return wind_n_; }
  Eigen::Vector3d mean_n() const;
  /// Turbulence in wind axes: u along the mean wind, v to its right, w down [m/s].
  Eigen::Vector3d turbulence_uvw() const;
  /// Speed the current gust adds along the mean wind [m/s].
  double gust() const { return gust_; }
  double time() const { return t_; }
  const WindParams& params() const { return params_; }

 private:
  void update_gust();

  WindParams params_;
  std::mt19937_64 rng_, gust_rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double t_ = 0;
  double u_ = 0;                                       // first-order u state, unit variance
  Eigen::Vector2d v_state_ = Eigen::Vector2d::Zero();  // (z, ż) of the v filter, unit PSD input
  Eigen::Vector2d w_state_ = Eigen::Vector2d::Zero();
  double sigma_u_ = 0, sigma_v_ = 0, sigma_w_ = 0;
  double gust_ = 0, gust_start_ = 0, next_gust_ = 0;
  Eigen::Vector3d wind_n_ = Eigen::Vector3d::Zero();
};

}  // namespace sim
