#include <sim_camera/helicopter_shadow.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace sim_camera {

Silhouette Silhouette::helicopter() {
  Silhouette s;
  s.ellipsoids = {{{0.1, 0, 0}, {1.35, 0.35, 0.45}},         // fuselage
                  {{-3.0, 0, -0.05}, {0.2, 0.03, 0.35}}};    // fin
  s.capsules = {{{-1.1, 0, -0.15}, {-3.0, 0, -0.3}, 0.09}};  // tail boom
  // Skids where docs/sim.md's vehicle touches the ground: y = ±0.38, z = 0.70.
  for (double y : {-0.38, 0.38}) {
    const double strut_y = y > 0 ? 0.28 : -0.28;
    s.capsules.push_back({{-0.85, y, 0.70}, {0.95, y, 0.70}, 0.025});        // skid
    s.capsules.push_back({{0.45, y, 0.70}, {0.40, strut_y, 0.35}, 0.02});    // front strut
    s.capsules.push_back({{-0.45, y, 0.70}, {-0.40, strut_y, 0.35}, 0.02});  // rear strut
  }
  return s;
}

ShadowCaster::ShadowCaster(const Silhouette& silhouette, const Eigen::Matrix3d& R_p_b,
                           const Eigen::Vector3d& p_p_b, const Eigen::Vector3d& to_sun_p)
    : sun_(to_sun_p.normalized().cast<float>()) {
  if (silhouette.ellipsoids.size() + silhouette.capsules.size() > 32)
    throw std::invalid_argument("ShadowCaster: more than 32 parts");
  if (!(to_sun_p.z() > 1e-6)) return;  // sun at or below the horizon: no shadow cast on the ground
  const Eigen::Vector3d s = to_sun_p.normalized();
  // Where the sun's ray through x_p meets the ground, widened by `reach`.
  auto extend = [&](Box& box, const Eigen::Vector3d& x_p, double reach) {
    const Eigen::Vector3d g = x_p - (x_p.z() / s.z()) * s;
    box.lo_x = std::min(box.lo_x, static_cast<float>(g.x() - reach));
    box.hi_x = std::max(box.hi_x, static_cast<float>(g.x() + reach));
    box.lo_y = std::min(box.lo_y, static_cast<float>(g.y() - reach));
    box.hi_y = std::max(box.hi_y, static_cast<float>(g.y() + reach));
  };
  // Room for the soft edge: the penumbra at the part's height, and a generous pixel footprint.
  auto widen = [&](Box& box, double height) {
    const float margin =
        static_cast<float>(std::max(height, 0.0) / s.z()) * kSunAngularRadius + 0.25f;
    box.lo_x -= margin;
    box.lo_y -= margin;
    box.hi_x += margin;
    box.hi_y += margin;
    lo_x_ = std::min(lo_x_, box.lo_x);
    hi_x_ = std::max(hi_x_, box.hi_x);
    lo_y_ = std::min(lo_y_, box.lo_y);
    hi_y_ = std::max(hi_y_, box.hi_y);
  };
  lo_x_ = lo_y_ = INFINITY;
  hi_x_ = hi_y_ = -INFINITY;
  for (const auto& e : silhouette.ellipsoids) {
    PlacedEllipsoid p;
    const Eigen::Matrix3d M = e.semi_axes.cwiseInverse().asDiagonal() * R_p_b.transpose();
    p.M = M.cast<float>();
    p.A = e.semi_axes.cast<float>();
    p.c = (p_p_b + R_p_b * e.center_b).cast<float>();
    p.dq = (M * s).cast<float>();
    p.dq2 = p.dq.squaredNorm();
    p.min_axis = p.A.minCoeff();
    double height = -INFINITY;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d k(corner & 1 ? 1 : -1, corner & 2 ? 1 : -1, corner & 4 ? 1 : -1);
      const Eigen::Vector3d x = p_p_b + R_p_b * (e.center_b + k.cwiseProduct(e.semi_axes));
      extend(p.box, x, 0);
      height = std::max(height, x.z());
    }
    widen(p.box, height);
    ellipsoids_.push_back(p);
  }
  for (const auto& c : silhouette.capsules) {
    PlacedCapsule p;
    const Eigen::Vector3d a = p_p_b + R_p_b * c.a_b, b = p_p_b + R_p_b * c.b_b;
    p.a = a.cast<float>();
    p.v = (b - a).cast<float>();
    p.vv = std::max(p.v.squaredNorm(), 1e-12f);
    p.uv = sun_.dot(p.v);
    p.radius = static_cast<float>(c.radius);
    extend(p.box, a, c.radius / s.z());
    extend(p.box, b, c.radius / s.z());
    widen(p.box, std::max(a.z(), b.z()) + c.radius);
    capsules_.push_back(p);
  }
}

uint32_t ShadowCaster::parts_near(float lo_x, float hi_x, float lo_y, float hi_y) const {
  if (hi_x < lo_x_ || lo_x > hi_x_ || hi_y < lo_y_ || lo_y > hi_y_) return 0;  // clear of all
  auto overlaps = [&](const Box& b) {
    return b.lo_x <= hi_x && b.hi_x >= lo_x && b.lo_y <= hi_y && b.hi_y >= lo_y;
  };
  uint32_t parts = 0, bit = 1;
  for (const PlacedEllipsoid& e : ellipsoids_) {
    if (overlaps(e.box)) parts |= bit;
    bit <<= 1;
  }
  for (const PlacedCapsule& c : capsules_) {
    if (overlaps(c.box)) parts |= bit;
    bit <<= 1;
  }
  return parts;
}

bool ShadowCaster::hides_all(uint32_t part, std::span<const Eigen::Vector2f> corners,
                             float footprint) const {
  for (const Eigen::Vector2f& c : corners)
    if (fraction(c.x(), c.y(), footprint, part) < 1.0f) return false;
  return !corners.empty();
}

inline ShadowCaster::EllipsoidPass ShadowCaster::pass(const PlacedEllipsoid& e, float x,
                                                      float y) {
  const float px = x - e.c.x(), py = y - e.c.y(), pz = -e.c.z();
  const Eigen::Matrix3f& M = e.M;
  const float ox = M(0, 0) * px + M(0, 1) * py + M(0, 2) * pz;
  const float oy = M(1, 0) * px + M(1, 1) * py + M(1, 2) * pz;
  const float oz = M(2, 0) * px + M(2, 1) * py + M(2, 2) * pz;
  const float lambda = -(ox * e.dq.x() + oy * e.dq.y() + oz * e.dq.z()) / e.dq2;
  return {lambda, ox + lambda * e.dq.x(), oy + lambda * e.dq.y(), oz + lambda * e.dq.z()};
}

inline ShadowCaster::CapsulePass ShadowCaster::pass(const PlacedCapsule& c,
                                                    const Eigen::Vector3f& sun, float x, float y) {
  // Closest points of the sun ray P + λ s (λ ≥ 0) and the segment a + μ v (μ ∈ [0, 1]).
  const float wx = x - c.a.x(), wy = y - c.a.y(), wz = -c.a.z();
  const float d = sun.x() * wx + sun.y() * wy + sun.z() * wz;
  const float e = c.v.x() * wx + c.v.y() * wy + c.v.z() * wz;
  const float denom = c.vv - c.uv * c.uv;
  const float mu_ray = std::clamp(denom > 1e-9f ? (e - c.uv * d) / denom : 0.0f, 0.0f, 1.0f);
  const float lambda_ray = mu_ray * c.uv - d;
  const bool behind = lambda_ray < 0;  // then the ground point itself is closest
  const float lambda = behind ? 0.0f : lambda_ray;
  const float mu = behind ? std::clamp(e / c.vv, 0.0f, 1.0f) : mu_ray;
  const float rx = wx + lambda * sun.x() - mu * c.v.x(), ry = wy + lambda * sun.y() - mu * c.v.y(),
              rz = wz + lambda * sun.z() - mu * c.v.z();
  return {lambda, std::sqrt(rx * rx + ry * ry + rz * rz)};
}

bool ShadowCaster::lights_all(uint32_t part, const Eigen::Vector2f& centre, float radius,
                              float footprint) const {
  const size_t index = static_cast<size_t>(std::countr_zero(part));
  float clearance, lambda;
  if (index < ellipsoids_.size()) {
    // In the unit-sphere coordinates a metric step δ is at most δ / (smallest
    // semi-axis): so is the change of the ray's distance from the centre.
    const PlacedEllipsoid& e = ellipsoids_[index];
    const EllipsoidPass p = pass(e, centre.x(), centre.y());
    if (p.lambda <= 0) return false;
    lambda = p.lambda;
    clearance = (std::sqrt(p.qx * p.qx + p.qy * p.qy + p.qz * p.qz) - 1.0f) * e.min_axis;
  } else if (index < ellipsoids_.size() + capsules_.size()) {
    const PlacedCapsule& c = capsules_[index - ellipsoids_.size()];
    const CapsulePass p = pass(c, sun_, centre.x(), centre.y());
    lambda = p.lambda;
    clearance = p.distance - c.radius;
  } else {
    return true;  // no such part
  }
  const float soft = (lambda + radius) * kSunAngularRadius + 0.5f * footprint;
  return clearance > radius + soft;
}

// How much of the sun one part hides at ground point (x, y), branch-free (the
// row version vectorises over pixels, and the point version gives the same bits).

inline float ShadowCaster::ellipsoid_hidden(const PlacedEllipsoid& e, float x, float y,
                                            float footprint) {
  // The sun ray's closest approach to the centre, in unit-sphere coordinates.
  const EllipsoidPass p = pass(e, x, y);
  const float dn = std::sqrt(p.qx * p.qx + p.qy * p.qy + p.qz * p.qz);
  // Metric distance outside the surface, along the closest approach.
  const float ax = e.A.x() * p.qx, ay = e.A.y() * p.qy, az = e.A.z() * p.qz;
  const float a_along = std::sqrt(ax * ax + ay * ay + az * az) / dn;
  const float min_axis = e.min_axis;
  const float a_eff = dn > 1e-6f ? a_along : min_axis;
  const float margin = (dn - 1.0f) * a_eff;
  const float soft = std::max(p.lambda * kSunAngularRadius + 0.5f * footprint, 1e-4f);
  const float hidden = std::clamp((soft - margin) / (2 * soft), 0.0f, 1.0f);
  // No shadow where the body is not between the ground and the sun.
  return p.lambda > 0 ? hidden : 0.0f;
}

inline float ShadowCaster::capsule_hidden(const PlacedCapsule& c, const Eigen::Vector3f& sun,
                                          float x, float y, float footprint) {
  const CapsulePass p = pass(c, sun, x, y);
  const float soft = std::max(p.lambda * kSunAngularRadius + 0.5f * footprint, 1e-4f);
  return std::clamp((c.radius + soft - p.distance) / (2 * soft), 0.0f, 1.0f);
}

float ShadowCaster::fraction(float x, float y, float footprint, uint32_t parts) const {
  float hidden = 0;
  uint32_t bit = 1;
  for (const PlacedEllipsoid& e : ellipsoids_) {
    const bool skip = !(parts & bit) || !e.box.contains(x, y);
    bit <<= 1;
    if (skip) continue;
    hidden = std::max(hidden, ellipsoid_hidden(e, x, y, footprint));
    if (hidden >= 1) return 1;  // no other part can hide more
  }
  for (const PlacedCapsule& c : capsules_) {
    const bool skip = !(parts & bit) || !c.box.contains(x, y);
    bit <<= 1;
    if (skip) continue;
    hidden = std::max(hidden, capsule_hidden(c, sun_, x, y, footprint));
  }
  return hidden;
}

__attribute__((flatten, target_clones("arch=x86-64-v4", "avx2", "default"))) void
ShadowCaster::fraction_row(const float* __restrict x, const float* __restrict y,
                           const float* __restrict footprint, int n, uint32_t parts,
                           float* __restrict hidden) const {
  // Part by part over kRow pixels at once (padded; the padding's values unused).
  float X[kRow] = {}, Y[kRow] = {}, F[kRow] = {}, H[kRow] = {};
  for (int u = 0; u < n; ++u) {
    X[u] = x[u];
    Y[u] = y[u];
    F[u] = footprint[u];
  }
  uint32_t bit = 1;
  for (const PlacedEllipsoid& e : ellipsoids_) {
    if (parts & bit)
      for (int u = 0; u < kRow; ++u) {
        const float h = ellipsoid_hidden(e, X[u], Y[u], F[u]);
        H[u] = std::max(H[u], e.box.holds(X[u], Y[u]) ? h : 0.0f);
      }
    bit <<= 1;
  }
  for (const PlacedCapsule& c : capsules_) {
    if (parts & bit)
      for (int u = 0; u < kRow; ++u) {
        const float h = capsule_hidden(c, sun_, X[u], Y[u], F[u]);
        H[u] = std::max(H[u], c.box.holds(X[u], Y[u]) ? h : 0.0f);
      }
    bit <<= 1;
  }
  for (int u = 0; u < n; ++u) hidden[u] = H[u];
}

}  // namespace sim_camera
