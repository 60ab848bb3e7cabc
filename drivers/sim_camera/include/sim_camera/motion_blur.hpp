#pragma once
/// Motion blur: a moving camera's frame is the mean of frames at several poses
/// across the exposure, as many as the image motion needs.

#include <sim_camera/camera_pose.hpp>

#include <landing/camera_model.hpp>

#include <functional>
#include <vector>

namespace sim_camera {

struct BlurOptions {
  int max_samples = 8;         ///< sub-exposures at most (1: never blur)
  double px_per_sample = 1.0;  ///< one sub-exposure per this much image motion [px]
};

/// The largest image motion [px] between poses `a` and `b` of the scene points
/// that a 5 × 5 grid of pixels sees at `a` (the ground, or for rays above the
/// horizon a point 1 km away). Points behind the camera at `b` count as 1e6 px.
double image_motion_px(const landing::CameraModel& camera, const CameraPose& a,
                       const CameraPose& b);

/// The sub-exposure poses of one exposure. `pose_at(f)` is the camera pose at
/// fraction f of the exposure (0: the shutter opens, 1: it closes). With n =
/// clamp(ceil(motion / px_per_sample), 1, max_samples) for the image motion
/// between f = 0 and f = 1, the poses at f = (i + ½) / n, i = 0..n−1 (n = 1:
/// the mid-exposure pose alone).
std::vector<CameraPose> exposure_poses(const std::function<CameraPose(double)>& pose_at,
                                       const landing::CameraModel& camera,
                                       const BlurOptions& options);

}  // namespace sim_camera
