#pragma once
/// Motion blur: a moving camera's frame is the mean of frames at several poses
/// across the exposure, as many as the image motion needs. When the whole
/// image moves alike (the pan/tilt unit and the vehicle turning, which is
/// nearly always why it moves), one frame at mid-exposure smeared along that
/// motion (a streak) gives the same frame at the cost of one.

#include <sim_camera/camera_pose.hpp>

#include <landing/camera_model.hpp>

#include <Eigen/Core>

#include <functional>
#include <span>
#include <vector>

namespace sim_camera {

struct BlurOptions {
  int max_samples = 8;         ///< sub-exposures at most (1: never blur)
  double px_per_sample = 1.0;  ///< one sub-exposure per this much image motion [px]
  /// Streak instead of sub-exposures when every grid point's motion is within
  /// this of their mean [px] (0: always sub-exposures).
  double streak_tolerance_px = 0.5;
};

/// The largest image motion [px] between poses `a` and `b` of the scene points
/// that a 5 × 5 grid of pixels sees at `a` (the ground, or for rays above the
/// horizon a point 1 km away). Points behind the camera at `b` count as 1e6 px.
double image_motion_px(const landing::CameraModel& camera, const CameraPose& a,
                       const CameraPose& b);

/// How to render one exposure: the mean of frames at `poses`, then each tile
/// of the image smeared along its streak (blur_streaks()).
struct ExposurePlan {
  std::vector<CameraPose> poses;
  /// Tiles a side (the image cut into tiles × tiles equal rectangles) and the
  /// image motion over the exposure in each [px], row-major; empty: no streaks.
  int tiles = 0;
  std::vector<Eigen::Vector2d> streaks;
  bool streaked() const { return !streaks.empty(); }
};

/// The tilings plan_exposure tries, coarsest first: tiles a side.
inline constexpr int kStreakTiles[] = {8, 16, 32};

/// The plan of one exposure. `pose_at(f)` is the camera pose at fraction f of
/// the exposure (0: the shutter opens, 1: it closes). Where the image motion
/// between f = 0 and f = 1 is uniform within `streak_tolerance_px` over the
/// whole image, or else over each of 8 × 8, else 16 × 16, else 32 × 32 tiles
/// (kStreakTiles; the motion at the tile's
/// corners within that of their mean): the mid-exposure pose, and that motion
/// as streaks. Otherwise, with n = clamp(ceil(largest motion / px_per_sample),
/// 1, max_samples), the poses at f = (i + ½) / n, i = 0..n−1 (n = 1: the
/// mid-exposure pose alone).
ExposurePlan plan_exposure(const std::function<CameraPose(double)>& pose_at,
                           const landing::CameraModel& camera, const BlurOptions& options);

/// Smears `image` (width × height, row-major) along the plan's streaks [px]:
/// each pixel becomes the mean of the image along the segment ±streak/2 about
/// it, its tile's streak (bilinear, edges clamped): the frame of a camera that
/// moved by that much while its shutter was open. `scratch` is resized and
/// overwritten (the two swap their buffers: no copy). A plan without streaks,
/// and a tile's streak under 0.1 px, leave the image as it is.
void blur_streaks(std::vector<float>& image, int width, int height, const ExposurePlan& plan,
                  std::vector<float>& scratch);

}  // namespace sim_camera
