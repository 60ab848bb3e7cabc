#include "synthetic_image.hpp"

#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace synth {
namespace {

using Poly = std::vector<Eigen::Vector2d>;  // output pixel coordinates

enum class Paint { kSet, kMultiply };

struct Shape {
  Poly points;
  double value;
  Paint paint;
  double x0, y0, x1, y1;  // bounding box [px]
};

/// Projection with the lens model, continued beyond the field of view by its
/// radial scale at the edge (the polynomial folds back far outside the image).
Eigen::Vector2d project(const landing::CameraModel& cam, const Eigen::Vector3d& p) {
  const double z = std::max(p.z(), 1e-3);
  Eigen::Vector2d n(p.x() / z, p.y() / z);
  const double corner = std::hypot(std::max(cam.cx(), cam.width() - cam.cx()) / cam.fx(),
                                   std::max(cam.cy(), cam.height() - cam.cy()) / cam.fy());
  const double r_max = 1.3 * corner, r = n.norm();
  if (r > r_max) {
    const Eigen::Vector2d edge = n * (r_max / r);
    return cam.to_pixel(cam.distort(edge) * (r / r_max));
  }
  return cam.to_pixel(cam.distort(n));
}

int vertices_for(double radius_px) {
  return std::clamp(
      static_cast<int>(std::ceil(std::numbers::pi * std::sqrt(std::max(radius_px, 1.0) / 0.002))),
      48, 8192);
}

Shape make_shape(Poly pts, double value, Paint paint) {
  Shape s{std::move(pts), value, paint, 1e30, 1e30, -1e30, -1e30};
  for (const auto& p : s.points) {
    s.x0 = std::min(s.x0, p.x());
    s.y0 = std::min(s.y0, p.y());
    s.x1 = std::max(s.x1, p.x());
    s.y1 = std::max(s.y1, p.y());
  }
  return s;
}

/// A circle of the plane z = 0, as a polygon in the image; empty if behind the camera.
Poly circle(const landing::CameraModel& cam, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
            const Eigen::Vector2d& c, double r) {
  const Eigen::Vector3d pc = R * Eigen::Vector3d(c.x(), c.y(), 0) + t;
  if (pc.z() - r <= 1e-3) return {};
  const int n = vertices_for(r * cam.fx() / pc.z());
  Poly poly;
  poly.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    poly.push_back(
        project(cam, R * Eigen::Vector3d(c.x() + r * std::cos(a), c.y() + r * std::sin(a), 0) + t));
  }
  return poly;
}

Poly polygon(const landing::CameraModel& cam, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
             const Poly& in) {
  // Keep the part of the polygon (pad plane) in front of the camera:
  // z_c = R(2,0) x + R(2,1) y + t_z ≥ z_near, then densify and project.
  constexpr double kNear = 0.05;
  auto depth = [&](const Eigen::Vector2d& p) { return R(2, 0) * p.x() + R(2, 1) * p.y() + t.z(); };
  Poly corners;
  for (size_t i = 0; i < in.size(); ++i) {
    const Eigen::Vector2d& a = in[(i + in.size() - 1) % in.size()];
    const Eigen::Vector2d& b = in[i];
    const double da = depth(a) - kNear, db = depth(b) - kNear;
    if ((da >= 0) != (db >= 0)) corners.push_back(a + (b - a) * (da / (da - db)));
    if (db >= 0) corners.push_back(b);
  }
  Poly poly;
  for (size_t i = 0; i < corners.size(); ++i) {
    const Eigen::Vector2d& a = corners[i];
    const Eigen::Vector2d& b = corners[(i + 1) % corners.size()];
    const int n = 256;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
      poly.push_back(project(cam, R * Eigen::Vector3d(p.x(), p.y(), 0) + t));
    }
  }
  return poly;
}

/// Sutherland–Hodgman clip of a polygon to an axis-aligned rectangle.
Poly clip(const Poly& in, double x0, double y0, double x1, double y1) {
  Poly poly = in;
  for (int edge = 0; edge < 4 && !poly.empty(); ++edge) {
    auto inside = [&](const Eigen::Vector2d& p) {
      switch (edge) {
        case 0:
          return p.x() >= x0;
        case 1:
          return p.x() <= x1;
        case 2:
          return p.y() >= y0;
        default:
          return p.y() <= y1;
      }
    };
    auto cut = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      double f;
      switch (edge) {
        case 0:
          f = (x0 - a.x()) / (b.x() - a.x());
          break;
        case 1:
          f = (x1 - a.x()) / (b.x() - a.x());
          break;
        case 2:
          f = (y0 - a.y()) / (b.y() - a.y());
          break;
        default:
          f = (y1 - a.y()) / (b.y() - a.y());
          break;
      }
      return Eigen::Vector2d(a + f * (b - a));
    };
    Poly out;
    for (size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector2d& cur = poly[i];
      const Eigen::Vector2d& prev = poly[(i + poly.size() - 1) % poly.size()];
      if (inside(cur)) {
        if (!inside(prev)) out.push_back(cut(prev, cur));
        out.push_back(cur);
      } else if (inside(prev)) {
        out.push_back(cut(prev, cur));
      }
    }
    poly = std::move(out);
  }
  return poly;
}

/// cv::fillPoly fills every pixel from round(x_left) to round(x_right)
/// inclusive, i.e. half a pixel beyond each edge: move the edges in by half a
/// (supersampled) pixel so that the filled area is the polygon's.
Poly shrink(const Poly& in, double by) {
  if (in.size() < 3) return in;
  double twice = 0;
  for (size_t i = 0, j = in.size() - 1; i < in.size(); j = i++)
    twice += in[j].x() * in[i].y() - in[i].x() * in[j].y();
  const double side = twice > 0 ? 1 : -1;
  Poly out(in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    const Eigen::Vector2d& prev = in[(i + in.size() - 1) % in.size()];
    const Eigen::Vector2d& next = in[(i + 1) % in.size()];
    Eigen::Vector2d d = next - prev;
    const double n = d.norm();
    if (n == 0) {
      out[i] = in[i];
      continue;
    }
    d /= n;
    // Inward normal: left of the direction of travel for a positively oriented polygon.
    out[i] = in[i] + side * by * Eigen::Vector2d(-d.y(), d.x());
  }
  return out;
}

bool contains(const Poly& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

}  // namespace

cv::Mat render(const landing::CameraModel& cam, const landing::Pad& pad, const PadPose& pose,
               const Scene& scene) {
  const Eigen::Matrix3d R = pose.R();
  const Eigen::Vector3d& t = pose.t;
  std::vector<Shape> shapes;
  auto add = [&](Poly p, double v, Paint paint) {
    if (p.size() >= 3) shapes.push_back(make_shape(std::move(p), v, paint));
  };
  if (scene.draw_pad) {
    const double h = pad.size() / 2;
    add(polygon(cam, R, t, {{-h, -h}, {h, -h}, {h, h}, {-h, h}}), scene.white, Paint::kSet);
    for (const landing::PadTriplet& tr : pad.triplets()) {
      if (!scene.draw_triplet.empty() && !scene.draw_triplet[tr.id]) continue;
      for (const landing::PadDisc& d : tr.discs) {
        add(circle(cam, R, t, d.center, d.radius), scene.black, Paint::kSet);
        if (d.inner_radius > 0)
          add(circle(cam, R, t, d.center, d.inner_radius), scene.white, Paint::kSet);
      }
    }
  }
  for (const GroundDisc& d : scene.discs) {
    add(circle(cam, R, t, d.center, d.radius), d.level, Paint::kSet);
    if (d.inner_radius > 0)
      add(circle(cam, R, t, d.center, d.inner_radius), d.inner_level, Paint::kSet);
  }
  for (const Shadow& s : scene.shadows)
    add(polygon(cam, R, t, s.polygon), s.factor, Paint::kMultiply);

  const int W = cam.width(), H = cam.height(), S = scene.supersample;
  constexpr int kTile = 16;
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  // Tiles that a boundary passes through are supersampled; the others are flat.
  std::vector<char> edge_tile(static_cast<size_t>(tiles_x) * tiles_y, 0);
  for (const Shape& s : shapes)
    for (size_t i = 0; i < s.points.size(); ++i) {
      const Eigen::Vector2d& a = s.points[i];
      const Eigen::Vector2d& b = s.points[(i + 1) % s.points.size()];
      const int steps = 1 + static_cast<int>(std::min((b - a).norm() / 4, 4096.0));
      for (int k = 0; k <= steps; ++k) {
        const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / steps);
        const int tx = static_cast<int>(std::floor((p.x() + 0.5) / kTile));
        const int ty = static_cast<int>(std::floor((p.y() + 0.5) / kTile));
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = tx + dx, y = ty + dy;
            if (x >= 0 && y >= 0 && x < tiles_x && y < tiles_y)
              edge_tile[static_cast<size_t>(y) * tiles_x + x] = 1;
          }
      }
    }

  cv::Mat image(H, W, CV_32F);
  cv::Mat big(kTile * S, kTile * S, CV_32F), factor(kTile * S, kTile * S, CV_32F), small;
  constexpr int kShift = 8;
  for (int ty = 0; ty < tiles_y; ++ty)
    for (int tx = 0; tx < tiles_x; ++tx) {
      const int x0 = tx * kTile, y0 = ty * kTile;
      const int w = std::min(kTile, W - x0), h = std::min(kTile, H - y0);
      if (!edge_tile[static_cast<size_t>(ty) * tiles_x + tx]) {
        const Eigen::Vector2d centre(x0 + 0.5 * (w - 1), y0 + 0.5 * (h - 1));
        double v = scene.ground, f = 1;
        for (const Shape& s : shapes) {
          if (centre.x() < s.x0 || centre.x() > s.x1 || centre.y() < s.y0 || centre.y() > s.y1)
            continue;
          if (!contains(s.points, centre)) continue;
          if (s.paint == Paint::kSet)
            v = s.value;
          else
            f *= s.value;
        }
        image(cv::Rect(x0, y0, w, h)).setTo(v * f);
        continue;
      }
      big.setTo(scene.ground);
      factor.setTo(1.0);
      // Output pixel u covers supersampled pixels [(u − x0) S, (u − x0) S + S − 1],
      // whose centres lie at output coordinates x0 + (X + ½)/S − ½.
      const double lo_x = x0 - 1.0, lo_y = y0 - 1.0, hi_x = x0 + kTile + 0.0,
                   hi_y = y0 + kTile + 0.0;
      for (const Shape& s : shapes) {
        if (s.x1 < lo_x || s.x0 > hi_x || s.y1 < lo_y || s.y0 > hi_y) continue;
        const Poly c = clip(shrink(s.points, 0.5 / S), lo_x, lo_y, hi_x, hi_y);
        if (c.size() < 3) continue;
        std::vector<cv::Point> pts;
        pts.reserve(c.size());
        for (const auto& p : c)
          pts.emplace_back(
              static_cast<int>(std::lround(((p.x() - x0 + 0.5) * S - 0.5) * (1 << kShift))),
              static_cast<int>(std::lround(((p.y() - y0 + 0.5) * S - 0.5) * (1 << kShift))));
        const cv::Point* ptr = pts.data();
        const int count = static_cast<int>(pts.size());
        if (s.paint == Paint::kSet)
          cv::fillPoly(big, &ptr, &count, 1, cv::Scalar(s.value), cv::LINE_8, kShift);
        else
          cv::fillPoly(factor, &ptr, &count, 1, cv::Scalar(s.value), cv::LINE_8, kShift);
      }
      cv::multiply(big, factor, big);
      cv::resize(big, small, cv::Size(kTile, kTile), 0, 0, cv::INTER_AREA);
      small(cv::Rect(0, 0, w, h)).copyTo(image(cv::Rect(x0, y0, w, h)));
    }
  if (scene.blur_sigma > 0) cv::GaussianBlur(image, image, cv::Size(), scene.blur_sigma);
  std::mt19937_64 rng(scene.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  cv::Mat out(H, W, CV_8U);
  for (int y = 0; y < H; ++y) {
    const float* src = image.ptr<float>(y);
    uint8_t* dst = out.ptr<uint8_t>(y);
    for (int x = 0; x < W; ++x) {
      const double v = src[x] + (scene.noise > 0 ? scene.noise * noise(rng) : 0.0);
      dst[x] = static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  }
  return out;
}

PadPose look_at(double distance, double elevation, double azimuth, double roll,
                const Eigen::Vector3d& target) {
  const Eigen::Vector3d c =
      target + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                          std::cos(elevation) * std::sin(azimuth),
                                          std::sin(elevation));
  const Eigen::Vector3d z = (target - c).normalized();
  // Image "up" towards the far side: x_c = z × up with up = +z_p, or, looking
  // straight down, the direction the camera came from.
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (std::abs(z.dot(up)) > 0.999) up = -Eigen::Vector3d(std::cos(azimuth), std::sin(azimuth), 0);
  const Eigen::Vector3d x = z.cross(up).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R_p_c;  // columns: camera axes in the pad frame
  R_p_c.col(0) = x;
  R_p_c.col(1) = y;
  R_p_c.col(2) = z;
  R_p_c = R_p_c * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d R = R_p_c.transpose();
  return PadPose::from(R, -R * c);
}

landing::CameraModel scaled_camera(int width, int height, bool distortion) {
  const double f = (width / 2.0) / std::tan(22.5 * std::numbers::pi / 180);
  std::array<double, 5> d{};
  if (distortion) d = {-0.08, 0.015, 0.0005, -0.0003, 0};
  return landing::CameraModel::pinhole(width, height, f, f, (width - 1) / 2.0, (height - 1) / 2.0,
                                       d);
}

bool triplet_in_view(const landing::CameraModel& cam, const landing::Pad& pad, const PadPose& pose,
                     int k, double margin) {
  const Eigen::Matrix3d R = pose.R();
  for (const landing::PadDisc& d : pad.triplets()[k].discs)
    for (int i = 0; i < 16; ++i) {
      const double a = i * std::numbers::pi / 8;
      const Eigen::Vector3d p = R * Eigen::Vector3d(d.center.x() + d.radius * std::cos(a),
                                                    d.center.y() + d.radius * std::sin(a), 0) +
                                pose.t;
      const auto px = cam.project(p);
      if (!px || px->x() < margin || px->y() < margin || px->x() > cam.width() - 1 - margin ||
          px->y() > cam.height() - 1 - margin)
        return false;
    }
  return true;
}

const landing::Pad& default_pad() {
  static const landing::Pad pad = [] {
    std::string error;
    auto p = landing::Pad::load(landing::Pad::default_path(), error);
    if (!p) throw std::runtime_error(error);
    return *p;
  }();
  return pad;
}

double rotation_error(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle();
}

}  // namespace synth
