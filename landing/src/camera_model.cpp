#include <landing/camera_model.hpp>

#include <landing/data_paths.hpp>

#include <opencv2/core.hpp>

#include <Eigen/Dense>

#include <alight/checks.hpp>

#include <nlohmann/json.hpp>
#include <tinyxml2.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string_view>
#include <tuple>
#include <utility>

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

namespace {

/// The image size `key` of `fs`: a whole number of pixels within bounds.
std::optional<int> pixels(const cv::FileStorage& fs, const char* key, const std::string& path, std::string& error) {
  const cv::FileNode n = fs[key];
  if (!n.isInt() && !n.isReal()) {
    error = path + ": " + key + " must be a number of pixels" + (n.isString() ? ", not '" + n.string() + "'" : "");
    return std::nullopt;
  }
  const double v = n.isInt() ? static_cast<double>(static_cast<int>(n)) : n.real();
  if (auto err = alight::Bounds::closed(1, CameraModel::kMaxSide).check(v)) {
    error = path + ": " + key + ": " + *err + " px";
    return std::nullopt;
  }
  if (v != std::floor(v)) {
    error = path + ": " + key + " must be a whole number of pixels, not " + alight::short_number(v);
    return std::nullopt;
  }
  return static_cast<int>(v);
}

/// What is wrong with K, the pinhole's [fx 0 cx; 0 fy cy; 0 0 1], of an image of w × h px.
std::optional<std::string> intrinsics_problem(const cv::Mat& K, int w, int h) {
  const double fx = K.at<double>(0, 0), fy = K.at<double>(1, 1), cx = K.at<double>(0, 2), cy = K.at<double>(1, 2);
  using Element = std::tuple<int, int, double>;  // row, column, the value it must have
  for (const auto& [r, c, want] : std::initializer_list<Element>{{0, 1, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {2, 2, 1}})
    if (K.at<double>(r, c) != want)
      return "camera_matrix must read [fx 0 cx; 0 fy cy; 0 0 1] (skew is not modelled): its element (" +
             std::to_string(r) + ", " + std::to_string(c) + ") is " + alight::short_number(K.at<double>(r, c)) +
             ", not " + alight::short_number(want);
  const alight::Bounds focal = alight::Bounds::closed(CameraModel::kMinFocal, CameraModel::kMaxFocal);
  using Value = std::tuple<const char*, double, alight::Bounds>;
  for (const auto& [name, v, bounds] : std::initializer_list<Value>{
           {"fx", fx, focal}, {"fy", fy, focal}, {"cx", cx, alight::Bounds::closed(0, w)}, {"cy", cy, alight::Bounds::closed(0, h)}})
    if (auto err = bounds.check(v)) return std::string("camera_matrix: ") + name + ": " + *err + " px";
  return std::nullopt;
}

/// The FileStorage format of `text` (by its first character: '<' XML, '{' JSON,
/// else YAML), or what is wrong with it. OpenCV 4.6's XML reader reads past the
/// end of a malformed document (8 bytes "<?xml s=" crashed it: fuzz/camera_fuzz.cpp),
/// so XML and JSON reach OpenCV only well-formed, and always with their format
/// said: OpenCV's own guess is never asked.
std::optional<int> storage_format(const std::string& text, std::string& problem) {
  std::string_view t = text;
  if (t.substr(0, 3) == "\xef\xbb\xbf") t.remove_prefix(3);  // a UTF-8 byte order mark
  const size_t first = t.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && t[first] == '<') {
    tinyxml2::XMLDocument xml;
    if (xml.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
      problem = "malformed XML (line " + std::to_string(xml.ErrorLineNum()) + ": " + xml.ErrorName() + ")";
      return std::nullopt;
    }
    return cv::FileStorage::FORMAT_XML;
  }
  if (first != std::string_view::npos && t[first] == '{') {
    if (!nlohmann::json::accept(text)) {
      problem = "malformed JSON";
      return std::nullopt;
    }
    return cv::FileStorage::FORMAT_JSON;
  }
  return cv::FileStorage::FORMAT_YAML;
}

}  // namespace

std::optional<CameraModel> CameraModel::load(const std::string& path, std::string& error) {
  std::string reason;
  const std::optional<std::string> text = alight::read_file(path, alight::kMaxTextFileBytes, reason);
  if (!text) {
    error = path + ": cannot read camera calibration file: " + reason;
    return std::nullopt;
  }
  return parse(*text, path, error);
}

std::optional<CameraModel> CameraModel::parse(const std::string& text, const std::string& path, std::string& error) {
  std::string problem;
  const std::optional<int> format = storage_format(text, problem);
  if (!format) {
    error = path + ": not a readable calibration file (" + problem + ")";
    return std::nullopt;
  }
  cv::FileStorage fs;
  try {
    if (!fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | *format)) {
      error = path + ": not an OpenCV FileStorage file";
      return std::nullopt;
    }
  } catch (const cv::Exception& e) {
    error = path + ": not a readable calibration file (" + e.msg + ")";
    return std::nullopt;
  } catch (const std::exception& e) {
    // OpenCV's YAML reader lets through a std::length_error of its own on a
    // damaged key ("   :lcs o4" ended alight in std::terminate: fuzz/camera_fuzz.cpp).
    error = path + ": not a readable calibration file (" + e.what() + ")";
    return std::nullopt;
  }
  try {
    for (const char* key : {"image_width", "image_height", "camera_matrix", "distortion_coefficients"})
      if (fs[key].empty()) {
        error = path + ": missing '" + key + "'";
        return std::nullopt;
      }
    const std::optional<int> w = pixels(fs, "image_width", path, error);
    const std::optional<int> h = w ? pixels(fs, "image_height", path, error) : std::nullopt;
    if (!w || !h) return std::nullopt;
    if (static_cast<int64_t>(*w) * *h > kMaxPixels) {
      error = path + ": " + std::to_string(*w) + " x " + std::to_string(*h) + " px is more than the " +
              std::to_string(kMaxPixels) + " px of the largest image this reads";
      return std::nullopt;
    }
    if (!fs["camera_matrix"].isMap() || !fs["distortion_coefficients"].isMap()) {
      error = path + ": camera_matrix and distortion_coefficients must be !!opencv-matrix";
      return std::nullopt;
    }
    // What a matrix declares, bounded before OpenCV allocates it for the data
    // (cols 2^31 asked for 48 GB: fuzz/camera_fuzz.cpp).
    for (const auto& [key, most] : {std::pair{"camera_matrix", 9}, std::pair{"distortion_coefficients", 5}}) {
      const cv::FileNode rows = fs[key]["rows"], cols = fs[key]["cols"];
      const int64_t r = rows.isInt() ? static_cast<int>(rows) : 0, c = cols.isInt() ? static_cast<int>(cols) : 0;
      if (r < 1 || c < 1 || r * c > most) {
        error = path + ": " + key + " must give its rows and cols, " + std::to_string(most) + " values at most";
        return std::nullopt;
      }
    }
    cv::Mat K, D;
    fs["camera_matrix"] >> K;
    fs["distortion_coefficients"] >> D;
    if (K.rows != 3 || K.cols != 3) {
      error = path + ": camera_matrix must be 3x3";
      return std::nullopt;
    }
    // dt "2d" makes pairs: read as one value each, K's checks saw every other one.
    if (K.channels() != 1 || D.channels() != 1) {
      error = path + ": camera_matrix and distortion_coefficients must hold one number an element (dt: d)";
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
    bool finite = true;
    for (int i = 0; i < 9; ++i) finite = finite && std::isfinite(K.at<double>(i / 3, i % 3));
    for (double x : d) finite = finite && std::isfinite(x);
    if (!finite) {
      error = path + ": every value of camera_matrix and distortion_coefficients must be finite";
      return std::nullopt;
    }
    if (auto problem = intrinsics_problem(K, *w, *h)) {
      error = path + ": " + *problem;
      return std::nullopt;
    }
    return pinhole(*w, *h, K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2), K.at<double>(1, 2), d);
  } catch (const cv::Exception& e) {
    error = path + ": " + e.msg;
    return std::nullopt;
  } catch (const std::exception& e) {
    error = path + ": " + e.what();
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
