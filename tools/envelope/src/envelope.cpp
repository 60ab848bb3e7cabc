#include <envelope/envelope.hpp>

#include <landing/angles.hpp>

#include <vision/pose_estimator.hpp>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <numbers>
#include <optional>

namespace landing::envelope {
namespace {


vision::PadPose pad_pose(const sim_camera::CameraPose& p) {
  return vision::PadPose::from(p.R_c_p, p.t_c_p);
}

std::vector<double> every(double first, double last, double step) {
  std::vector<double> v;
  for (double x = first; x <= last + 1e-9; x += step) v.push_back(x);
  return v;
}

}  // namespace

sim_camera::CameraPose GridPoint::pose() const {
  const double el = elevation_deg * kDeg, az = azimuth_deg * kDeg;
  const Eigen::Vector3d c(range_m * std::cos(el) * std::cos(az),
                          range_m * std::cos(el) * std::sin(az), range_m * std::sin(el));
  return sim_camera::CameraPose::looking_at(c, Eigen::Vector3d::Zero());
}

Grid Grid::full() {
  return {{1, 1.5, 2, 3, 4, 5, 7, 10, 14, 20}, {15, 25, 35, 45, 60, 75, 90}, every(7, 337, 30)};
}

Grid Grid::quick() { return {{2, 5, 10, 20}, {30, 60, 90}, {37, 157, 277}}; }

std::vector<GridPoint> Grid::points() const {
  std::vector<GridPoint> v;
  for (double r : ranges_m)
    for (double e : elevations_deg)
      for (double a : azimuths_deg) v.push_back({r, e, a});
  return v;
}

void add_error(PositionResult& r, const sim_camera::CameraPose& truth, const Eigen::Matrix3d& R,
               const Eigen::Vector3d& t) {
  const Eigen::Vector3d d = -R.transpose() * t - truth.center_p();
  const double attitude = Eigen::AngleAxisd(R * truth.R_c_p.transpose()).angle();
  ++r.detected;
  r.sum_horizontal2 += d.head<2>().squaredNorm();
  r.sum_vertical2 += d.z() * d.z();
  r.sum_attitude2 += attitude * attitude;
  r.position_errors.push_back(d.norm() / r.point.range_m);
  r.attitude_errors.push_back(attitude);
  if (r.position_errors.back() > 0.1 || attitude > 5 * kDeg) ++r.wrong;
}

void finish(PositionResult& r) {
  const double n = r.detected > 0 ? r.detected : NAN;
  r.horizontal_rms_m = std::sqrt(r.sum_horizontal2 / n);
  r.vertical_rms_m = std::sqrt(r.sum_vertical2 / n);
  r.attitude_rms_deg = std::sqrt(r.sum_attitude2 / n) / kDeg;
}

bool triplet_in_view(const CameraModel& camera, const Pad& pad, const sim_camera::CameraPose& pose,
                     int k, double margin) {
  for (const PadDisc& d : pad.triplets()[k].discs)
    for (int i = 0; i < 16; ++i) {
      const double a = i * std::numbers::pi / 8;
      const Eigen::Vector3d x_p(d.center.x() + d.radius * std::cos(a),
                                d.center.y() + d.radius * std::sin(a), 0);
      const auto px = camera.project(pose.R_c_p * x_p + pose.t_c_p);
      if (!px || px->x() < margin || px->y() < margin || px->x() > camera.width() - 1 - margin ||
          px->y() > camera.height() - 1 - margin)
        return false;
    }
  return true;
}

PositionResult paper_method(const CameraModel& camera, const Pad& pad, const GridPoint& point,
                            const PaperMethodOptions& options, std::mt19937_64& rng) {
  PositionResult r{.point = point, .n = options.samples};
  const sim_camera::CameraPose truth = point.pose();
  const vision::PadPose truth_pose = pad_pose(truth);
  const Eigen::Matrix3d K = camera.K();
  // The largest triplet in view whose discs are wide enough to be found, as
  // the detector takes the largest triple.
  std::optional<std::array<vision::CircleObservation, 3>> ideal;
  for (int k = static_cast<int>(pad.triplets().size()) - 1; k >= 0; --k) {
    if (!triplet_in_view(camera, pad, truth, k)) continue;
    r.triplet_in_view = true;
    if (ideal) continue;
    std::array<vision::CircleObservation, 3> obs;
    bool wide = true;
    for (int j = 0; j < 3; ++j) {
      const PadDisc& d = pad.triplets()[k].discs[j];
      const auto e = vision::predict_ellipse(K, truth_pose, d.center, d.radius);
      if (!e || e->b < options.min_semi_minor_px) {
        wide = false;
        break;
      }
      // Edge points of the crack follower: about the L1 perimeter, 4 (w_u + w_v).
      const double c = std::cos(e->angle), s = std::sin(e->angle);
      const double w_u = std::hypot(e->a * c, e->b * s), w_v = std::hypot(e->a * s, e->b * c);
      const int points = static_cast<int>(std::lround(4 * (w_u + w_v)));
      obs[j] = {d.center, d.radius, *e, options.noise.sigma_center(options.edge_rms_px, points),
                options.noise.sigma_axis(options.edge_rms_px, points)};
    }
    if (wide) ideal = obs;
  }
  if (!ideal) {
    finish(r);
    return r;
  }
  std::normal_distribution<double> z(0, 1);
  vision::PoseOptions paper;
  paper.residuals = vision::PoseResiduals::kPaper;
  std::array<vision::CircleObservation, 3> obs;
  for (int s = 0; s < options.samples; ++s) {
    for (int j = 0; j < 3; ++j) {
      const vision::CircleObservation& o = (*ideal)[j];
      obs[j] = o;
      vision::Ellipse& e = obs[j].measured;
      e.center += o.sigma_center * Eigen::Vector2d(z(rng), z(rng));
      e.a += o.sigma_axis * z(rng);
      e.b += o.sigma_axis * z(rng);
      if (e.b > e.a) {
        std::swap(e.a, e.b);
        e.angle += e.angle > 0 ? -std::numbers::pi / 2 : std::numbers::pi / 2;
      }
    }
    // As the identifier solves a triplet: from the coarse pose, and from its
    // mirrored tilt unless the first fit is already unambiguous.
    const auto coarse = vision::coarse_pose(K, obs);
    if (!coarse) continue;
    std::optional<vision::PoseResult> best;
    for (const vision::PadPose& init : {*coarse, vision::mirrored_tilt(*coarse)}) {
      auto p = vision::refine_pose(K, obs, init, paper);
      if (p && p->pose.t.z() > 0 && (!best || p->cost < best->cost)) best = p;
      if (best && best->rms_whitened < vision::IdentifierOptions{}.unambiguous_rms) break;
    }
    if (best) add_error(r, truth, best->pose.R(), best->pose.t);
  }
  finish(r);
  return r;
}

RenderedEvaluator::RenderedEvaluator(const CameraModel& camera, const Pad& pad,
                                     const sim_camera::Scene& scene,
                                     const vision::DetectorOptions& options)
    : camera_(camera),
      pad_(pad),
      renderer_(camera, pad, scene),
      detector_(camera, pad, options),
      radiance_(static_cast<size_t>(camera.width()) * camera.height()),
      pixels_(radiance_.size()) {
  exposure_.shutter_s =
      sensor_.shutter_for(190, scene.white_reflectance * scene.lighting.ground_irradiance());
}

vision::DetectionResult RenderedEvaluator::detect(const sim_camera::CameraPose& pose,
                                                  uint64_t seed) {
  renderer_.render(std::span<const sim_camera::CameraPose>(&pose, 1), nullptr, radiance_);
  sim_camera::expose(radiance_, sensor_, exposure_, seed, pixels_);
  detector_.reset();
  return detector_.detect({pixels_.data(), camera_.width(), camera_.height(), camera_.width()});
}

PositionResult RenderedEvaluator::evaluate(const GridPoint& point, int frames, uint64_t seed) {
  PositionResult r{.point = point, .n = frames};
  const sim_camera::CameraPose truth = point.pose();
  for (int k = 0; k < static_cast<int>(pad_.triplets().size()); ++k)
    r.triplet_in_view = r.triplet_in_view || triplet_in_view(camera_, pad_, truth, k);
  for (int f = 0; f < frames; ++f) {
    const auto d = detect(truth, seed + f);
    if (d.found) add_error(r, truth, d.pose.pose.R(), d.pose.pose.t);
  }
  finish(r);
  return r;
}

bool RenderedEvaluator::detects_without_pad(const GridPoint& point, uint64_t seed) {
  const Eigen::Vector3d away(40, 25, 0);
  return detect(sim_camera::CameraPose::looking_at(point.pose().center_p() + away, away), seed)
      .found;
}

}  // namespace landing::envelope
