#pragma once
/// Constants and unit conversions of the simulated world. The models work in SI
/// units and radians; parameters in a graph file carry their unit in their name
/// (km/h, deg, deg/√h, mg, ...) and are converted here, once, when a stage starts.

#include <landing/angles.hpp>

#include <numbers>

namespace sim {

inline constexpr double kPi = std::numbers::pi;
/// Standard gravity [m/s²] (flat, non-rotating Earth: the world's gravity field).
inline constexpr double kGravity = 9.80665;
/// Air density of the ISA standard atmosphere at sea level [kg/m³].
inline constexpr double kAirDensity = 1.225;
/// Earth rotation rate [rad/s] (WGS-84).
inline constexpr double kEarthRate = 7.2921151467e-5;

inline constexpr double deg_to_rad(double deg) {
  return deg * landing::kDeg;
}
inline constexpr double rad_to_deg(double rad) {
  return rad * (180.0 / kPi);
}
/// km/h → m/s.
inline constexpr double kmh_to_mps(double kmh) {
  return kmh / 3.6;
}
inline constexpr double mps_to_kmh(double mps) {
  return mps * 3.6;
}
inline constexpr double feet_to_m(double ft) {
  return ft * 0.3048;
}
inline constexpr double m_to_feet(double m) {
  return m / 0.3048;
}

/// Angle random walk deg/√h → rad/√s (= rad/s/√Hz, a gyro noise density).
inline constexpr double deg_per_root_hour_to_si(double v) {
  return deg_to_rad(v) / 60.0;
}
/// deg/h → rad/s (a gyro bias).
inline constexpr double deg_per_hour_to_si(double v) {
  return deg_to_rad(v) / 3600.0;
}
/// Rate random walk deg/h/√h → rad/s/√s (a gyro bias random walk).
inline constexpr double deg_per_hour_root_hour_to_si(double v) {
  return deg_to_rad(v) / 3600.0 / 60.0;
}
/// Velocity random walk m/s/√h → m/s²/√Hz (an accelerometer noise density).
inline constexpr double mps_per_root_hour_to_si(double v) {
  return v / 60.0;
}
/// Milli-g → m/s².
inline constexpr double milli_g_to_si(double v) {
  return v * 1e-3 * kGravity;
}
/// mg/√h → m/s²/√s (an accelerometer bias random walk).
inline constexpr double milli_g_per_root_hour_to_si(double v) {
  return milli_g_to_si(v) / 60.0;
}

using landing::wrap_angle;

}  // namespace sim
