#include <exposure/exposure_controller.hpp>

#include <algorithm>
#include <cmath>

namespace exposure {

std::optional<const char*> ExposureOptions::validate() const {
  if (!(low < target && target < high)) return "need low < target < high";
  if (!(k > 0 && k <= 1)) return "k must be in (0, 1]";
  if (!(max_step > 1)) return "max_step must exceed 1";
  if (!(min_shutter_s > 0 && min_shutter_s <= max_shutter_s))
    return "need 0 < min_shutter_s <= max_shutter_s";
  if (!(min_gain > 0 && min_gain <= max_gain)) return "need 0 < min_gain <= max_gain";
  if (!(high < saturation)) return "the target range must lie below saturation";
  return std::nullopt;
}

ExposureSettings ExposureController::split(double e) const {
  const ExposureOptions& o = options_;
  e = std::clamp(e, o.min_shutter_s * o.min_gain, o.max_shutter_s * o.max_gain);
  ExposureSettings s;
  s.shutter_s = std::clamp(e / o.min_gain, o.min_shutter_s, o.max_shutter_s);
  s.gain = std::clamp(e / s.shutter_s, o.min_gain, o.max_gain);
  return s;
}

ExposureSettings ExposureController::update(double level, const ExposureSettings& current) const {
  const ExposureOptions& o = options_;
  if (!std::isfinite(level) || level <= 0) return current;
  double factor;
  if (level >= o.saturation) {
    factor = 0.5;
  } else if (level >= o.low && level <= o.high) {
    return current;
  } else {
    factor = std::exp(o.k * std::log(o.target / level));
  }
  factor = std::clamp(factor, 1 / o.max_step, o.max_step);
  return split(current.exposure() * factor);
}

}  // namespace exposure
