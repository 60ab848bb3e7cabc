#include "test_scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace camtest {

landing::Pad default_pad() {
  std::string error;
  auto pad = landing::Pad::load(ALIGHT_SOURCE_DIR "/pads/witas5.xml", error);
  if (!pad) throw std::runtime_error(error);
  return *pad;
}

static landing::CameraModel camera(const char* path) {
  std::string error;
  auto c = landing::CameraModel::load(path, error);
  if (!c) throw std::runtime_error(error);
  return *c;
}

landing::CameraModel default_camera() {
  return camera(ALIGHT_SOURCE_DIR "/cameras/default_384x288.yaml");
}
landing::CameraModel pinhole_camera() {
  return camera(ALIGHT_SOURCE_DIR "/cameras/pinhole_384x288.yaml");
}

std::optional<ProjectedArea> projected_disc(const landing::CameraModel& camera,
                                            const sim_camera::CameraPose& pose,
                                            const Eigen::Vector2d& center, double radius) {
  constexpr int kPoints = 4096;
  std::vector<Eigen::Vector2d> poly;
  poly.reserve(kPoints);
  ProjectedArea out;
  out.lo.setConstant(INFINITY);
  out.hi.setConstant(-INFINITY);
  for (int i = 0; i < kPoints; ++i) {
    const double a = 2 * std::numbers::pi * i / kPoints;
    const Eigen::Vector3d p(center.x() + radius * std::cos(a), center.y() + radius * std::sin(a),
                            0);
    const auto px = camera.project(pose.R_c_p * p + pose.t_c_p);
    if (!px) return std::nullopt;
    poly.push_back(*px);
    out.lo = out.lo.cwiseMin(*px);
    out.hi = out.hi.cwiseMax(*px);
  }
  // Shoelace area and centroid.
  double A = 0, cx = 0, cy = 0;
  for (int i = 0; i < kPoints; ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[(i + 1) % kPoints];
    const double cross = p.x() * q.y() - q.x() * p.y();
    A += cross;
    cx += (p.x() + q.x()) * cross;
    cy += (p.y() + q.y()) * cross;
  }
  A *= 0.5;
  out.area = std::abs(A);
  out.centroid = Eigen::Vector2d(cx, cy) / (6 * A);
  return out;
}

std::optional<Eigen::Vector2d> ground_point(const landing::CameraModel& camera,
                                            const sim_camera::CameraPose& pose, double u,
                                            double v) {
  const Eigen::Vector2d n = camera.unproject({u, v});
  const Eigen::Vector3d d = pose.R_c_p.transpose() * Eigen::Vector3d(n.x(), n.y(), 1);
  const Eigen::Vector3d C = pose.center_p();
  if (!(d.z() < 0) || !(C.z() > 0)) return std::nullopt;
  const Eigen::Vector3d P = C - C.z() / d.z() * d;
  return Eigen::Vector2d(P.x(), P.y());
}

}  // namespace camtest
