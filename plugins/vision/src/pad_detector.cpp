#include <vision/pad_detector.hpp>

#include <vision/denoise.hpp>

#include <landing/angles.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string_view>
#include <tuple>

namespace landing::vision {
namespace {

/// How far a pass got: contours, ellipses, triples, hypotheses, a pose.
int progress(const DetectionTrace::Pass& p) {
  return p.refused ? 5 : p.identify.hypotheses > 0 ? 4 : p.identify.triples > 0 ? 3 : p.ellipses > 0 ? 2
         : p.contours > 0                                          ? 1
                                                                   : 0;
}

/// The pass that got furthest; of those, the one with the most to show.
auto weight(const DetectionTrace::Pass& p) {
  return std::tuple(p.found, progress(p), p.identify.hypotheses, p.identify.triples, p.ellipses);
}

}  // namespace

std::string describe_miss(const DetectionTrace& trace) {
  if (trace.passes.empty()) return "no pass ran";
  const DetectionTrace::Pass* best = &trace.passes.front();
  for (const DetectionTrace::Pass& p : trace.passes)
    if (weight(p) > weight(*best)) best = &p;
  const DetectionTrace::Pass& p = *best;
  const IdentifyStats& s = p.identify;
  char line[320];
  int n = std::snprintf(line, sizeof line, "%zu pass%s; the furthest, %s at threshold %.0f: ",
                        trace.passes.size(), trace.passes.size() == 1 ? "" : "es", p.name,
                        p.threshold);
  const auto add = [&](const char* format, auto... values) {
    if (n >= 0 && n < static_cast<int>(sizeof line))
      n += std::snprintf(line + n, sizeof line - n, format, values...);
  };
  if (p.refused) {
    add("a pose found and refused: %s", p.refused);
    if (std::string_view(p.refused) == "pattern")
      add(" (%d of %d discs in view dark against their white, %d centres of the wrong colour)",
          p.pattern.contrasted, p.pattern.expected, p.pattern.contradicted);
  } else if (p.contours == 0)
    add("%s", "no contour with enough contrast");
  else if (p.ellipses == 0)
    add("%d contours, none an ellipse", p.contours);
  else if (s.triples == 0)
    add("%d contours, %d ellipses (%d dark discs), no three shaped like a triplet", p.contours,
        p.ellipses, s.discs);
  else {
    add("%d ellipses, %d triples, %d hypotheses:", p.ellipses, s.triples, s.hypotheses);
    if (s.bad_fits) add(" %d fit no pose,", s.bad_fits);
    if (s.contradicted) add(" %d contradicted by the pad,", s.contradicted);
    if (s.missed) add(" %d missed too much of it,", s.missed);
    if (s.ambiguous) add(" %d triples ambiguous,", s.ambiguous);
    if (s.conflicts) add("%s", " refused beside a larger look-alike,");
    if (n > 0 && n < static_cast<int>(sizeof line) && line[n - 1] == ',') line[--n] = '\0';
  }
  return line;
}

PadDetector::PadDetector(const CameraModel& camera, const Pad& pad, DetectorOptions options)
    : camera_(camera),
      pad_(pad),
      options_(options),
      undistort_(camera),
      extractor_(options.contours),
      pattern_(pad) {
  contours_.cracks.reserve(1 << 16);
}

void PadDetector::reset() {
  last_pose_.reset();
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
  if (local) {
    local_edge_points(view_, contours_, c, points_, step);
  } else if (options_.contour_levels) {
    // At the contour's own mid-level: a threshold off it dilates or erodes
    // every shape alike (by up to σ per tenth of the contrast on a blurred edge).
    const EdgeProfile p = edge_profile(view_, contours_, c, edge_reach_, kLevelCracks);
    const double level = p.samples > 0 ? p.mid_level() : threshold;
    edge_points(view_, contours_, c, level, points_, step, edge_reach_);
  } else {
    edge_points(view_, contours_, c, threshold, points_, step);
  }
  for (Eigen::Vector2d& p : points_) p = undistort_(p + origin_);
  FitRejection why = FitRejection::kNone;
  auto fit = fit_ellipse(points_, options_.fit, true, &why);
  // An outline that is no ellipse may be one that something touches (a
  // shadow's bar, a skid): the ellipse most of its points fit, a few a frame.
  if (!fit && (why == FitRejection::kResidual || why == FitRejection::kArea) && robust_left_ > 0) {
    --robust_left_;
    fit = fit_ellipse_robust(points_, options_.fit, options_.robust, c.begin, robust_points_);
  }
  if (!fit) return std::nullopt;
  if (curvature_bias_ != 0) {
    Ellipse& e = fit->ellipse;
    const double a = e.a, b = e.b;
    e.a = a + curvature_bias_ * a / (b * b);
    e.b = b + curvature_bias_ * b / (a * a);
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

double PadDetector::frame_blur(int reach) const {
  // The same lens for the whole frame: the median over its longest contours.
  constexpr uint32_t kLeastCracks = 40;
  constexpr size_t kMost = 5;  // contours, each read at 32 cracks
  double blurs[kMost];
  size_t n = 0;
  for (const Contour& c : contours_.contours)
    if (c.length() >= kLeastCracks && n < kMost) {
      const EdgeProfile p = edge_profile(view_, contours_, c, reach, 32);
      if (p.samples > 0) blurs[n++] = p.blur;
    }
  if (n == 0) return options_.sharp_edge_blur;
  std::nth_element(blurs, blurs + n / 2, blurs + n);
  return blurs[n / 2];
}

void PadDetector::measure_blur() {
  // The lens does not change from frame to frame: while the pad is tracked,
  // the blur measured a few frames ago serves.
  if (frames_lost_ == 0 && last_pose_ && frames_since_blur_ < kBlurEveryFrames) {
    ++frames_since_blur_;
    return;
  }
  frames_since_blur_ = 0;
  // A wider look where the edges are wide: the levels beside an edge blurred
  // by σ are reached about 2.5 σ from it.
  double blur = frame_blur(kProfileReach);
  edge_reach_ = kProfileReach;
  // Within kProfileReach the blur of σ ≤ 1.4 px reads true; beyond, look wider.
  const int wide = std::min(kMostProfileReach, static_cast<int>(std::ceil(2.5 * blur)) + 1);
  if (blur > kWideBlur && wide > edge_reach_) {
    blur = frame_blur(wide);
    edge_reach_ = wide;
  }
  blur_ = blur;
  const double sharp = options_.sharp_edge_blur;
  curvature_bias_ = options_.curvature_bias == 0
                        ? 0
                        : options_.curvature_bias + std::max(0.0, 0.5 * (blur * blur - sharp * sharp));
}

void PadDetector::fit_contours(double threshold, bool local) {
  extractor_.extract(view_, threshold, contours_);
  measure_blur();
  robust_left_ = options_.robust_fits;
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
  if (options_.edge_offset) correct_edge_offset();
}

void PadDetector::correct_edge_offset() {
  // A coded disc's two edges, its outline and its hole's, move the same
  // distance δ towards the dark side when the edge is placed off the light's
  // true mid-level (a camera's gamma curve on a blurred edge, flare): the disc
  // shrinks by δ, the hole grows by δ. The pad file knows the holes' ratios c:
  // with the radii ρ = √(l_a l_b) measured, (ρ_h − δ) = c (ρ_d + δ), so
  // δ = (ρ_h − c ρ_d) / (1 + c), the median over the frame's coded discs.
  double offsets[kMostOffsets];
  int n = 0;
  const auto& ratios = pad_.inner_ratios();
  for (const MeasuredEllipse& d : ellipses_) {
    if (d.hole || n == kMostOffsets) continue;
    const Ellipse& e = d.fit.ellipse;
    if (e.b < options_.edge_offset_min_px) continue;
    for (const MeasuredEllipse& h : ellipses_) {
      if (!h.hole) continue;
      const Ellipse& g = h.fit.ellipse;
      if ((g.center - e.center).norm() > 0.6 + 0.15 * e.b || g.a > 0.9 * e.a) continue;
      const double rd = std::sqrt(e.a * e.b), rh = std::sqrt(g.a * g.b);
      // The code whose ratio is nearest, if near enough to be that one.
      double c = 0;
      for (size_t k = 1; k < ratios.size(); ++k)
        if (std::abs(rh / rd - ratios[k]) < std::abs(rh / rd - c)) c = ratios[k];
      // A ring thin for the blur is lighter than the black: its edges meet.
      const bool thick = (1 - c) * rd >= kOffsetRingBlurs * blur_;
      if (c > 0 && thick && std::abs(rh / rd - c) < kOffsetRatioTolerance && n < kMostOffsets)
        offsets[n++] = (rh - c * rd) / (1 + c);
    }
  }
  edge_offset_ = 0;
  if (n == 0) return;
  std::nth_element(offsets, offsets + n / 2, offsets + n);
  edge_offset_ = std::clamp(offsets[n / 2], -kMostOffsetPx, kMostOffsetPx);
  if (std::abs(edge_offset_) < kLeastOffsetPx) return;
  for (MeasuredEllipse& m : ellipses_) {
    Ellipse& e = m.fit.ellipse;
    const double grow = m.hole ? -edge_offset_ : edge_offset_;
    if (e.b + grow < 0.5) continue;
    e.a += grow;
    e.b += grow;
    m.fit.conic = conic_from_ellipse(e);
    m.fit.conic /= m.fit.conic.norm();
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
    const double a = 2 * std::numbers::pi * i / kPoints;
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

std::vector<CircleObservation> PadDetector::observations(
    const Identification& id, const std::vector<MeasuredEllipse>& ellipses) const {
  std::vector<CircleObservation> obs;
  if (options_.mode == DetectorMode::kPaper) {
    for (const PadMatch& m : id.base) obs.push_back(observation(pad_, m, ellipses[m.ellipse]));
  } else {
    for (const PadMatch& m : id.matches)
      if (m.ellipse >= 0) obs.push_back(observation(pad_, m, ellipses[m.ellipse]));
  }
  return obs;
}

PoseOptions PadDetector::final_pose_options() const {
  PoseOptions po;
  if (options_.mode == DetectorMode::kPaper) {
    po.residuals = PoseResiduals::kPaper;
  } else {
    po.residuals = PoseResiduals::kShape;
    po.huber = options_.huber;
  }
  return po;
}

std::optional<PoseResult> PadDetector::final_pose(const Identification& id,
                                                  const std::vector<MeasuredEllipse>& ellipses,
                                                  const PadPose& initial, int& used) const {
  const std::vector<CircleObservation> obs = observations(id, ellipses);
  used = static_cast<int>(obs.size());
  return refine_pose(camera_.K(), obs, initial, final_pose_options());
}

std::optional<PadDetector::Found> PadDetector::find(const char* pass, const GreyView& image,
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
  IdentifyStats stats;
  auto id = identify_pad(ellipses_, pad_, camera_, options_.identify, blur_, &stats,
                         trace_ != nullptr);
  out.hypotheses += stats.hypotheses;
  std::optional<Found> f;
  if (id) {
    f = Found{*id, {}, 0, id->matches, {}, {}, false, local};
    if (auto pose = final_pose(f->id, ellipses_, f->id.pose.pose, f->used))
      f->pose = *pose;
    else
      f.reset();
  }
  const char* refused = f ? verify(image, *f, out) : nullptr;
  if (refused) {
    out.refused = refused;
    ++refusals_;
  }
  if (trace_) {
    trace_pass(pass, threshold, local, f && !refused, stats);
    DetectionTrace::Pass& p = trace_->passes.back();
    p.x0 = static_cast<int>(origin_.x());
    p.y0 = static_cast<int>(origin_.y());
    p.x1 = p.x0 + view_.width;
    p.y1 = p.y0 + view_.height;
    p.refused = refused;
    if (f) p.pattern = f->pattern;
  }
  if (refused) return std::nullopt;
  return f;
}

// Samples for the verification this many blurs from an edge: a dark ring of
// width w blurred by σ keeps 84 % of its contrast at its middle for w = 2.4 σ.
constexpr double kVerifyClearBlurs = 1.2;

const char* PadDetector::verify(const GreyView& image, Found& f, DetectionResult& out) {
  // The pattern where the pose puts it.
  pattern_.look(image, camera_, f.pose.pose);
  f.has_levels = pattern_.levels(f.levels);
  if (!options_.verify) return nullptr;
  if (!f.has_levels) return "pattern";
  f.pattern = pattern_.check(f.levels, kVerifyClearBlurs * blur_, options_.verify_contrast);
  out.pattern = f.pattern;
  if (!f.pattern.holds(options_.verify_share)) return "pattern";
  if (position_sigma(f.pose) > options_.max_position_sigma * f.pose.pose.t.norm()) return "uncertain";
  // A pose that continues the last frame's verified one is that pose's
  // identification and tilt: neither changes from one frame to the next.
  if (continues_last_pose(f.pose.pose)) return nullptr;
  if (const char* r = disagreeing_triplets(f)) return r;
  return resolve_tilt(f);
}

double PadDetector::position_sigma(const PoseResult& pose) {
  // The covariance of the σ-weighted fit, scaled by its residuals' own level
  // where that is worse than the σ say; the camera centre −Rᵀt moves with t
  // and, by the range, with the rotation.
  const double scale = std::max(1.0, pose.rms_whitened * pose.rms_whitened);
  const double t = pose.covariance.block<3, 3>(3, 3).trace();
  const double r = pose.covariance.block<3, 3>(0, 0).trace() * pose.pose.t.squaredNorm();
  return std::sqrt(scale * (t + r));
}

bool PadDetector::continues_last_pose(const PadPose& pose) const {
  if (!last_pose_ || frames_lost_ > 0) return false;
  const Eigen::AngleAxisd turn(pose.R() * last_pose_->R().transpose());
  const Eigen::Vector3d c = pose.camera_position(), c0 = last_pose_->camera_position();
  return std::abs(turn.angle()) <= options_.continue_deg * landing::kDeg &&
         (c - c0).norm() <= options_.continue_range * c0.norm();
}

const char* PadDetector::disagreeing_triplets(const Found& f) const {
  // Each other triplet matched whole, on its own, must see the pad centre at
  // the distance and in the direction the pose does. Its tilt alone is weak
  // (a small triplet seen from above), its scale is not: a triplet taken for
  // its neighbour is off by a factor of two.
  const double range = f.pose.pose.t.norm();
  const Eigen::Matrix3d K = camera_.K();
  PoseOptions paper;
  paper.residuals = PoseResiduals::kPaper;
  for (const PadTriplet& t : pad_.triplets()) {
    if (t.id == f.id.triplet) continue;
    std::array<CircleObservation, 3> obs;
    int n = 0;
    for (const PadMatch& m : f.matches)
      if (m.triplet == t.id && !m.inner && n < 3) obs[n++] = observation(pad_, m, ellipses_[m.ellipse]);
    if (n < 3) continue;
    const auto alone = refine_pose(K, obs, f.pose.pose, paper);
    if (!alone) return "triplets disagree";
    const Eigen::Vector3d& t_k = alone->pose.t;
    const double angle = std::acos(std::clamp(t_k.normalized().dot(f.pose.pose.t.normalized()), -1.0, 1.0));
    if (!(std::abs(t_k.norm() / range - 1) <= options_.agree_scale) ||
        !(angle <= options_.agree_direction_deg * landing::kDeg))
      return "triplets disagree";
  }
  return nullptr;
}

// The other tilt starts where weak perspective puts it, a few iterations from
// its minimum.
constexpr int kTiltIterations = 12;

const char* PadDetector::resolve_tilt(Found& f) const {
  const std::vector<CircleObservation> obs = observations(f.id, ellipses_);
  PoseOptions options = final_pose_options();
  options.max_iterations = kTiltIterations;
  const auto other = refine_pose(camera_.K(), obs, mirrored_tilt(f.pose.pose), options);
  if (!other || !(other->pose.t.z() > 0) || other->pose.R().col(2).dot(other->pose.t) >= 0)
    return nullptr;  // no other pose with the printed face towards the camera
  const Eigen::AngleAxisd turn(other->pose.R() * f.pose.pose.R().transpose());
  if (std::abs(turn.angle()) < options_.tilt_same_deg * landing::kDeg) return nullptr;
  // How differently the two poses draw the circles matched.
  double separation = 0;
  const Eigen::Matrix3d K = camera_.K();
  for (const CircleObservation& o : obs) {
    const auto a = predict_ellipse(K, f.pose.pose, o.center_p, o.radius);
    const auto b = predict_ellipse(K, other->pose, o.center_p, o.radius);
    if (!a || !b) return nullptr;
    separation = std::max({separation, (a->center - b->center).norm(), std::abs(a->a - b->a),
                           std::abs(a->b - b->b)});
  }
  if (separation < options_.tilt_separation_px) return "tilt ambiguous";
  // The costs' difference in units of the better fit's own residual level
  // (the σ of the circles rescaled by its RMS): a χ² of one degree of freedom.
  const auto preference = [](const PoseResult& better, const PoseResult& worse) {
    const int dof = std::max(better.residuals - 6, 1);
    return (worse.cost - better.cost) / std::max(better.cost / dof, 1e-12);
  };
  if (other->cost < f.pose.cost) {
    if (preference(*other, f.pose) < options_.tilt_decisive) return "tilt ambiguous";
    f.pose = *other;  // the other tilt explains the circles far better
    return nullptr;
  }
  return preference(f.pose, *other) < options_.tilt_decisive ? "tilt ambiguous" : nullptr;
}

void PadDetector::trace_pass(const char* name, double threshold, bool local, bool found,
                             const IdentifyStats& stats) {
  DetectionTrace::Pass p;
  p.name = name;
  p.threshold = threshold;
  p.local = local;
  p.contours = static_cast<int>(contours_.contours.size());
  p.ellipses = static_cast<int>(ellipses_.size());
  p.identify = stats;
  p.found = found;
  trace_->passes.push_back(p);
  // What the drawing shows: the pass that found the pad, else the one that got furthest.
  if (trace_->shown >= 0 && !(weight(p) > weight(trace_->passes[trace_->shown]))) return;
  trace_->shown = static_cast<int>(trace_->passes.size()) - 1;
  trace_->contours.clear();
  for (const Contour& c : contours_.contours) {
    std::vector<Eigen::Vector2d> points;
    if (local)
      local_edge_points(view_, contours_, c, points);
    else
      edge_points(view_, contours_, c, threshold, points);
    for (Eigen::Vector2d& q : points) q += origin_;
    trace_->contours.push_back(std::move(points));
  }
  trace_->ellipses = ellipses_;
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

double PadDetector::initial_threshold(const GreyView& image, const SurfaceLevels*& surface) {
  if (options_.fixed_threshold > 0) return options_.fixed_threshold;
  if (pattern_threshold_ && frames_lost_ <= options_.hold_frames) return *pattern_threshold_;
  surface_ = brightest_surface(image, options_.surface);
  surface = &*surface_;
  return surface_->threshold;
}

std::optional<PadDetector::Found> PadDetector::search(const GreyView& image, double threshold,
                                                      DetectionResult& out) {
  // Where the last frame's pose puts the pad first, then the whole frame.
  std::optional<Found> found;
  if (window_ && frames_lost_ == 0) {
    found = find("window", image, window_, threshold, false, out);
    if (found && !window_holds(*window_, found->pose.pose, image.width, image.height))
      found.reset();
    out.windowed = found.has_value();
  }
  window_.reset();
  if (found) return found;
  if ((found = find("frame", image, std::nullopt, threshold, false, out))) return found;
  // Searching (no pattern levels to go by): the brightest surface may not be
  // the pad's white — the sky low over the horizon, snow. Lower thresholds then.
  const bool searching = options_.fixed_threshold <= 0 &&
                         !(pattern_threshold_ && frames_lost_ <= options_.hold_frames);
  for (size_t i = 0; searching && i < options_.search_threshold_factors.size(); ++i)
    if ((found = find("search", image, std::nullopt,
                      threshold * options_.search_threshold_factors[i], false, out)))
      return found;
  if (searching && (found = search_shadowed(image, out))) return found;
  if (options_.fixed_threshold > 0 || !(options_.shadow_threshold > 0) || !lit_levels_ ||
      frames_lost_ > options_.shadow_hold_frames)
    return std::nullopt;
  // A shadow across the pattern (the helicopter's own, low over the pad) can
  // darken its white below the threshold, so that black discs and the shadow
  // merge into shapes that are no ellipses. The shadowed white stays lighter
  // than the black in full light: trace just above that black, where the
  // shadow is light and every disc dark, and place each edge point at the
  // mid-level of its own neighbourhood.
  const auto [lit_white, lit_black] = *lit_levels_;
  const double low = shadow_pass_threshold(image, lit_white, lit_black);
  if (!(low < threshold)) return std::nullopt;
  const double edge = extractor_.options().min_edge_strength;
  extractor_.options().min_edge_strength = std::min(edge, options_.shadow_edge_strength);
  found = find("shadow", image, std::nullopt, low, true, out);
  extractor_.options().min_edge_strength = edge;
  return found;
}

std::optional<PadDetector::Found> PadDetector::search_shadowed(const GreyView& image,
                                                               DetectionResult& out) {
  // A shadow across the pattern, seen without a frame in full light before it
  // (the shadow pass's levels): the pattern's black is about the frame's
  // darkest level (its low percentile), its white about the brightest
  // surface's, and a shadowed white lies well above the black. Traced just
  // above the black, each edge point at its own neighbourhood's mid-level.
  if (options_.dark_search_fractions.empty()) return std::nullopt;
  level_histogram(image, 2, histogram_);
  uint32_t total = 0;
  for (const uint32_t n : histogram_) total += n;
  uint32_t below = 0;
  int black = 0;
  while (black < 255 && below + histogram_[black] < options_.dark_search_percentile * total)
    below += histogram_[black++];
  const double white = (surface_ ? *surface_ : *(surface_ = brightest_surface(image, options_.surface))).white;
  if (!(white - black >= options_.min_pattern_contrast)) return std::nullopt;
  const double edge = extractor_.options().min_edge_strength;
  extractor_.options().min_edge_strength = std::min(edge, options_.shadow_edge_strength);
  std::optional<Found> found;
  for (const double fraction : options_.dark_search_fractions)
    if ((found = find("dark", image, std::nullopt, black + fraction * (white - black), true, out))) break;
  extractor_.options().min_edge_strength = edge;
  return found;
}

bool PadDetector::follow_pattern_levels(Found& f, double threshold, DetectionResult& out) {
  if (options_.fixed_threshold > 0 || !f.has_levels) return false;
  const double white = f.levels.white, black = f.levels.black;
  if (white - black < options_.min_pattern_contrast) return false;
  const double mid = 0.5 * (white + black);
  // Edge points at a threshold far from the pattern's mid-level are off by the
  // edges' blur: measured again at it (not needed when each contour's edge
  // points are at its own mid-level).
  if (!options_.contour_levels && !f.shadow_pass &&
      std::abs(mid - threshold) > options_.rethreshold * (white - black)) {
    std::vector<MeasuredEllipse> refitted = ellipses_;
    Identification kept = f.id;
    kept.matches.clear();
    bool base_ok = true;
    for (const PadMatch& m : f.id.matches) {
      const Contour& c = contours_.contours[ellipses_[m.ellipse].contour];
      if (auto e = measure(c, mid, false)) {
        e->contour = ellipses_[m.ellipse].contour;
        refitted[m.ellipse] = *e;
        kept.matches.push_back(m);
      } else {
        for (const PadMatch& b : f.id.base) base_ok = base_ok && b.ellipse != m.ellipse;
      }
    }
    if (!base_ok) kept.matches.clear();
    int used = 0;
    auto pose = kept.matches.empty() ? std::nullopt : final_pose(kept, refitted, f.pose.pose, used);
    if (pose) {
      f.pose = *pose;
      f.used = used;
      f.matches = kept.matches;
      ellipses_ = std::move(refitted);
      out.threshold = mid;
    }
  }
  pattern_threshold_ = mid;
  // The levels in full light, for a shadow pass: from frames that did not
  // need one (a shadowed pattern's median white is no longer the lit white).
  if (!f.shadow_pass) lit_levels_ = std::pair{white, f.levels.lit_black};
  out.background = white;
  out.black = black;
  return true;
}

GreyView PadDetector::denoised(const GreyView& image) {
  if (!(options_.denoise_snr > 0)) return image;
  // The noise does not change from one frame to the next while the pad is
  // tracked: measured every few frames then.
  if (!(frames_lost_ == 0 && last_pose_ && frames_since_noise_ < kNoiseEveryFrames)) {
    noise_ = noise_sigma(image);
    frames_since_noise_ = 0;
  } else {
    ++frames_since_noise_;
  }
  // The contrast the outlines have: the pattern's, or about the brightest surface's.
  double contrast;
  if (lit_levels_ && frames_lost_ <= options_.hold_frames)
    contrast = lit_levels_->first - lit_levels_->second;
  else
    contrast = (surface_ ? *surface_ : *(surface_ = brightest_surface(image, options_.surface))).white;
  smoothed_ = noise_ > 0 && contrast < options_.denoise_snr * noise_;
  return smoothed_ ? smooth(image, denoised_, denoise_scratch_) : image;
}

DetectionResult PadDetector::detect(const GreyView& raw) {
  DetectionResult out;
  if (trace_) trace_->clear();
  surface_.reset();
  const GreyView image = denoised(raw);
  if (smoothed_) surface_.reset();  // the brightest surface of the smoothed frame
  out.smoothed = smoothed_;
  out.noise = noise_;
  const SurfaceLevels* surface = nullptr;
  const double threshold = initial_threshold(image, surface);
  std::optional<Found> found = search(image, threshold, out);
  const auto background = [&] {
    if (!surface_) surface_ = brightest_surface(image, options_.surface);
    return surface_->white;
  };
  if (!found) {
    ++frames_lost_;
    last_pose_.reset();
    out.background = background();
    if (trace_) trace_->reason = describe_miss(*trace_);
    return out;
  }
  out.refused = nullptr;  // a refusal in an earlier pass, superseded
  out.pattern = found->pattern;
  out.shadow_pass = found->shadow_pass;
  if (!follow_pattern_levels(*found, threshold, out)) out.background = background();
  frames_lost_ = 0;
  last_pose_ = found->pose.pose;
  window_ = window_for(found->pose.pose, image.width, image.height);
  out.found = true;
  out.triplet = found->id.triplet;
  out.pose = found->pose;
  out.ellipses_used = found->used;
  if (options_.mode == DetectorMode::kPaper)
    out.matches.assign(found->id.base.begin(), found->id.base.end());
  else
    out.matches = std::move(found->matches);
  if (auto c = camera_.project(found->pose.pose.t)) out.center_px = *c;
  return out;
}

}  // namespace landing::vision
