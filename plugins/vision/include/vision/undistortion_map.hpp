#pragma once
/// Fast undistortion of contour points: the exact inverse of the lens model
/// (CameraModel::unproject) on a grid of nodes every `step` pixels, bilinearly
/// interpolated between them. The map is smooth, so with a 4-pixel step the
/// interpolation error stays below 10⁻³ px for the default camera (tested).
/// Points are returned in *ideal pixels*: K applied to undistorted normalised
/// coordinates, the image of a distortion-free pinhole camera with the same K,
/// where the image of a circle is exactly a conic.

#include <landing/camera_model.hpp>

#include <Eigen/Core>

#include <vector>

namespace landing::vision {

class UndistortionMap {
 public:
  UndistortionMap() = default;
  /// Precondition: step ≥ 1.
  explicit UndistortionMap(const CameraModel& camera, int step = 4);

  /// The ideal pixel of measured (distorted) pixel `p`. Outside the image (by
  /// more than one step) it falls back to the exact inverse.
  Eigen::Vector2d operator()(const Eigen::Vector2d& p) const;
  const CameraModel& camera() const { return camera_; }
  bool identity() const { return identity_; }

 private:
  CameraModel camera_;
  bool identity_ = true;
  int step_ = 4, nx_ = 0, ny_ = 0;
  double inv_step_ = 0.25;  // 1 / step_ (exact for the default step, a power of two)
  double x0_ = 0, y0_ = 0;
  std::vector<Eigen::Vector2f> nodes_;  // ideal-pixel offset from the node's own position
};

}  // namespace landing::vision
