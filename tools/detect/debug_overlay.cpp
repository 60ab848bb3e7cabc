#include "debug_overlay.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace landing::vision {
namespace {

// Colours (BGR).
const cv::Scalar kDarkTint(255, 120, 0), kContour(0, 200, 0), kEllipse(0, 230, 255),
    kTriple(255, 0, 255), kTriplet(0, 0, 255), kPad(255, 255, 0), kText(255, 255, 255);
constexpr int kShift = 4;  // sub-pixel bits of the drawing calls

class Canvas {
 public:
  Canvas(const cv::Mat& grey, const CameraModel& camera)
      : camera_(camera), scale_(std::max(1, 800 / std::max(grey.cols, 1))) {
    cv::Mat colour;
    cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
    cv::resize(colour, image_, {}, scale_, scale_, cv::INTER_NEAREST);
  }
  cv::Mat& image() { return image_; }
  int scale() const { return scale_; }

  /// A frame pixel (centre of pixel (0, 0) at (0, 0)) on the canvas, in fixed point.
  cv::Point at(const Eigen::Vector2d& p) const {
    const double k = scale_ * (1 << kShift), half = 0.5 * (scale_ - 1) * (1 << kShift);
    return {static_cast<int>(std::lround(p.x() * k + half)),
            static_cast<int>(std::lround(p.y() * k + half))};
  }
  /// An ideal (undistorted) pixel in the frame, through the lens.
  Eigen::Vector2d distorted(const Eigen::Vector2d& ideal) const {
    return camera_.to_pixel(camera_.distort(camera_.to_normalized(ideal)));
  }
  void polyline(const std::vector<Eigen::Vector2d>& frame_points, bool closed,
                const cv::Scalar& colour, int thickness = 1) {
    std::vector<cv::Point> points;
    for (const Eigen::Vector2d& p : frame_points)
      if (p.allFinite()) points.push_back(at(p));
    if (points.size() >= 2)
      cv::polylines(image_, points, closed, colour, thickness, cv::LINE_AA, kShift);
  }
  /// An ellipse given in ideal pixels, drawn where the lens puts it.
  void ellipse(const Ellipse& e, const cv::Scalar& colour, int thickness = 1) {
    std::vector<Eigen::Vector2d> points;
    const Eigen::Matrix2d S = e.shape();
    for (int i = 0; i < 48; ++i) {
      const double t = 2 * std::numbers::pi * i / 48;
      points.push_back(distorted(e.center + S * Eigen::Vector2d(std::cos(t), std::sin(t))));
    }
    polyline(points, true, colour, thickness);
  }
  void text(const std::string& line, int row) {
    const cv::Point origin(6, 18 + 18 * row);
    cv::putText(image_, line, origin, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3,
                cv::LINE_AA);
    cv::putText(image_, line, origin, cv::FONT_HERSHEY_SIMPLEX, 0.5, kText, 1, cv::LINE_AA);
  }

 private:
  const CameraModel& camera_;
  int scale_;
  cv::Mat image_;
};

/// The pass the drawing shows: the one whose contours the trace kept.
const DetectionTrace::Pass* shown_pass(const DetectionTrace& trace) {
  return trace.shown >= 0 ? &trace.passes[trace.shown] : nullptr;
}

}  // namespace

cv::Mat debug_overlay(const cv::Mat& image, const CameraModel& camera, const Pad& pad,
                      const DetectionResult& result, const DetectionTrace& trace) {
  Canvas canvas(image, camera);
  const DetectionTrace::Pass* pass = shown_pass(trace);
  // The binarisation: pixels darker than the pass's threshold, within the part it searched.
  if (pass && !pass->local) {
    cv::Mat dark = image < pass->threshold;
    cv::Mat mask = cv::Mat::zeros(image.size(), CV_8U);
    const cv::Rect part(pass->x0, pass->y0, pass->x1 - pass->x0, pass->y1 - pass->y0);
    dark(part).copyTo(mask(part));
    cv::resize(mask, mask, canvas.image().size(), 0, 0, cv::INTER_NEAREST);
    cv::Mat tinted = canvas.image().clone();
    tinted.setTo(kDarkTint, mask);
    cv::addWeighted(canvas.image(), 0.6, tinted, 0.4, 0, canvas.image());
  }
  if (pass && (pass->x0 > 0 || pass->y0 > 0 || pass->x1 < image.cols || pass->y1 < image.rows))
    canvas.polyline({{pass->x0 - 0.5, pass->y0 - 0.5},
                     {pass->x1 - 0.5, pass->y0 - 0.5},
                     {pass->x1 - 0.5, pass->y1 - 0.5},
                     {pass->x0 - 0.5, pass->y1 - 0.5}},
                    true, kText);
  for (const auto& c : trace.contours) canvas.polyline(c, true, kContour);
  for (const MeasuredEllipse& e : trace.ellipses) canvas.ellipse(e.fit.ellipse, kEllipse);
  if (pass)
    for (const auto& t : pass->identify.triple_ellipses) {
      std::vector<Eigen::Vector2d> corners;
      for (const int i : t)
        if (i >= 0 && i < static_cast<int>(trace.ellipses.size()))
          corners.push_back(canvas.distorted(trace.ellipses[i].fit.ellipse.center));
      canvas.polyline(corners, true, kTriple);
    }

  std::vector<std::string> lines;
  char line[256];
  if (result.found) {
    // The pad where the pose puts it, every disc and inner disc.
    const Eigen::Matrix3d R = result.pose.pose.R();
    for (const PadDisc& d : pad.discs())
      for (const double r : {d.radius, d.inner_radius}) {
        if (r <= 0) continue;
        std::vector<Eigen::Vector2d> points;
        for (int i = 0; i < 48; ++i) {
          const double t = 2 * std::numbers::pi * i / 48;
          const Eigen::Vector3d p =
              R * Eigen::Vector3d(d.center.x() + r * std::cos(t), d.center.y() + r * std::sin(t), 0) +
              result.pose.pose.t;
          if (auto px = camera.project(p)) points.push_back(*px);
        }
        canvas.polyline(points, true, kPad);
      }
    std::vector<Eigen::Vector2d> base;
    for (const PadMatch& m : result.matches)
      if (m.triplet == result.triplet && !m.inner && m.ellipse >= 0 &&
          m.ellipse < static_cast<int>(trace.ellipses.size()))
        base.push_back(canvas.distorted(trace.ellipses[m.ellipse].fit.ellipse.center));
    canvas.polyline(base, true, kTriplet, 2);
    const Eigen::Vector3d c = result.pose.pose.camera_position();
    std::snprintf(line, sizeof line, "found: triplet %d, %d circles, rms %.2f px, range %.2f m",
                  result.triplet, result.ellipses_used, result.pose.rms_px, c.norm());
    lines.push_back(line);
  } else {
    lines.push_back("no pad: " + trace.reason);
  }
  for (const DetectionTrace::Pass& p : trace.passes) {
    std::snprintf(line, sizeof line, "%s T=%.0f%s: %d contours, %d ellipses, %d triples, %d hyp%s",
                  p.name, p.threshold, p.local ? " local" : "", p.contours, p.ellipses,
                  p.identify.triples, p.identify.hypotheses, p.found ? " -> pad" : "");
    lines.push_back(line);
  }
  for (size_t i = 0; i < lines.size(); ++i) canvas.text(lines[i], static_cast<int>(i));
  return canvas.image();
}

}  // namespace landing::vision
