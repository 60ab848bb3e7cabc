#pragma once
/// From scene light to 8-bit grey levels: the camera's radiometry, shot and
/// read noise, saturation and quantisation (docs/camera.md).
///
/// The renderer gives, per pixel, E·ρ: the irradiance of the surface seen
/// [W/m²] times its diffuse reflectance (a Lambertian surface's radiance is
/// E·ρ/π; the π is absorbed in the constant). The sensor turns it into
///
///     μ = k · E·ρ · t · g                     mean grey level [DN]
///     n_e = μ · e_DN                           electrons collected (e_DN = full_well / 255)
///     DN = round(μ + sqrt(μ / e_DN + (σ_read / e_DN)²) · N(0, 1)), clamped to [0, 255]
///
/// with t the shutter time [s], g the iris/gain factor (a light throughput: the
/// iris opening relative to its reference, so it scales the signal and the
/// photon count alike), k the radiometric constant. A white surface of
/// reflectance ρ_w under sun elevation e gets E = E_sun sin e + E_sky, so the
/// shutter that gives it grey level G is t = G / (k ρ_w E g) (shutter_for()).
/// Example with the defaults (k = 50, ρ_w = 0.8, E_sun = 1000, E_sky = 100 W/m²,
/// e = 45°, g = 1): E = 807 W/m², t = 4 ms → 129 DN; t = 5.9 ms → 190 DN.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace sim_camera {

/// The settings a frame is exposed with.
struct Exposure {
  double shutter_s = 0.004;  ///< [s]
  double gain = 1;           ///< iris/gain factor [1]
};

struct SensorModel {
  double response = 50;        ///< radiometric constant k [DN / (W/m² · s)] at gain 1
  double full_well_e = 10000;  ///< electrons at 255 DN [e⁻]
  double read_noise_e = 15;    ///< read noise [e⁻ rms]
  bool noise = true;           ///< false: the mean, only quantised

  /// What is wrong with the values, if anything.
  std::optional<std::string> check() const;
  double electrons_per_dn() const { return full_well_e / 255.0; }
  /// Mean grey level before saturation [DN] of a pixel seeing E·ρ [W/m²].
  double mean_dn(double irradiance_reflectance, const Exposure& exposure) const {
    return response * irradiance_reflectance * exposure.shutter_s * exposure.gain;
  }
  /// Noise variance [DN²] at a mean level below saturation: μ / e_DN + (σ_read / e_DN)²
  /// (quantisation adds 1/12 DN² more).
  double variance_dn(double mean_dn) const;
  /// The shutter time [s] that gives grey level `grey_dn` to a pixel seeing E·ρ at `gain`.
  double shutter_for(double grey_dn, double irradiance_reflectance, double gain = 1) const;
};

/// Exposes a frame: grey levels of `irradiance_reflectance` (E·ρ per pixel
/// [W/m²]) into `out` (same size). Noise is drawn from a generator seeded with
/// `seed`: the same seed gives the same frame.
void expose(std::span<const float> irradiance_reflectance, const SensorModel& sensor,
            const Exposure& exposure, uint64_t seed, std::span<uint8_t> out);

}  // namespace sim_camera
