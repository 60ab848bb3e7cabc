// Speed of the whole vision pipeline, image → pad pose, on frames rendered by
// the simulated camera (drivers/sim_camera: area-sampled edges, lens
// distortion, grass, shot and read noise), side by side with three baselines
// on frames of the same size (docs/performance.md, "Vision"):
//
//   BM_Alight/<W>x<H>         PadDetector, the detector's state carried from frame to frame as in
//                             flight (the pattern's threshold carries over)
//   BM_OpenCVEllipse/<W>x<H>  the same frames: Otsu threshold + findContours + fitEllipse +
//                             solvePnP on the ellipse centres of the pad's discs
//   BM_AprilTag/<W>x<H>       AprilTag 3, tag36h11, + estimate_tag_pose
//   BM_Aruco/<W>x<H>          OpenCV 4.6 ArUco, DICT_4X4_50, + estimatePoseSingleMarkers
//
// Every benchmark cycles through 12 frames (3 to 16 m, elevations 40–85°) and
// checks first that its detector finds its marker, at the right pose, in every
// one of them (SkipWithError otherwise). The markers of AprilTag and ArUco are
// drawn, with a white quiet zone (AprilTag: its own white border and one cell
// more; ArUco: one cell), into E·ρ frames of the ground alone rendered from the
// same poses, at the pad's pixel size (at most 75 % of the frame's height), through the pinhole homography of the same pose
// (without the lens distortion, so their poses are solved without it), then
// exposed like the pad frames. One core:
// OpenCV with setNumThreads(1), AprilTag with nthreads = 1.
//
//   build/release/bin/bench_vision --benchmark_min_time=0.5 --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true

#include <sim_camera/camera_pose.hpp>
#include <sim_camera/exposure_model.hpp>
#include <sim_camera/pad_renderer.hpp>
#include <vision/pad_detector.hpp>

#include "scorer.hpp"

#include <landing/camera_model.hpp>
#include <landing/pad.hpp>

#include <apriltag/apriltag.h>
#include <apriltag/apriltag_pose.h>
#include <apriltag/tag36h11.h>

#include <benchmark/benchmark.h>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace {

using sim_camera::CameraPose;
constexpr double kDeg = std::numbers::pi / 180;
/// A wrong pose is one off by more than this fraction of the range (as the
/// project counts a wrong identification, tests/vision/pose_grid.hpp).
constexpr double kMaxPositionError = 0.1;

/// A camera of the default one's kind (45° horizontal field of view, the default
/// lens distortion) at another resolution, as bench_render uses.
landing::CameraModel camera_of_size(int width, int height) {
  const double f = (width / 2.0) / std::tan(22.5 * kDeg);
  return landing::CameraModel::pinhole(width, height, f, f, (width - 1) / 2.0, (height - 1) / 2.0,
                                       {-0.08, 0.015, 0.0005, -0.0003, 0});
}

/// 12 views of the pad centre: 3 to 16 m, elevations 40, 65, 85°.
std::vector<CameraPose> bench_poses() {
  std::vector<CameraPose> poses;
  int i = 0;
  for (double d : {3.0, 6.0, 10.0, 16.0})
    for (double el : {40.0, 65.0, 85.0}) {
      const double az = (17 + 40 * ++i) * kDeg;
      const Eigen::Vector3d c(d * std::cos(el * kDeg) * std::cos(az),
                              d * std::cos(el * kDeg) * std::sin(az), d * std::sin(el * kDeg));
      poses.push_back(CameraPose::looking_at(c, Eigen::Vector3d::Zero()));
    }
  return poses;
}

cv::Mat to_mat(const std::vector<uint8_t>& pixels, int width, int height) {
  return cv::Mat(height, width, CV_8UC1, const_cast<uint8_t*>(pixels.data())).clone();
}

/// One benchmark's frames and the truth they were rendered from.
struct Frame {
  cv::Mat image;
  CameraPose truth;
  double range = 0;        // camera to the marker's centre [m]
  double marker_side = 0;  // markers: side of the black-bordered code [m]
};

struct Renderers {
  landing::CameraModel camera;
  sim_camera::PadRenderer renderer;
  sim_camera::SensorModel sensor;
  sim_camera::Exposure exposure;
  double irradiance;  // E on the ground [W/m²]
  Renderers(const landing::CameraModel& cam, const landing::Pad& pad)
      : camera(cam), renderer(cam, pad, sim_camera::Scene{}) {
    const auto& scene = renderer.scene();
    irradiance = scene.lighting.ground_irradiance();
    // The pad's white at 190 DN, where the exposure controller keeps it.
    exposure.shutter_s = sensor.shutter_for(190, scene.white_reflectance * irradiance);
  }
  cv::Mat expose(const std::vector<float>& radiance, uint64_t seed) const {
    std::vector<uint8_t> out(radiance.size());
    sim_camera::expose(radiance, sensor, exposure, seed, out);
    return to_mat(out, camera.width(), camera.height());
  }
};

std::vector<Frame> pad_frames(const Renderers& r) {
  std::vector<Frame> frames;
  uint64_t seed = 1;
  for (const CameraPose& pose : bench_poses())
    frames.push_back({r.expose(r.renderer.render(pose), seed++), pose, pose.center_p().norm()});
  return frames;
}

/// The pixel of pad point (X, Y, 0) through the lens, or nothing behind the camera.
std::optional<Eigen::Vector2d> project(const landing::CameraModel& camera, const CameraPose& pose,
                                       const Eigen::Vector3d& p) {
  return camera.project(pose.R_c_p * p + pose.t_c_p);
}

/// Frames of a square marker: `cells` × `cells` reflectance cells (a code with
/// its quiet zone), centred on the pad's place, its top row towards pad +y, of
/// the side that covers what the pad covers in the image (at most 75 % of the
/// frame's height: where the pad overflows the frame), over the ground alone.
/// `code_cells` of the cells make the black-bordered code whose side is
/// returned as marker_side.
std::vector<Frame> marker_frames(const Renderers& r, const landing::Pad& pad, const cv::Mat& cells,
                                 int code_cells) {
  const auto& cam = r.camera;
  const auto& scene = r.renderer.scene();
  std::vector<Frame> frames;
  uint64_t seed = 1;
  for (const CameraPose& pose : bench_poses()) {
    // The pad's square in the image: its largest extent [px], and whether it fits.
    auto extent_of = [&](double side, bool& inside) {
      double lo_u = 1e9, hi_u = -1e9, lo_v = 1e9, hi_v = -1e9;
      inside = true;
      for (double sx : {-0.5, 0.5})
        for (double sy : {-0.5, 0.5}) {
          const auto px = project(cam, pose, {sx * side, sy * side, 0});
          if (!px) return inside = false, 0.0;
          lo_u = std::min(lo_u, px->x()), hi_u = std::max(hi_u, px->x());
          lo_v = std::min(lo_v, px->y()), hi_v = std::max(hi_v, px->y());
          inside = inside && px->x() > 2 && px->y() > 2 && px->x() < cam.width() - 3 &&
                   px->y() < cam.height() - 3;
        }
      return std::max(hi_u - lo_u, hi_v - lo_v);
    };
    double side = pad.size();
    bool inside = false;
    for (double px = extent_of(side, inside); !inside || px > 0.75 * cam.height();
         px = extent_of(side, inside))
      side *= 0.9;
    // The ground without the pad: the same view, 40 m east and 25 m north.
    const Eigen::Vector3d away(40, 25, 0);
    const std::vector<float> ground = r.renderer.render(
        CameraPose::looking_at(pose.center_p() + away, away));
    // The marker's reflectance at about one source pixel per image pixel.
    const double px_per_cell = std::max(4.0, std::ceil(extent_of(side, inside) / cells.rows));
    const int n = static_cast<int>(px_per_cell) * cells.rows;
    cv::Mat rho;
    cv::resize(cells, rho, {n, n}, 0, 0, cv::INTER_NEAREST);
    rho.convertTo(rho, CV_32F, (scene.white_reflectance - scene.black_reflectance) / 255.0,
                  scene.black_reflectance);
    rho *= r.irradiance;
    // Source pixel (x, y) → pad point (X, Y) → image: H = K [r1 r2 t] A (no lens distortion).
    Eigen::Matrix3d A;
    A << side / n, 0, -side / 2 + 0.5 * side / n, 0, -side / n, side / 2 - 0.5 * side / n, 0, 0, 1;
    Eigen::Matrix3d Rt;
    Rt << pose.R_c_p.col(0), pose.R_c_p.col(1), pose.t_c_p;
    const Eigen::Matrix3d H = cam.K() * Rt * A;
    cv::Mat Hcv(3, 3, CV_64F);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Hcv.at<double>(i, j) = H(i, j);
    cv::Mat marker, mask;
    const cv::Size size(cam.width(), cam.height());
    cv::warpPerspective(rho, marker, Hcv, size, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    cv::warpPerspective(cv::Mat(n, n, CV_32F, cv::Scalar(1)), mask, Hcv, size, cv::INTER_LINEAR,
                        cv::BORDER_CONSTANT, 0);
    std::vector<float> radiance(ground.size());
    for (int v = 0; v < size.height; ++v)
      for (int u = 0; u < size.width; ++u) {
        const size_t i = static_cast<size_t>(v) * size.width + u;
        const float m = mask.at<float>(v, u);
        radiance[i] = m * marker.at<float>(v, u) + (1 - m) * ground[i];
      }
    frames.push_back({r.expose(radiance, seed++), pose, pose.center_p().norm(),
                      side * code_cells / cells.rows});
  }
  return frames;
}

/// The pose error relative to the range, for a pad → camera pose (R, t).
double position_error(const Frame& f, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  return (-R.transpose() * t - f.truth.center_p()).norm() / f.range;
}

Eigen::Matrix3d rodrigues(const cv::Vec3d& rvec) {
  const Eigen::Vector3d v(rvec[0], rvec[1], rvec[2]);
  return v.norm() > 0 ? Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix()
                      : Eigen::Matrix3d::Identity();
}

cv::Mat camera_matrix(const landing::CameraModel& c) {
  return (cv::Mat_<double>(3, 3) << c.fx(), 0, c.cx(), 0, c.fy(), c.cy(), 0, 0, 1);
}
cv::Mat distortion(const landing::CameraModel& c) {
  cv::Mat d(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(i) = c.distortion()[i];
  return d;
}

/// Runs `detect` (frame → pad → camera pose, or nothing) over the frames: first
/// once over each, checking that it finds the right pose, then timed.
template <class Detect>
void run(benchmark::State& state, const std::vector<Frame>& frames, int width, int height,
         Detect&& detect) {
  for (size_t i = 0; i < frames.size(); ++i) {
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    if (!detect(i, R, t)) {
      state.SkipWithError(("not detected in frame " + std::to_string(i)).c_str());
      return;
    }
    if (const double e = position_error(frames[i], R, t); e > kMaxPositionError) {
      state.SkipWithError(("wrong pose in frame " + std::to_string(i) + ": position error " +
                           std::to_string(100 * e) + " % of range")
                              .c_str());
      return;
    }
  }
  size_t i = 0, found = 0, n = 0;
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  for (auto _ : state) {
    found += detect(i++ % frames.size(), R, t);
    benchmark::DoNotOptimize(t);
    ++n;
  }
  state.counters["found"] = n ? static_cast<double>(found) / n : 0;
  state.counters["px"] = static_cast<double>(width) * height;
}

struct Sized {
  std::unique_ptr<Renderers> renderers;
  std::vector<Frame> pad, apriltag, aruco;
};

/// Frames are made once per size, on first use.
Sized& frames_of_size(const landing::Pad& pad, int width, int height) {
  static std::map<std::pair<int, int>, Sized> all;
  Sized& s = all[{width, height}];
  if (s.renderers) return s;
  s.renderers = std::make_unique<Renderers>(camera_of_size(width, height), pad);
  s.pad = pad_frames(*s.renderers);
  {
    // tag36h11 id 5: 10 × 10 cells with its white border, plus one more white cell a side.
    apriltag_family_t* tf = tag36h11_create();
    image_u8_t* im = apriltag_to_image(tf, 5);
    cv::Mat cells(im->height + 2, im->width + 2, CV_8UC1, cv::Scalar(255));
    for (int y = 0; y < im->height; ++y)
      for (int x = 0; x < im->width; ++x)
        cells.at<uint8_t>(y + 1, x + 1) = im->buf[y * im->stride + x];
    const int code_cells = tf->width_at_border;
    // Debian's libapriltag does not export image_u8_destroy or matd_destroy; both
    // objects are plain malloc'd blocks (the image and its buffer; a matrix with its data).
    std::free(im->buf);
    std::free(im);
    tag36h11_destroy(tf);
    s.apriltag = marker_frames(*s.renderers, pad, cells, code_cells);
  }
  {
    // DICT_4X4_50 id 7: 6 × 6 cells with the black border, plus a white cell a side.
    const auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
    cv::Mat code, cells(8, 8, CV_8UC1, cv::Scalar(255));
    cv::aruco::drawMarker(dict, 7, 6, code, 1);
    code.copyTo(cells(cv::Rect(1, 1, 6, 6)));
    s.aruco = marker_frames(*s.renderers, pad, cells, 6);
  }
  return s;
}

void BM_Alight(benchmark::State& state, const landing::Pad* pad, int width, int height) {
  Sized& s = frames_of_size(*pad, width, height);
  landing::vision::PadDetector detector(s.renderers->camera, *pad);
  run(state, s.pad, width, height, [&](size_t i, Eigen::Matrix3d& R, Eigen::Vector3d& t) {
    const cv::Mat& img = s.pad[i].image;
    const auto r = detector.detect({img.data, img.cols, img.rows, static_cast<ptrdiff_t>(img.step)});
    R = r.pose.pose.R();
    t = r.pose.pose.t;
    return r.found;
  });
}

/// Baseline (a): Otsu + findContours + fitEllipse + solvePnP. Which disc an
/// ellipse belongs to is read off the known pose (the nearest predicted disc
/// centre of a similar size): a speed baseline, with no identification of its own.
void BM_OpenCVEllipse(benchmark::State& state, const landing::Pad* pad, int width, int height) {
  Sized& s = frames_of_size(*pad, width, height);
  const auto& cam = s.renderers->camera;
  const cv::Mat K = camera_matrix(cam), dist = distortion(cam);
  const std::vector<landing::PadDisc> discs = pad->discs();
  struct Predicted {
    Eigen::Vector2d center;
    double semi_major;
  };
  std::vector<std::vector<Predicted>> predicted;
  for (const Frame& f : s.pad) {
    auto& p = predicted.emplace_back();
    for (const auto& d : discs) {
      const Eigen::Vector3d x_c = f.truth.R_c_p * Eigen::Vector3d(d.center.x(), d.center.y(), 0) +
                                  f.truth.t_c_p;
      const auto px = cam.project(x_c);
      p.push_back({px.value_or(Eigen::Vector2d(-1e9, -1e9)), cam.fx() * d.radius / x_c.z()});
    }
  }
  cv::Mat binary;
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  std::vector<double> best(discs.size());
  std::vector<cv::Point2d> best_center(discs.size());
  const size_t max_points = 2 * (width + height);
  run(state, s.pad, width, height, [&](size_t i, Eigen::Matrix3d& R, Eigen::Vector3d& t) {
    cv::threshold(s.pad[i].image, binary, 0, 255, cv::THRESH_BINARY_INV | cv::THRESH_OTSU);
    cv::findContours(binary, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
    std::fill(best.begin(), best.end(), 1e9);
    for (const auto& c : contours) {
      if (c.size() < 12 || c.size() > max_points) continue;
      // A contour along the border is a cut disc, not an ellipse.
      const cv::Rect box = cv::boundingRect(c);
      if (box.x == 0 || box.y == 0 || box.br().x == width || box.br().y == height) continue;
      const cv::RotatedRect e = cv::fitEllipse(c);
      const double a = 0.5 * std::max(e.size.width, e.size.height);
      const double b = 0.5 * std::min(e.size.width, e.size.height);
      if (b < 1.5 || b < 0.12 * a) continue;
      for (size_t k = 0; k < discs.size(); ++k) {
        const Predicted& p = predicted[i][k];
        const double d = std::hypot(e.center.x - p.center.x(), e.center.y - p.center.y());
        if (d < 1.5 + 0.15 * p.semi_major && std::abs(a - p.semi_major) < 0.3 * p.semi_major &&
            d < best[k]) {
          best[k] = d;
          best_center[k] = cv::Point2d(e.center.x, e.center.y);
        }
      }
    }
    object.clear();
    image.clear();
    for (size_t k = 0; k < discs.size(); ++k)
      if (best[k] < 1e9) {
        object.emplace_back(discs[k].center.x(), discs[k].center.y(), 0);
        image.push_back(best_center[k]);
      }
    cv::Vec3d rvec, tvec;
    if (object.size() < 4 || !cv::solvePnP(object, image, K, dist, rvec, tvec)) return false;
    R = rodrigues(rvec);
    t = Eigen::Vector3d(tvec[0], tvec[1], tvec[2]);
    return true;
  });
}

void BM_AprilTag(benchmark::State& state, const landing::Pad* pad, int width, int height) {
  Sized& s = frames_of_size(*pad, width, height);
  const auto& cam = s.renderers->camera;
  apriltag_family_t* tf = tag36h11_create();
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family(td, tf);
  td->nthreads = 1;
  td->quad_decimate = 2.0f;  // the library's default
  run(state, s.apriltag, width, height, [&](size_t i, Eigen::Matrix3d& R, Eigen::Vector3d& t) {
    const cv::Mat& img = s.apriltag[i].image;
    image_u8_t im{img.cols, img.rows, static_cast<int32_t>(img.step), img.data};
    zarray_t* detections = apriltag_detector_detect(td, &im);
    bool found = false;
    for (int k = 0; k < zarray_size(detections) && !found; ++k) {
      apriltag_detection_t* det;
      zarray_get(detections, k, &det);
      if (det->id != 5) continue;
      apriltag_detection_info_t info{det, s.apriltag[i].marker_side, cam.fx(), cam.fy(),
                                     cam.cx(), cam.cy()};
      apriltag_pose_t pose;
      estimate_tag_pose(&info, &pose);
      // The tag frame: x right, y down the tag's image, z into the tag; the pad
      // frame: x right, y up, z out of it.
      Eigen::Matrix3d R_c_tag;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) R_c_tag(a, b) = MATD_EL(pose.R, a, b);
      R = R_c_tag * Eigen::Vector3d(1, -1, -1).asDiagonal();
      t = Eigen::Vector3d(MATD_EL(pose.t, 0, 0), MATD_EL(pose.t, 1, 0), MATD_EL(pose.t, 2, 0));
      std::free(pose.R);
      std::free(pose.t);
      found = true;
    }
    apriltag_detections_destroy(detections);
    return found;
  });
  apriltag_detector_destroy(td);
  tag36h11_destroy(tf);
}

void BM_Aruco(benchmark::State& state, const landing::Pad* pad, int width, int height) {
  Sized& s = frames_of_size(*pad, width, height);
  const auto& cam = s.renderers->camera;
  // The markers were drawn without the lens's distortion.
  const cv::Mat K = camera_matrix(cam), dist = cv::Mat::zeros(1, 5, CV_64F);
  const auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  const auto params = cv::aruco::DetectorParameters::create();
  std::vector<std::vector<cv::Point2f>> corners, rejected;
  std::vector<int> ids;
  std::vector<cv::Vec3d> rvecs, tvecs;
  run(state, s.aruco, width, height, [&](size_t i, Eigen::Matrix3d& R, Eigen::Vector3d& t) {
    cv::aruco::detectMarkers(s.aruco[i].image, dict, corners, ids, params, rejected);
    for (size_t k = 0; k < ids.size(); ++k) {
      if (ids[k] != 7) continue;
      cv::aruco::estimatePoseSingleMarkers(std::vector<std::vector<cv::Point2f>>{corners[k]},
                                           static_cast<float>(s.aruco[i].marker_side), K, dist,
                                           rvecs, tvecs);
      // ArUco's marker frame: x right, y up the marker's image, z out of it, as the pad's.
      R = rodrigues(rvecs[0]);
      t = Eigen::Vector3d(tvecs[0][0], tvecs[0][1], tvecs[0][2]);
      return true;
    }
    return false;
  });
}

}  // namespace

/// The images of one camera of the independent set (tests/vision_set, POV-Ray).
struct IndependentImages {
  std::vector<cv::Mat> images;
  std::optional<landing::CameraModel> camera;
  std::string error;
};

const IndependentImages& independent_images(const std::string& camera_file) {
  static std::map<std::string, IndependentImages> cache;
  auto [it, fresh] = cache.try_emplace(camera_file);
  IndependentImages& set = it->second;
  if (!fresh) return set;
  const auto entries = vision_set::read_manifest(VISION_SET_DIR, set.error);
  if (!entries) return set;
  set.camera = landing::CameraModel::load(std::string(VISION_SET_DIR) + "/" + camera_file, set.error);
  for (const auto& e : *entries)
    if (e.camera == camera_file)
      set.images.push_back(cv::imread(std::string(VISION_SET_DIR) + "/" + e.file, cv::IMREAD_GRAYSCALE));
  if (set.error.empty() && set.images.empty()) set.error = "no images of that camera";
  return set;
}

/// The detector on the independent image set: every image of one camera, each
/// on its own (the detector reset before it, as they are unrelated views),
/// found or not — a search each time.
void BM_AlightIndependent(benchmark::State& state, const std::string& camera_file) {
  const IndependentImages& set = independent_images(camera_file);
  std::string error;
  auto pad = landing::Pad::load(landing::Pad::default_path(), error);
  if (!set.error.empty() || !pad) return state.SkipWithError((set.error + error).c_str());
  landing::vision::PadDetector detector(*set.camera, *pad);
  size_t i = 0, found = 0, frames = 0;
  for (auto _ : state) {
    const cv::Mat& img = set.images[i++ % set.images.size()];
    detector.reset();
    found += detector.detect({img.data, img.cols, img.rows, static_cast<ptrdiff_t>(img.step)}).found;
    ++frames;
  }
  state.counters["images"] = static_cast<double>(set.images.size());
  state.counters["found"] = static_cast<double>(found) / std::max<size_t>(frames, 1);
}

/// AprilTag 3's detector over the same images: none has a tag, so this is
/// what its search of those pixels costs (quads found and refused), the
/// comparison for a search of ours.
void BM_AprilTagIndependent(benchmark::State& state, const std::string& camera_file) {
  const IndependentImages& set = independent_images(camera_file);
  if (!set.error.empty()) return state.SkipWithError(set.error.c_str());
  apriltag_family_t* tf = tag36h11_create();
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family(td, tf);
  td->nthreads = 1;
  td->quad_decimate = 2.0f;  // the library's default
  size_t i = 0, detections = 0;
  for (auto _ : state) {
    const cv::Mat& img = set.images[i++ % set.images.size()];
    image_u8_t im{img.cols, img.rows, static_cast<int32_t>(img.step), img.data};
    zarray_t* found = apriltag_detector_detect(td, &im);
    detections += zarray_size(found);
    apriltag_detections_destroy(found);
  }
  state.counters["images"] = static_cast<double>(set.images.size());
  state.counters["detections"] = static_cast<double>(detections);
  apriltag_detector_destroy(td);
  tag36h11_destroy(tf);
}

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  std::string error;
  static auto pad = landing::Pad::load(landing::Pad::default_path(), error);
  if (!pad) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  // Side by side: the four at one size, then the next size.
  using Fn = void (*)(benchmark::State&, const landing::Pad*, int, int);
  for (auto [w, h] : {std::pair{384, 288}, {640, 480}, {1280, 720}, {1920, 1080}})
    for (auto [name, fn] : {std::pair<const char*, Fn>{"BM_Alight", BM_Alight},
                            {"BM_OpenCVEllipse", BM_OpenCVEllipse},
                            {"BM_AprilTag", BM_AprilTag},
                            {"BM_Aruco", BM_Aruco}}) {
      const std::string full = std::string(name) + "/" + std::to_string(w) + "x" + std::to_string(h);
      benchmark::RegisterBenchmark(full.c_str(), fn, &*pad, w, h)->Unit(benchmark::kMillisecond);
    }
  for (const char* camera : {"cameras/pal_384x288.yaml", "cameras/wide_640x480.yaml", "cameras/hd_1280x720.yaml"}) {
    const std::string name = std::string("BM_AlightIndependent/") +
                             std::string(camera).substr(8, std::string(camera).size() - 13);
    benchmark::RegisterBenchmark(name.c_str(), BM_AlightIndependent, std::string(camera))
        ->Unit(benchmark::kMillisecond);
    const std::string peer = std::string("BM_AprilTagIndependent/") + name.substr(name.find('/') + 1);
    benchmark::RegisterBenchmark(peer.c_str(), BM_AprilTagIndependent, std::string(camera))
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
