#include <algorithm>
#include <cmath>
#include <numbers>

#include <ptu/ptu_controller.hpp>

#include <landing/angles.hpp>
#include <landing/frames.hpp>

namespace ptu {
namespace {

using landing::wrap_angle;

}  // namespace

std::optional<const char*> PtuOptions::validate() const {
  if (!(gain > 0 && gain <= 1)) return "gain must be in (0, 1]";
  if (!(min_pan < max_pan) || !(min_tilt < max_tilt)) return "need min < max for pan and tilt";
  if (!(hold_s >= 0) || !(search_rate >= 0) || !(search_amplitude >= 0))
    return "hold_s, search_rate, search_amplitude must be >= 0";
  if (!(nadir_zone >= 0 && nadir_zone < std::numbers::pi / 2))
    return "nadir_zone must be in [0, 90) deg";
  if (search_tilt < min_tilt || search_tilt > max_tilt)
    return "search_tilt must lie within the tilt limits";
  return std::nullopt;
}

PanTilt PtuController::limit(PanTilt p) const {
  p.pan = std::clamp(wrap_angle(p.pan), options_.min_pan, options_.max_pan);
  p.tilt = std::clamp(p.tilt, options_.min_tilt, options_.max_tilt);
  return p;
}

PanTilt PtuController::centring(const Eigen::Vector2d& pixel, const PanTilt& at) const {
  const Eigen::Vector2d n = camera_.unproject(pixel);
  const Eigen::Vector3d d =
      landing::R_b_c(at.pan, at.tilt) * Eigen::Vector3d(n.x(), n.y(), 1).normalized();
  return PanTilt{std::atan2(d.y(), d.x()), std::atan2(d.z(), std::hypot(d.x(), d.y()))};
}

PanTilt PtuController::found(double t, const Eigen::Vector2d& pixel, const PanTilt& at) {
  const PanTilt want = centring(pixel, at);
  // Near the nadir, pan is ill-conditioned: a pad passing under the camera
  // would swing it by up to 180° (a blurred image, the pad lost). A direction
  // within `nadir_zone` of the nadir is also (pan + 180°, 180° − tilt), beyond
  // the nadir: of the two, the one nearer the pan now. Within the zone the pan
  // correction fades out, and the tilt takes the pad's direction within the
  // plane of the pan kept (the limits clamp it at the nadir).
  PanTilt aim = want;
  const PanTilt beyond{wrap_angle(want.pan + std::numbers::pi), std::numbers::pi - want.tilt};
  if (std::abs(std::numbers::pi / 2 - beyond.tilt) <= options_.nadir_zone &&
      std::abs(wrap_angle(beyond.pan - at.pan)) < std::abs(wrap_angle(want.pan - at.pan)))
    aim = beyond;
  const double fade =
      options_.nadir_zone > 0
          ? std::clamp(std::abs(std::numbers::pi / 2 - aim.tilt) / options_.nadir_zone, 0.0, 1.0)
          : 1.0;
  PanTilt c;
  c.pan = at.pan + options_.gain * fade * wrap_angle(aim.pan - at.pan);
  const double along = std::cos(aim.tilt) * std::cos(aim.pan - c.pan);  // along the pan plane
  const double tilt = std::atan2(std::sin(aim.tilt), along);
  c.tilt = at.tilt + options_.gain * (tilt - at.tilt);
  c = limit(c);
  last_command_ = c;
  last_seen_ = t;
  searching_ = false;
  return c;
}

PanTilt PtuController::lost(double t, const PanTilt& current) {
  // The hold counts from the last sighting; before the first, from the first
  // frame: the unit was pointed somewhere for a reason (at the pad, where it
  // should be), so it holds that before searching.
  if (!last_seen_) last_seen_ = t;
  if (t - *last_seen_ <= options_.hold_s) return last_command_ ? *last_command_ : limit(current);
  if (!searching_) {
    searching_ = true;
    search_start_ = t;
    search_centre_ = last_command_ ? last_command_->pan : current.pan;
    search_last_tilt_ = last_command_ ? last_command_->tilt : current.tilt;
  }
  const double phase = options_.search_amplitude > 0
                           ? options_.search_rate * (t - search_start_) / options_.search_amplitude
                           : 0.0;
  // Sweeps of half a period each, first at the tilt the pad was last seen at
  // (it is likely still near there: under a vehicle that climbs after an
  // abort, say), then at the search tilt, alternating.
  const bool at_last = static_cast<long long>(std::floor(phase / std::numbers::pi)) % 2 == 0;
  PanTilt c{search_centre_ + options_.search_amplitude * std::sin(phase),
            at_last ? search_last_tilt_ : options_.search_tilt};
  return limit(c);
}

}  // namespace ptu
