#include <vision/pad_detector.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace landing::vision {
namespace {

/// The colour of the pad at p (true: black) and how far p is from an edge
/// between colours (disc and inner-disc boundaries, the square's border) [m].
bool pad_colour(const Pad& pad, const Eigen::Vector2d& p, double& clearance) {
  bool black = false;
  clearance = pad.size() / 2 - std::max(std::abs(p.x()), std::abs(p.y()));
  for (const PadDisc& d : pad.discs()) {
    const double r = (p - d.center).norm();
    clearance = std::min(clearance, std::abs(r - d.radius));
    if (d.inner_radius > 0) clearance = std::min(clearance, std::abs(r - d.inner_radius));
    if (r < d.radius && r >= d.inner_radius) black = true;
  }
  return black;
}

}  // namespace

PadDetector::PadDetector(const CameraModel& camera, const Pad& pad, DetectorOptions options)
    : camera_(camera),
      pad_(pad),
      options_(options),
      undistort_(camera),
      extractor_(options.contours) {
  // Where to read the pattern's black and white levels: points well inside
  // one colour, around every disc.
  for (const PadDisc& d : pad_.discs()) {
    std::vector<Eigen::Vector2d> candidates;
    if (d.inner_radius > 0) {
      candidates.push_back(d.center);
      for (int i = 0; i < 8; ++i) {
        const double a = i * M_PI / 4;
        candidates.push_back(d.center + 0.5 * (d.radius + d.inner_radius) *
                                            Eigen::Vector2d(std::cos(a), std::sin(a)));
      }
    } else {
      candidates.push_back(d.center);
      for (int i = 0; i < 6; ++i) {
        const double a = i * M_PI / 3;
        candidates.push_back(d.center +
                             0.45 * d.radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
      }
    }
    for (int i = 0; i < 8; ++i) {
      const double a = (i + 0.5) * M_PI / 4;
      candidates.push_back(d.center + 1.45 * d.radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
    for (const Eigen::Vector2d& p : candidates) {
      double clearance;
      const bool black = pad_colour(pad_, p, clearance);
      if (clearance >= 0.2 * d.radius) level_samples_.push_back(LevelSample{p, clearance, black});
    }
  }
  contours_.cracks.reserve(1 << 16);
}

void PadDetector::reset() {
  pattern_threshold_.reset();
  lit_levels_.reset();
  window_.reset();
  frames_lost_ = 0;
}

std::optional<MeasuredEllipse> PadDetector::measure(const Contour& c, double threshold,
                                                    bool local) {
  points_.clear();
  const uint32_t most = options_.max_fit_points;
  const uint32_t step = most > 0 ? (c.length() + most - 1) / most : 1;
  if (local)
    local_edge_points(view_, contours_, c, points_, step);
  else
    edge_points(view_, contours_, c, threshold, points_, step);
  for (Eigen::Vector2d& p : points_) p = undistort_(p + origin_);
  auto fit = fit_ellipse(points_, options_.fit);
  if (!fit) return std::nullopt;
  if (options_.curvature_bias != 0) {
    Ellipse& e = fit->ellipse;
    const double a = e.a, b = e.b;
    e.a = a + options_.curvature_bias * a / (b * b);
    e.b = b + options_.curvature_bias * b / (a * a);
    fit->conic = conic_from_ellipse(e);
    fit->conic /= fit->conic.norm();
  }
  MeasuredEllipse m;
  m.fit = *fit;
  m.hole = c.is_hole();
  m.sigma_center = options_.noise.sigma_center(fit->rms_residual, fit->points);
  m.sigma_axis = options_.noise.sigma_axis(fit->rms_residual, fit->points);
  return m;
}

void PadDetector::fit_contours(double threshold, bool local) {
  extractor_.extract(view_, threshold, contours_);
  ellipses_.clear();
  for (size_t i = 0; i < contours_.contours.size(); ++i) {
    const Contour& c = contours_.contours[i];
    // Fewer than four enclosed pixels: noise, whatever its outline.
    if (std::abs(c.area) < 4) continue;
    auto m = measure(c, threshold, local);
    if (!m) continue;
    m->contour = static_cast<int>(i);
    ellipses_.push_back(*m);
  }
}

std::optional<PadDetector::Window> PadDetector::pad_box(const PadPose& pose, double grow,
                                                       double least, int width,
                                                       int height) const {
  // The circle around every disc, 16 points of it (the lens bends lines).
  double r = 0;
  for (const PadDisc& d : pad_.discs()) r = std::max(r, d.center.norm() + d.radius);
  const Eigen::Matrix3d R = pose.R();
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  constexpr int kPoints = 16;
  for (int i = 0; i < kPoints; ++i) {
    const double a = 2 * M_PI * i / kPoints;
    const Eigen::Vector3d pc = R * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0) + pose.t;
    if (!(pc.z() > 0)) return std::nullopt;
    const auto px = camera_.project(pc);
    if (!px) return std::nullopt;
    x0 = std::min(x0, px->x());
    x1 = std::max(x1, px->x());
    y0 = std::min(y0, px->y());
    y1 = std::max(y1, px->y());
  }
  const double g = std::max(least, grow * std::max(x1 - x0, y1 - y0));
  const auto clip = [](double v, int size) {
    return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(size)));
  };
  Window w;
  w.x0 = clip(std::floor(x0 - g), width);
  w.y0 = clip(std::floor(y0 - g), height);
  w.x1 = clip(std::ceil(x1 + g) + 1, width);
  w.y1 = clip(std::ceil(y1 + g) + 1, height);
  return w;
}

std::optional<PadDetector::Window> PadDetector::window_for(const PadPose& pose, int width,
                                                          int height) const {
  if (!(options_.window_margin > 0)) return std::nullopt;
  const auto w =
      pad_box(pose, options_.window_margin, options_.window_margin_px, width, height);
  if (!w) return std::nullopt;
  // Worth it only when it leaves out much of the frame.
  const double area = static_cast<double>(w->x1 - w->x0) * (w->y1 - w->y0);
  if (w->x1 - w->x0 < 8 || w->y1 - w->y0 < 8 || area > 0.6 * width * height) return std::nullopt;
  return w;
}

bool PadDetector::window_holds(const Window& window, const PadPose& pose, int width,
                               int height) const {
  // The pad's discs where the pose found in the window puts them, and a few
  // pixels around them, within the frame: all inside the window, or what the
  // window held may have been a part of the pad mistaken for it.
  constexpr double kClearancePx = 2;
  const auto box = pad_box(pose, 0, kClearancePx, width, height);
  return box && box->x0 >= window.x0 && box->y0 >= window.y0 && box->x1 <= window.x1 &&
         box->y1 <= window.y1;
}

bool PadDetector::pattern_levels(const GreyView& image, const PadPose& pose, double& white,
                                 double& black, double& lit_black) {
  const Eigen::Matrix3d R = pose.R();
  const double f = std::sqrt(camera_.fx() * camera_.fy());
  white_values_.clear();
  black_values_.clear();
  for (const LevelSample& s : level_samples_) {
    const Eigen::Vector3d pc = R * Eigen::Vector3d(s.p.x(), s.p.y(), 0) + pose.t;
    if (pc.z() <= 0) continue;
    // Clearance in pixels, shrunk by the foreshortening of the pad plane.
    const double incidence = std::abs(R.col(2).dot(pc.normalized()));
    if (s.clearance * f / pc.z() * incidence < 1.5) continue;
    const auto px = camera_.project(pc);
    if (!px || px->x() < 1 || px->y() < 1 || px->x() > image.width - 2 ||
        px->y() > image.height - 2)
      continue;
    (s.black ? black_values_ : white_values_).push_back(sample(image, *px));
  }
  if (white_values_.size() < 3 || black_values_.size() < 3) return false;
  white = median(white_values_);
  black = median(black_values_);
  // The black in full light: shadowed samples are the darker ones.
  std::sort(black_values_.begin(), black_values_.end());
  lit_black = black_values_[black_values_.size() * 9 / 10];
  return white - black >= options_.min_pattern_contrast;
}

std::optional<PoseResult> PadDetector::final_pose(const Identification& id,
                                                  const std::vector<MeasuredEllipse>& ellipses,
                                                  const PadPose& initial, int& used) const {
  std::vector<CircleObservation> obs;
  PoseOptions po;
  if (options_.mode == DetectorMode::kPaper) {
    po.residuals = PoseResiduals::kPaper;
    for (const PadMatch& m : id.base) obs.push_back(observation(pad_, m, ellipses[m.ellipse]));
  } else {
    po.residuals = PoseResiduals::kShape;
    po.huber = options_.huber;
    for (const PadMatch& m : id.matches)
      if (m.ellipse >= 0) obs.push_back(observation(pad_, m, ellipses[m.ellipse]));
  }
  used = static_cast<int>(obs.size());
  return refine_pose(camera_.K(), obs, initial, po);
}

std::optional<PadDetector::Found> PadDetector::find(const GreyView& image,
                                                    const std::optional<Window>& window,
                                                    double threshold, bool local,
                                                    DetectionResult& out) {
  view_ = image;
  origin_.setZero();
  if (window) {
    view_.data = image.data + window->y0 * image.stride + window->x0;
    view_.width = window->x1 - window->x0;
    view_.height = window->y1 - window->y0;
    origin_ = Eigen::Vector2d(window->x0, window->y0);
  }
  fit_contours(threshold, local);
  out.threshold = threshold;
  out.contours = static_cast<int>(contours_.contours.size());
  out.ellipses = static_cast<int>(ellipses_.size());
  auto id = identify_pad(ellipses_, pad_, camera_, options_.identify);
  if (!id) return std::nullopt;
  out.hypotheses += id->hypotheses;
  Found f{*id, {}, 0};
  auto pose = final_pose(f.id, ellipses_, f.id.pose.pose, f.used);
  if (!pose) return std::nullopt;
  f.pose = *pose;
  return f;
}

double PadDetector::shadow_pass_threshold(const GreyView& image, double lit_white,
                                     double lit_black) {
  // The emptiest level between the lit black and a shadowed white: the
  // histogram's fullest level within the lowest `shadow_threshold` of the lit
  // contrast above the black (the shadowed white), then its emptiest level
  // below that, at least `shadow_margin` above the black.
  level_histogram(image, 1, histogram_);
  const int first = std::clamp(static_cast<int>(std::ceil(lit_black + options_.shadow_margin)), 1, 254);
  const int last = std::clamp(
      static_cast<int>(lit_black + options_.shadow_threshold * (lit_white - lit_black)), first, 255);
  const int peak = static_cast<int>(
      std::max_element(histogram_.begin() + first + 1, histogram_.begin() + last + 1) -
      histogram_.begin());
  const int best = static_cast<int>(
      std::min_element(histogram_.begin() + first, histogram_.begin() + std::max(peak, first + 1)) -
      histogram_.begin());
  return best;  // levels below `best` are dark
}

DetectionResult PadDetector::detect(const GreyView& image) {
  DetectionResult out;
  // The brightest surface, where the threshold or the report needs it.
  std::optional<SurfaceLevels> surface;
  const auto brightest = [&]() -> const SurfaceLevels& {
    if (!surface) surface = brightest_surface(image, options_.surface);
    return *surface;
  };
  const bool recent = frames_lost_ <= options_.hold_frames;
  double threshold;
  if (options_.fixed_threshold > 0)
    threshold = options_.fixed_threshold;
  else if (pattern_threshold_ && recent)
    threshold = *pattern_threshold_;
  else
    threshold = brightest().threshold;

  // Where the last frame's pose puts the pad first, then the whole frame.
  std::optional<Found> found;
  if (window_ && frames_lost_ == 0) {
    found = find(image, window_, threshold, false, out);
    if (found && !window_holds(*window_, found->pose.pose, image.width, image.height))
      found.reset();
    out.windowed = found.has_value();
  }
  window_.reset();
  if (!found) found = find(image, std::nullopt, threshold, false, out);
  // Searching (no pattern levels to go by): the brightest surface may not be
  // the pad's white — the sky low over the horizon, snow. Lower thresholds then.
  const bool searching = options_.fixed_threshold <= 0 && !(pattern_threshold_ && recent);
  for (size_t i = 0; !found && searching && i < options_.search_threshold_factors.size(); ++i)
    found = find(image, std::nullopt, threshold * options_.search_threshold_factors[i], false, out);
  bool shadow_pass = false;
  if (!found && options_.fixed_threshold <= 0 && options_.shadow_threshold > 0 && lit_levels_ &&
      frames_lost_ <= options_.shadow_hold_frames) {
    // A shadow across the pattern (the helicopter's own, low over the pad) can
    // darken its white below the threshold, so that black discs and the shadow
    // merge into shapes that are no ellipses. The shadowed white stays lighter
    // than the black in full light: trace just above that black, where the
    // shadow is light and every disc dark, and place each edge point at the
    // mid-level of its own neighbourhood.
    const auto [lit_white, lit_black] = *lit_levels_;
    const double low = shadow_pass_threshold(image, lit_white, lit_black);
    if (low < threshold) {
      const double edge = extractor_.options().min_edge_strength;
      extractor_.options().min_edge_strength = std::min(edge, options_.shadow_edge_strength);
      found = find(image, std::nullopt, low, true, out);
      extractor_.options().min_edge_strength = edge;
      shadow_pass = found.has_value();
    }
  }
  if (!found) {
    ++frames_lost_;
    out.background = brightest().white;
    return out;
  }
  const Identification* id = &found->id;
  std::optional<PoseResult> pose = found->pose;
  int used = found->used;
  std::vector<PadMatch> matches = id->matches;
  out.shadow_pass = shadow_pass;

  // The pattern's own levels: the threshold for the next frame, and for this
  // one if it moved enough to shift the edges.
  double white = 0, black = 0, lit_black = 0;
  if (options_.fixed_threshold <= 0 &&
      pattern_levels(image, pose->pose, white, black, lit_black)) {
    const double mid = 0.5 * (white + black);
    if (!shadow_pass && std::abs(mid - threshold) > options_.rethreshold * (white - black)) {
      std::vector<MeasuredEllipse> refitted = ellipses_;
      Identification kept = *id;
      kept.matches.clear();
      bool base_ok = true;
      for (const PadMatch& m : id->matches) {
        const Contour& c = contours_.contours[ellipses_[m.ellipse].contour];
        if (auto e = measure(c, mid, false)) {
          e->contour = ellipses_[m.ellipse].contour;
          refitted[m.ellipse] = *e;
          kept.matches.push_back(m);
        } else {
          for (const PadMatch& b : id->base) base_ok = base_ok && b.ellipse != m.ellipse;
        }
      }
      if (!base_ok) kept.matches.clear();
      int used2 = 0;
      auto pose2 =
          kept.matches.empty() ? std::nullopt : final_pose(kept, refitted, pose->pose, used2);
      if (pose2) {
        pose = pose2;
        used = used2;
        matches = kept.matches;
        ellipses_ = std::move(refitted);
        out.threshold = mid;
      }
    }
    pattern_threshold_ = mid;
    // The levels in full light, for a shadow pass: from frames that did not
    // need one (a shadowed pattern's median white is no longer the lit white).
    if (!shadow_pass) lit_levels_ = std::pair{white, lit_black};
    out.background = white;
    out.black = black;
  } else {
    out.background = brightest().white;
  }
  frames_lost_ = 0;
  window_ = window_for(pose->pose, image.width, image.height);
  out.found = true;
  out.triplet = id->triplet;
  out.pose = *pose;
  out.ellipses_used = used;
  if (options_.mode == DetectorMode::kPaper)
    out.matches.assign(id->base.begin(), id->base.end());
  else
    out.matches = std::move(matches);
  if (auto c = camera_.project(pose->pose.t)) out.center_px = *c;
  return out;
}

}  // namespace landing::vision
