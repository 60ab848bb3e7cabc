#pragma once
/// A calibrated camera: pinhole intrinsics with OpenCV's radial-tangential lens
/// distortion (k1, k2, p1, p2, k3), read from the FileStorage YAML that OpenCV's
/// calibration tool writes (`image_width`, `image_height`, `camera_matrix`,
/// `distortion_coefficients`; its XML and JSON too, checked well-formed first).

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace landing {

class CameraModel {
 public:
  /// The largest images read (a side, and all of them) [px], and the focal
  /// lengths allowed [px]: what a file may say before anything is allocated for it.
  static constexpr int kMaxSide = 8192;
  static constexpr int64_t kMaxPixels = int64_t{1} << 24;
  static constexpr double kMinFocal = 1, kMaxFocal = 1e6;

  /// Reads a calibration file; on failure returns nullopt with `error` naming
  /// the file and the problem. Refused: sizes that are not whole pixels or are
  /// beyond kMaxSide and kMaxPixels, a camera_matrix with skew or a last row
  /// other than [0 0 1], focal lengths outside [kMinFocal, kMaxFocal], a
  /// principal point outside the image, values that are not finite.
  static std::optional<CameraModel> load(const std::string& path, std::string& error);
  /// The same of a file's text, named `path` in the error.
  static std::optional<CameraModel> parse(const std::string& text, const std::string& path, std::string& error);
  /// The default calibration, cameras/default_384x288.yaml (see landing::data_file).
  static std::string default_path();
  static CameraModel pinhole(int width, int height, double fx, double fy, double cx, double cy,
                             std::array<double, 5> distortion = {});

  int width() const { return width_; }
  int height() const { return height_; }
  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }
  const std::array<double, 5>& distortion() const { return dist_; }
  bool has_distortion() const;
  Eigen::Matrix3d K() const;

  /// Normalised image coordinates (x/z, y/z) through the lens: OpenCV's model
  /// x_d = x (1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x y + p2 (r² + 2 x²), and likewise y.
  Eigen::Vector2d distort(const Eigen::Vector2d& normalized) const;
  /// The inverse of distort(), by Newton iteration (converges to 1e-12 for
  /// calibrated lenses within their field of view).
  Eigen::Vector2d undistort(const Eigen::Vector2d& distorted_normalized) const {
    return undistort(distorted_normalized, distorted_normalized);
  }
  /// The same from `start`, a guess of the result (a neighbour's, say: fewer iterations).
  Eigen::Vector2d undistort(const Eigen::Vector2d& distorted_normalized,
                            const Eigen::Vector2d& start) const;

  /// Pixel of a point in the camera frame; nullopt behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_c) const;
  /// Pixel ↔ normalised coordinates without distortion.
  Eigen::Vector2d to_pixel(const Eigen::Vector2d& normalized) const { return {fx_ * normalized.x() + cx_, fy_ * normalized.y() + cy_}; }
  Eigen::Vector2d to_normalized(const Eigen::Vector2d& pixel) const { return {(pixel.x() - cx_) / fx_, (pixel.y() - cy_) / fy_}; }
  /// Undistorted normalised coordinates of a measured pixel.
  Eigen::Vector2d unproject(const Eigen::Vector2d& pixel) const { return undistort(to_normalized(pixel)); }
  /// Horizontal field of view [rad].
  double horizontal_fov() const;

 private:
  int width_ = 0, height_ = 0;
  double fx_ = 1, fy_ = 1, cx_ = 0, cy_ = 0;
  std::array<double, 5> dist_{};
};

}  // namespace landing
