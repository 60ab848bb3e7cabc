#include <vision/pad_pattern.hpp>

#include <vision/intensity.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>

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

// A sample this far from an edge reads one colour: to measure the levels, and
// (a mixed pixel still leaning to its side) to check a disc's colours.
constexpr double kLevelClearancePx = 1.5, kCheckClearancePx = 1.0;
// A disc's white is evenly lit when its dimmest sample has this share of its brightest.
constexpr double kEvenLight = 0.7;

/// Where `pose` puts pad point p in the image, and how many pixels its
/// clearance is there (shrunk by the plane's foreshortening); nothing when it
/// is not in the image with a pixel to spare.
struct Seen {
  Eigen::Vector2d px;
  double clearance_px;
};
std::optional<Seen> seen(const CameraModel& camera, const Eigen::Matrix3d& R,
                         const Eigen::Vector3d& t, const Eigen::Vector2d& p, double clearance,
                         int width, int height) {
  const Eigen::Vector3d pc = R * Eigen::Vector3d(p.x(), p.y(), 0) + t;
  if (!(pc.z() > 0)) return std::nullopt;
  const double f = std::sqrt(camera.fx() * camera.fy());
  const double incidence = std::abs(R.col(2).dot(pc.normalized()));
  const auto px = camera.project(pc);
  if (!px || px->x() < 1 || px->y() < 1 || px->x() > width - 2 || px->y() > height - 2)
    return std::nullopt;
  return Seen{*px, clearance * f / pc.z() * incidence};
}

}  // namespace

PadPattern::PadPattern(const Pad& pad) {
  for (const PadDisc& d : pad.discs()) {
    // Its centre; its black (the ring's middle, or around the centre); the white around it.
    std::vector<std::pair<Eigen::Vector2d, bool>> candidates{{d.center, true}};
    const bool coded = d.inner_radius > 0;
    const int around = coded ? 8 : 6;
    const double black_radius = coded ? 0.5 * (d.radius + d.inner_radius) : 0.45 * d.radius;
    for (int i = 0; i < around; ++i) {
      const double a = 2 * std::numbers::pi * i / around;
      candidates.push_back({d.center + black_radius * Eigen::Vector2d(std::cos(a), std::sin(a)), false});
    }
    for (int i = 0; i < 8; ++i) {
      const double a = (i + 0.5) * std::numbers::pi / 4;
      candidates.push_back({d.center + 1.45 * d.radius * Eigen::Vector2d(std::cos(a), std::sin(a)), false});
    }
    Disc disc{samples_.size(), 0, d.center, d.radius, false};
    for (const auto& [p, center] : candidates) {
      double clearance;
      const bool black = pad_colour(pad, p, clearance);
      if (clearance >= 0.2 * d.radius) samples_.push_back(Sample{p, clearance, black, center});
    }
    disc.end = samples_.size();
    discs_.push_back(disc);
  }
}

void PadPattern::look(const GreyView& image, const CameraModel& camera, const PadPose& pose) {
  const Eigen::Matrix3d R = pose.R();
  looks_.resize(samples_.size());
  for (size_t i = 0; i < samples_.size(); ++i) {
    const Sample& s = samples_[i];
    const auto v = seen(camera, R, pose.t, s.p, s.clearance, image.width, image.height);
    looks_[i] = v ? Look{sample(image, v->px), v->clearance_px} : Look{};
  }
  for (Disc& d : discs_) {
    // Wholly in view: its whole outline within the image.
    d.whole = true;
    for (int i = 0; i < 8 && d.whole; ++i) {
      const double a = i * std::numbers::pi / 4;
      d.whole = seen(camera, R, pose.t, d.center + d.radius * Eigen::Vector2d(std::cos(a), std::sin(a)),
                     1.0, image.width, image.height)
                    .has_value();
    }
  }
}

bool PadPattern::levels(PatternLevels& out) const {
  white_.clear();
  black_.clear();
  for (size_t i = 0; i < samples_.size(); ++i)
    if (looks_[i].clearance_px >= kLevelClearancePx)
      (samples_[i].black ? black_ : white_).push_back(looks_[i].level);
  if (white_.size() < 3 || black_.size() < 3) return false;
  out.white = median(white_);
  out.black = median(black_);
  std::sort(black_.begin(), black_.end());
  out.lit_black = black_[black_.size() * 9 / 10];
  return true;
}

PatternVerdict PadPattern::check(const PatternLevels& levels, double clear_px,
                                 double contrast_share) const {
  PatternVerdict v;
  if (!(levels.white > levels.black) || !(levels.white > 0)) return v;
  const double pattern_contrast = (levels.white - levels.black) / levels.white;
  const double clear = std::max(clear_px, kCheckClearancePx);
  for (const Disc& d : discs_) {
    if (!d.whole) continue;
    white_.clear();
    black_.clear();
    double centre = -1;
    bool centre_black = false;
    for (size_t i = d.begin; i < d.end; ++i) {
      if (looks_[i].clearance_px < clear) continue;
      const Sample& s = samples_[i];
      if (s.center) {
        centre = looks_[i].level;
        centre_black = s.black;
      } else {
        (s.black ? black_ : white_).push_back(looks_[i].level);
      }
    }
    if (white_.size() < 3 || black_.empty()) continue;  // too small to be checked
    ++v.expected;
    const double white = median(white_), black = median(black_);
    if (!(white > 0) || (white - black) / white < contrast_share * pattern_contrast) continue;
    ++v.contrasted;
    // The centre's colour, judged only where the disc's white is evenly lit:
    // across a shadow's edge its own levels say nothing of its centre's.
    const auto [dimmest, brightest] = std::minmax_element(white_.begin(), white_.end());
    const bool even = *dimmest >= kEvenLight * *brightest;
    if (centre >= 0 && even && (centre < 0.5 * (white + black)) != centre_black) ++v.contradicted;
  }
  return v;
}

}  // namespace landing::vision
