#pragma once
/// Points the pan/tilt unit so that the pad stays in the middle of the image
/// (paper section 2: "the PTU control runs in parallel to the image processing
/// using pixel coordinates of the pattern center as input").
///
/// The pad centre's pixel is undistorted to a ray r_c of the camera frame,
/// turned into the body frame with the PTU angles *at the image's exposure*,
/// d_b = R_b_c(pan, tilt) r_c, and the angles that put the optical axis on it
/// are pan* = atan2(d_y, d_x), tilt* = atan2(d_z, √(d_x² + d_y²)) (the optical
/// axis at (pan, tilt) is (cos t cos p, cos t sin p, sin t) in body FRD). The
/// command moves a fraction `gain` of the way from the exposure-time angles,
/// within the unit's limits. When the pad is lost the command holds for
/// `hold_s`, then sweeps pan about the last heading, half a period at the last
/// tilt and half at the search tilt, alternating; before
/// it is first seen, the unit holds where it points for `hold_s` too.

#include <landing/angles.hpp>
#include <landing/camera_model.hpp>

#include <Eigen/Core>

#include <numbers>
#include <optional>

namespace ptu {

struct PanTilt {
  double pan = 0, tilt = 0;  ///< [rad]
};

struct PtuOptions {
  double gain = 0.8;                       ///< fraction of the pointing error corrected per image
  double min_pan = -std::numbers::pi, max_pan = std::numbers::pi;  ///< [rad]
  double min_tilt = -21 * landing::kDeg,
         max_tilt = 90 * landing::kDeg;  ///< 111° of tilt travel [rad]
  double hold_s = 1.0;  ///< hold the last command this long after losing the pad [s]
  double search_tilt = 60 * landing::kDeg;       ///< tilt while searching [rad]
  double search_amplitude = 60 * landing::kDeg;  ///< pan sweep about the last pan [rad]
  double search_rate = 0.5;                   ///< of the sweep [rad/s]
  /// Within this of the nadir the pan holds and the tilt alone follows [rad].
  double nadir_zone = 10 * landing::kDeg;

  std::optional<const char*> validate() const;
};

class PtuController {
 public:
  explicit PtuController(const landing::CameraModel& camera, PtuOptions options = {})
      : camera_(camera), options_(options) {}

  /// The angles that centre `pixel` (distorted pixel of the pad centre in an
  /// image taken at `at_exposure`), before gain and limits.
  PanTilt centring(const Eigen::Vector2d& pixel, const PanTilt& at_exposure) const;
  /// A detection at time t [s]: the next command.
  PanTilt found(double t, const Eigen::Vector2d& pixel, const PanTilt& at_exposure);
  /// No pad in the image of time t [s]: hold, then search.
  PanTilt lost(double t, const PanTilt& current);

  const PtuOptions& options() const { return options_; }
  bool searching() const { return searching_; }

 private:
  PanTilt limit(PanTilt p) const;
  landing::CameraModel camera_;
  PtuOptions options_;
  std::optional<PanTilt> last_command_;
  std::optional<double> last_seen_;  // the pad's last sighting (or the first frame) [s]
  double search_start_ = 0, search_centre_ = 0, search_last_tilt_ = 0;
  bool searching_ = false;
};

}  // namespace ptu
