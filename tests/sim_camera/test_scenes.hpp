#pragma once
// Shared fixtures of the sim_camera tests: the project's pad and cameras, and
// exact reference geometry computed independently of the renderer.

#include <sim_camera/camera_pose.hpp>

#include <landing/camera_model.hpp>
#include <landing/pad.hpp>

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace camtest {

landing::Pad default_pad();
landing::CameraModel default_camera();  // cameras/default_384x288.yaml (with distortion)
landing::CameraModel pinhole_camera();  // cameras/pinhole_384x288.yaml

/// Area and centroid [px] of the image of the disc of radius `radius` about
/// `center` (pad plane), from a dense polygon of its projected boundary (4096
/// points through the lens model). nullopt if any point falls behind the camera.
struct ProjectedArea {
  double area = 0;           // [px²]
  Eigen::Vector2d centroid;  // [px]
  Eigen::Vector2d lo, hi;    // bounding box [px]
};
std::optional<ProjectedArea> projected_disc(const landing::CameraModel& camera,
                                            const sim_camera::CameraPose& pose,
                                            const Eigen::Vector2d& center, double radius);

/// Where the ray of pixel (u, v) meets the pad plane (pad frame [m]); nullopt above the horizon.
std::optional<Eigen::Vector2d> ground_point(const landing::CameraModel& camera,
                                            const sim_camera::CameraPose& pose, double u, double v);

}  // namespace camtest
