#include <sim_camera/ray_table.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>

namespace sim_camera {

RayTable::RayTable(const landing::CameraModel& camera)
    : width_(camera.width()),
      height_(camera.height()),
      stride_(static_cast<size_t>(camera.width()) + 2) {
  const size_t size = stride_ * (static_cast<size_t>(height_) + 2);
  // (Rounded up to the huge page: one page fault instead of hundreds.)
  planes_.reserve(std::max(3 * size, HugePageAllocator<float>::kHuge / sizeof(float)));
  planes_.resize(3 * size);
  x_ = planes_.data();
  y_ = x_ + size;
  length_ = y_ + size;
  for (int v = -1; v <= height_; ++v) {
    // Newton from the two left neighbours' rays extrapolated (the distorted
    // points are evenly spaced along a row; one step then converges), else
    // from the left one's moved as the distorted point moves.
    Eigen::Vector2d last_x(NAN, NAN), before_x(NAN, NAN), last_distorted(NAN, NAN);
    for (int u = -1; u <= width_; ++u) {
      const Eigen::Vector2d distorted = camera.to_normalized(Eigen::Vector2d(u, v));
      Eigen::Vector2d start = distorted;
      if (before_x.allFinite() && last_x.allFinite())
        start = 2 * last_x - before_x;
      else if (last_x.allFinite())
        start = last_x + (distorted - last_distorted);
      Eigen::Vector2d x = camera.undistort(distorted, start);
      before_x = last_x;
      last_x = x;
      last_distorted = distorted;
      // Newton may fail far outside a lens's calibrated field: mark such pixels.
      if (!x.allFinite() || (camera.distort(x) - distorted).norm() > 1e-9) {
        x.setConstant(std::nan(""));
        if (u >= 0 && u < width_ && v >= 0 && v < height_) ++invalid_pixels_;
      }
      const size_t i = index(u, v);
      x_[i] = static_cast<float>(x.x());
      y_[i] = static_cast<float>(x.y());
      length_[i] = static_cast<float>(std::sqrt(x.squaredNorm() + 1));
    }
  }
  const double f = std::min(camera.fx(), camera.fy());
  double worst = 0;
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_; ++u) {
      const float *xs = x_row(v), *ys = y_row(v), *xa = x_row(v - 1), *ya = y_row(v - 1),
                  *xb = x_row(v + 1), *yb = y_row(v + 1);
      const double a = 0.5 * (xs[u + 1] - xs[u - 1]), b = 0.5 * (xb[u] - xa[u]);
      const double c = 0.5 * (ys[u + 1] - ys[u - 1]), d = 0.5 * (yb[u] - ya[u]);
      const double t = a * a + b * b + c * c + d * d, det = a * d - b * c;
      const double s2 = 0.5 * (t + std::sqrt(std::max(0.0, t * t - 4 * det * det)));
      if (std::isfinite(s2)) worst = std::max(worst, std::sqrt(s2) * f);
    }
  max_magnification_ = std::max(1.0, worst);
}

std::shared_ptr<const RayTable> RayTable::for_camera(const landing::CameraModel& camera) {
  using Key = std::array<double, 11>;
  static std::mutex mutex;
  static std::map<Key, std::weak_ptr<const RayTable>> cache;
  const auto& d = camera.distortion();
  const Key key{static_cast<double>(camera.width()),
                static_cast<double>(camera.height()),
                camera.fx(),
                camera.fy(),
                camera.cx(),
                camera.cy(),
                d[0],
                d[1],
                d[2],
                d[3],
                d[4]};
  std::lock_guard lock(mutex);
  if (auto it = cache.find(key); it != cache.end())
    if (auto table = it->second.lock()) return table;
  auto table = std::make_shared<const RayTable>(camera);
  cache[key] = table;
  return table;
}

}  // namespace sim_camera
