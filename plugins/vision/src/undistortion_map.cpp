#include <vision/undistortion_map.hpp>

#include <cmath>

namespace landing::vision {

UndistortionMap::UndistortionMap(const CameraModel& camera, int step)
    : camera_(camera), identity_(!camera.has_distortion()), step_(step), inv_step_(1.0 / step) {
  if (identity_) return;
  // Nodes cover the image with one step of margin on every side.
  x0_ = -step_;
  y0_ = -step_;
  nx_ = static_cast<int>(std::ceil((camera.width() + 2.0 * step_) / step_)) + 1;
  ny_ = static_cast<int>(std::ceil((camera.height() + 2.0 * step_) / step_)) + 1;
  nodes_.resize(static_cast<size_t>(nx_) * ny_);
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      const Eigen::Vector2d p(x0_ + i * step_, y0_ + j * step_);
      const Eigen::Vector2d q = camera.to_pixel(camera.unproject(p));
      nodes_[static_cast<size_t>(j) * nx_ + i] = (q - p).cast<float>();
    }
}

Eigen::Vector2d UndistortionMap::operator()(const Eigen::Vector2d& p) const {
  if (identity_) return p;
  const double gx = (p.x() - x0_) * inv_step_, gy = (p.y() - y0_) * inv_step_;
  const int i = static_cast<int>(std::floor(gx)), j = static_cast<int>(std::floor(gy));
  if (i < 0 || j < 0 || i + 1 >= nx_ || j + 1 >= ny_) return camera_.to_pixel(camera_.unproject(p));
  const float fx = static_cast<float>(gx - i), fy = static_cast<float>(gy - j);
  const Eigen::Vector2f* n = &nodes_[static_cast<size_t>(j) * nx_ + i];
  const Eigen::Vector2f d =
      (1 - fy) * ((1 - fx) * n[0] + fx * n[1]) + fy * ((1 - fx) * n[nx_] + fx * n[nx_ + 1]);
  return p + d.cast<double>();
}

}  // namespace landing::vision
