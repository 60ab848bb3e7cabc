#include <landing/camera_model.hpp>

#include <landing/data_paths.hpp>

#include <opencv2/core.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <filesystem>

namespace landing {

std::string CameraModel::default_path() { return data_file("cameras", "default_384x288.yaml"); }

CameraModel CameraModel::pinhole(int width, int height, double fx, double fy, double cx, double cy,
                                 std::array<double, 5> distortion) {
  CameraModel c;
  c.width_ = width;
  c.height_ = height;
  c.fx_ = fx;
  c.fy_ = fy;
  c.cx_ = cx;
  c.cy_ = cy;
  c.dist_ = distortion;
  return c;
}

std::optional<CameraModel> CameraModel::load(const std::string& path, std::string& error) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    error = path + ": cannot read camera calibration file";
    return std::nullopt;
  }
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_AUTO)) {
      error = path + ": not an OpenCV FileStorage file";
      return std::nullopt;
    }
  } catch (const cv::Exception& e) {
    error = path + ": not a readable calibration file (" + e.msg + ")";
    return std::nullopt;
  }
  try {
    for (const char* key : {"image_width", "image_height", "camera_matrix", "distortion_coefficients"})
      if (fs[key].empty()) {
        error = path + ": missing '" + key + "'";
        return std::nullopt;
      }
    int w = static_cast<int>(fs["image_width"]), h = static_cast<int>(fs["image_height"]);
    cv::Mat K, D;
    fs["camera_matrix"] >> K;
    fs["distortion_coefficients"] >> D;
    if (w <= 0 || h <= 0) {
      error = path + ": image_width and image_height must be positive";
      return std::nullopt;
    }
    if (K.rows != 3 || K.cols != 3) {
      error = path + ": camera_matrix must be 3x3";
      return std::nullopt;
    }
    K.convertTo(K, CV_64F);
    D.convertTo(D, CV_64F);
    if (D.total() != 4 && D.total() != 5) {
      error = path + ": distortion_coefficients must hold 4 (k1 k2 p1 p2) or 5 (… k3) values, not " +
              std::to_string(D.total());
      return std::nullopt;
    }
    std::array<double, 5> d{};
    for (size_t i = 0; i < D.total(); ++i) d[i] = D.at<double>(static_cast<int>(i));
    double fx = K.at<double>(0, 0), fy = K.at<double>(1, 1), cx = K.at<double>(0, 2), cy = K.at<double>(1, 2);
    bool finite = std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) && std::isfinite(cy);
    for (double x : d) finite = finite && std::isfinite(x);
    if (!finite || fx <= 0 || fy <= 0) {
      error = path + ": focal lengths must be positive and every value finite";
      return std::nullopt;
    }
    return pinhole(w, h, fx, fy, cx, cy, d);
  } catch (const cv::Exception& e) {
    error = path + ": " + e.msg;
    return std::nullopt;
  }
}

bool CameraModel::has_distortion() const {
  for (double x : dist_)
    if (x != 0) return true;
  return false;
}

Eigen::Matrix3d CameraModel::K() const {
  Eigen::Matrix3d k;
  k << fx_, 0, cx_, 0, fy_, cy_, 0, 0, 1;
  return k;
}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& n) const {
  const auto& [k1, k2, p1, p2, k3] = dist_;
  const double x = n.x(), y = n.y(), r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  return {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x), y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
}

Eigen::Vector2d CameraModel::undistort(const Eigen::Vector2d& d,
                                       const Eigen::Vector2d& start) const {
  if (!has_distortion()) return d;
  Eigen::Vector2d x = start;
  for (int i = 0; i < 30; ++i) {
    Eigen::Vector2d r = distort(x) - d;
    if (r.squaredNorm() < 1e-26) break;
    // The model's Jacobian, differentiated by hand.
    const auto& [k1, k2, p1, p2, k3] = dist_;
    const double u = x.x(), v = x.y(), r2 = u * u + v * v;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double slope = k1 + r2 * (2 * k2 + 3 * r2 * k3);  // ∂radial/∂(r²)
    const double cross = 2 * slope * u * v + 2 * p1 * u + 2 * p2 * v;
    // J = [a c; c b] (symmetric): its inverse in closed form.
    const double a = radial + 2 * slope * u * u + 2 * p1 * v + 6 * p2 * u;
    const double b = radial + 2 * slope * v * v + 6 * p1 * v + 2 * p2 * u;
    const double inv_det = 1 / (a * b - cross * cross);
    x -= Eigen::Vector2d(b * r.x() - cross * r.y(), a * r.y() - cross * r.x()) * inv_det;
  }
  return x;
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p) const {
  if (p.z() <= 0) return std::nullopt;
  return to_pixel(distort(Eigen::Vector2d(p.x() / p.z(), p.y() / p.z())));
}

double CameraModel::horizontal_fov() const {
  return std::atan2(cx_ + 0.5, fx_) + std::atan2(width_ - cx_ - 0.5, fx_);
}

}  // namespace landing
