#include <sim_camera/exposure_model.hpp>
#include <sim_camera/fast_random.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sim_camera {

std::optional<std::string> SensorModel::check() const {
  if (!(response > 0) || !std::isfinite(response))
    return "the radiometric constant must be positive";
  if (!(full_well_e >= 255) || !std::isfinite(full_well_e))
    return "the full well must hold at least 255 electrons";
  if (!(read_noise_e >= 0) || !std::isfinite(read_noise_e))
    return "the read noise must be zero or positive";
  return std::nullopt;
}

double SensorModel::variance_dn(double mean_dn) const {
  const double e = electrons_per_dn();
  return std::max(mean_dn, 0.0) / e + (read_noise_e / e) * (read_noise_e / e);
}

double SensorModel::shutter_for(double grey_dn, double irradiance_reflectance, double gain) const {
  return grey_dn / (response * irradiance_reflectance * gain);
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void expose(
    std::span<const float> irradiance_reflectance, const SensorModel& sensor,
            const Exposure& exposure, uint64_t seed, std::span<uint8_t> out) {
  if (out.size() != irradiance_reflectance.size())
    throw std::invalid_argument("expose: sizes differ");
  const float scale = static_cast<float>(sensor.response * exposure.shutter_s * exposure.gain);
  const size_t n = out.size();
  const float* in = irradiance_reflectance.data();
  uint8_t* o = out.data();
  if (!sensor.noise) {
    for (size_t i = 0; i < n; ++i)
      o[i] = static_cast<uint8_t>(std::clamp(scale * in[i] + 0.5f, 0.0f, 255.0f));
    return;
  }
  const float inv_e = static_cast<float>(1.0 / sensor.electrons_per_dn());
  const float read = static_cast<float>(sensor.read_noise_e / sensor.electrons_per_dn());
  const float read_var = read * read;
  FastRandom16 rng(seed);
  // Noise drawn a block at a time, so that both loops vectorise.
  constexpr size_t kBlock = 1024;
  alignas(32) float noise[kBlock];
  for (size_t start = 0; start < n; start += kBlock) {
    const size_t m = std::min(kBlock, n - start);
    rng.normals(noise, static_cast<int>((m + FastRandom16::kLanes - 1) / FastRandom16::kLanes *
                                       FastRandom16::kLanes));
    const float* x = in + start;
    uint8_t* y = o + start;
    for (size_t i = 0; i < m; ++i) {
      const float mean = std::max(scale * x[i], 0.0f);
      const float value = mean + std::sqrt(mean * inv_e + read_var) * noise[i] + 0.5f;
      y[i] = static_cast<uint8_t>(std::min(std::max(value, 0.0f), 255.0f));
    }
  }
}

}  // namespace sim_camera
