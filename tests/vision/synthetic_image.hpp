#pragma once
// TEST ONLY: synthetic camera frames of the pad, until the simulated camera
// renderer replaces them. Every boundary (pad square, discs, inner discs,
// foreign discs, shadows) is a dense polygon projected through the camera
// model with its lens distortion, filled at 16× supersampling, area-averaged
// down (cv::INTER_AREA), then seeded Gaussian noise is added.

#include <landing/camera_model.hpp>
#include <landing/pad.hpp>
#include <vision/image_view.hpp>
#include <vision/pose_estimator.hpp>

#include <opencv2/core.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace synth {

using landing::vision::PadPose;

/// A disc lying on the ground plane (the pad's z = 0), e.g. a foreign circle.
struct GroundDisc {
  Eigen::Vector2d center{0, 0};  ///< pad frame [m]
  double radius = 0.1;           ///< [m]
  double level = 25;             ///< grey level
  double inner_radius = 0;       ///< white hole, 0 for none [m]
  double inner_level = 200;
};

/// A polygon on the ground plane that multiplies what lies under it.
struct Shadow {
  std::vector<Eigen::Vector2d> polygon;  ///< pad frame [m]
  double factor = 0.35;
};

struct Scene {
  double white = 200, black = 25, ground = 90;  ///< grey levels before noise
  double noise = 2.0;                           ///< σ of the added noise [grey levels]
  uint64_t seed = 1;
  int supersample = 16;
  double blur_sigma = 0;  ///< Gaussian blur after averaging [px], 0: none
  bool draw_pad = true;
  std::vector<GroundDisc> discs;  ///< drawn after the pad
  std::vector<Shadow> shadows;
  /// Per-triplet visibility: a hidden triplet is painted white (e.g. to fake a
  /// different pad). Empty: all drawn.
  std::vector<bool> draw_triplet;
};

/// The frame the camera sees of the pad at `pose` (x_c = R x_p + t).
cv::Mat render(const landing::CameraModel& camera, const landing::Pad& pad, const PadPose& pose,
               const Scene& scene);

/// A camera at `distance` from `target` (pad frame), seen from `elevation` above
/// the pad plane and `azimuth` (counter-clockwise from +x, seen from above),
/// looking at the target, turned by `roll` about its optical axis. Radians, metres.
PadPose look_at(double distance, double elevation, double azimuth, double roll = 0,
                const Eigen::Vector3d& target = Eigen::Vector3d::Zero());

/// The default camera scaled to width × height with the same 45° horizontal field of view.
landing::CameraModel scaled_camera(int width, int height, bool distortion = true);

/// Whether every disc of triplet k lies inside the image (with `margin` px).
bool triplet_in_view(const landing::CameraModel& camera, const landing::Pad& pad,
                     const PadPose& pose, int k, double margin = 2);

/// Rotation angle between two rotations [rad].
double rotation_error(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

/// The project's default pad (pads/witas5.xml), loaded once.
const landing::Pad& default_pad();

/// A view of an 8-bit image.
inline landing::vision::GreyView view(const cv::Mat& m) {
  return {m.data, m.cols, m.rows, static_cast<ptrdiff_t>(m.step)};
}

}  // namespace synth
