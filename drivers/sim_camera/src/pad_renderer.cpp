#include <sim_camera/pad_renderer.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sim_camera {

Eigen::Vector3d Lighting::to_sun_p() const {
  const double c = std::cos(sun_elevation);
  return {std::sin(sun_azimuth) * c, std::cos(sun_azimuth) * c, std::sin(sun_elevation)};
}

double Lighting::ground_irradiance() const {
  return sun_irradiance * std::max(std::sin(sun_elevation), 0.0) + sky_irradiance;
}

namespace {

constexpr int kGridCells[] = {256, 64, 16};  // a side, over the pad square: fine to coarse
// Rays flatter than this (d_z of (x, y, 1) turned into the pad frame) see the horizon.
constexpr float kMinDownward = 1e-4f;

/// 4 × 4 ordered (Bayer) dither thresholds in [0, 1), for the texture's level of detail.
constexpr float kDither[4][4] = {{0.5f / 16, 8.5f / 16, 2.5f / 16, 10.5f / 16},
                                 {12.5f / 16, 4.5f / 16, 14.5f / 16, 6.5f / 16},
                                 {3.5f / 16, 11.5f / 16, 1.5f / 16, 9.5f / 16},
                                 {15.5f / 16, 7.5f / 16, 13.5f / 16, 5.5f / 16}};

/// Coverage of the unit pixel square [−½, ½]² by the half-plane n·x < t, for a
/// unit normal n with |n_x|, |n_y| sorted into p ≥ q ≥ 0: 0 below −(p+q)/2, 1
/// above (p+q)/2, linear 0.5 + t/p in the middle band |t| ≤ (p−q)/2, quadratic
/// (a corner cut off) between.
inline float box_coverage(float t, float p, float q) {
  const float b = 0.5f * (p + q);
  if (t >= b) return 1.0f;
  if (t <= -b) return 0.0f;
  const float a = 0.5f * (p - q);
  if (q < 1e-4f || (t <= a && t >= -a)) return std::clamp(0.5f + t / p, 0.0f, 1.0f);
  if (t > a) {
    const float e = b - t;
    return 1.0f - e * e / (2 * p * q);
  }
  const float e = b + t;
  return e * e / (2 * p * q);
}

/// Coverage given the signed distance gradient (gx, gy) in pixels: t = inside
/// distance [m], g = ∂(distance)/∂(u, v) [m/px].
inline float edge_coverage(float inside_m, float gx, float gy) {
  const float ax = std::abs(gx), ay = std::abs(gy);
  const float len = std::sqrt(ax * ax + ay * ay);
  if (!(len > 0)) return inside_m > 0 ? 1.0f : 0.0f;
  const float inv = 1.0f / len;
  return box_coverage(inside_m * inv, std::max(ax, ay) * inv, std::min(ax, ay) * inv);
}

/// edge_coverage() without branches, the same values: for loops that vectorise.
inline float edge_coverage_flat(float inside_m, float gx, float gy) {
  const float ax = std::abs(gx), ay = std::abs(gy);
  const float len = std::sqrt(ax * ax + ay * ay);
  const float inv = 1.0f / len;
  // box_coverage(t, p, q), each case computed and the one that holds chosen.
  const float t = inside_m * inv, p = std::max(ax, ay) * inv, q = std::min(ax, ay) * inv;
  const float b = 0.5f * (p + q), a = 0.5f * (p - q);
  const float linear = std::clamp(0.5f + t / p, 0.0f, 1.0f);
  const float e_in = b - t, e_out = b + t;
  float c = t > a ? 1.0f - e_in * e_in / (2 * p * q) : e_out * e_out / (2 * p * q);
  c = q < 1e-4f || (t <= a && t >= -a) ? linear : c;
  c = t <= -b ? 0.0f : c;
  c = t >= b ? 1.0f : c;
  return len > 0 ? c : (inside_m > 0 ? 1.0f : 0.0f);
}

/// ∂(X, Y)/∂(u, v) of the ground point of a pixel [m/px], column-major: j[0] = ∂X/∂u,
/// j[1] = ∂Y/∂u, j[2] = ∂X/∂v, j[3] = ∂Y/∂v.
struct Jacobian {
  float j[4];
  float sigma = -1;  // largest singular value [m/px], once computed
  float sigma_max() {
    if (sigma < 0) {
      const float t = j[0] * j[0] + j[1] * j[1] + j[2] * j[2] + j[3] * j[3];
      const float det = j[0] * j[3] - j[2] * j[1];
      sigma = std::max(std::sqrt(0.5f * (t + std::sqrt(std::max(0.0f, t * t - 4 * det * det)))),
                       1e-12f);
    }
    return sigma;
  }
};

/// Beside a pixel without a ray (outside the lens model) the Jacobian is that
/// of an isotropic footprint of bound w: this on the diagonal, 0 off it.
inline float isotropic_jacobian(float w) { return w * 0.70710678f; }

/// atan2(y, x) [rad] to 2e-7 rad, branch-free, in arithmetic alone (every
/// compiled variant gives the same bits): the octant's ratio t ∈ [0, 1] into
/// the series of Abramowitz and Stegun 4.4.49, then the octant's symmetries.
inline float atan2_flat(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float hi = std::max(ax, ay), lo = std::min(ax, ay);
  const float t = hi > 0 ? lo / hi : 0.0f, s = t * t;
  float r = -0.0028662257f;
  r = r * s + 0.0161657367f;
  r = r * s - 0.0429096138f;
  r = r * s + 0.0752896400f;
  r = r * s - 0.1065626393f;
  r = r * s + 0.1420889944f;
  r = r * s - 0.1999355085f;
  r = r * s + 0.3333314528f;
  r = t - t * s * r;
  r = ay > ax ? std::numbers::pi_v<float> / 2 - r : r;
  r = x < 0 ? std::numbers::pi_v<float> - r : r;
  return y < 0 ? -r : r;
}

/// Exact coverage [0..1] of the pixel square by the disc of radius R about the
/// origin of (ex, ey) (the pixel centre's ground point relative to the disc
/// centre [m]), the pixel's ground Jacobian j taken as constant over it (for a
/// circle of a few pixels at most, the perspective's change across it is far
/// below a grey level).
///
/// In units of R the pixel is the parallelogram e + j·[−½, ½]² and the disc the
/// unit circle. The area of their intersection is the sum over the
/// parallelogram's edges a → b of the signed area of the unit disc within the
/// triangle (0, a, b): the edge's chord q1 → q2 inside the circle (from
/// |a + t (b − a)| = 1, t clamped to the edge) a triangle, the rest two
/// circular sectors. Their angles, angle(a, q1) + angle(q2, b) =
/// angle(a, b) − angle(q1, q2), sum over the edges to 2π where the centre lies
/// inside the pixel, less Σ angle(q1, q2): one arctangent an edge. The sign of
/// each angle(q1, q2) and the inside test come from the same side tests, so
/// that where the centre crosses an edge the two jumps of 2π cancel exactly.
inline float disc_coverage(float ex, float ey, float R, float j0, float j1, float j2, float j3) {
  const float k = 1.0f / R;
  const float cx = ex * k, cy = ey * k;
  const float ux = 0.5f * j0 * k, uy = 0.5f * j1 * k;  // half a pixel along u …
  const float vx = 0.5f * j2 * k, vy = 0.5f * j3 * k;  // … and along v
  const float det = j0 * j3 - j2 * j1;
  const float sense = det > 0 ? 1.0f : -1.0f;  // the corners' turn, as below
  // The corners (−,−), (+,−), (+,+), (−,+).
  const float px[4] = {cx - ux - vx, cx + ux - vx, cx + ux + vx, cx - ux + vx};
  const float py[4] = {cy - uy - vy, cy + uy - vy, cy + uy + vy, cy - uy + vy};
  // The edges run along ±2u and ±2v: two squared lengths, two reciprocals.
  const float length2[2] = {4 * (ux * ux + uy * uy), 4 * (vx * vx + vy * vy)};
  const float inv_length2[2] = {1.0f / length2[0], 1.0f / length2[1]};
  float twice = 0;  // twice the signed area, but for the winding's 2π
  int32_t inside = 1;
  for (int e = 0; e < 4; ++e) {
    const float ax = px[e], ay = py[e];
    const float sign = e < 2 ? 2.0f : -2.0f;  // to the next corner: 2u, 2v, −2u, −2v
    const float dx = sign * (e & 1 ? vx : ux), dy = sign * (e & 1 ? vy : uy);
    // cross(q1, q2) = (t2 − t1) cross(a, d): its sign is the side of the edge the centre is on.
    const float side = ax * dy - ay * dx;
    const int32_t left = side * sense > 0;
    inside &= left;
    const float A = length2[e & 1], B = ax * dx + ay * dy, C = ax * ax + ay * ay - 1;
    const float discriminant = B * B - A * C;
    if (!(discriminant > 0)) continue;  // the edge's line misses the circle: no chord
    const float root = std::sqrt(discriminant), inv = inv_length2[e & 1];
    const float t1 = std::clamp((-B - root) * inv, 0.0f, 1.0f);
    const float t2 = std::clamp((-B + root) * inv, 0.0f, 1.0f);
    if (!(t2 > t1)) continue;  // the chord lies beyond the edge's ends
    const float q1x = ax + t1 * dx, q1y = ay + t1 * dy;
    const float q2x = ax + t2 * dx, q2y = ay + t2 * dy;
    const float angle = atan2_flat((t2 - t1) * std::abs(side), q1x * q2x + q1y * q2y);
    twice += (t2 - t1) * side - (left ? sense : -sense) * angle;
  }
  const float area = 0.5f * twice + (inside ? sense * std::numbers::pi_v<float> : 0.0f);
  const float c = area / (det * k * k);  // over the pixel's area [R²], signed as det
  return c > 0 ? std::min(c, 1.0f) : 0.0f;
}

/// Coverage [0..1] of the disc of radius R about the origin of (ex, ey) (the
/// pixel centre's ground point relative to the disc centre [m]).
inline float circle_coverage(float ex, float ey, float dist, float R, float w, Jacobian& J) {
  if (dist >= R + w) return 0.0f;
  if (dist <= R - w) return 1.0f;
  const float* j = J.j;
  // w bounds the footprint: a circle of radius ≥ 3 w is ≥ 3 px, with no need for σ_max.
  const float r_px = R >= PadRenderer::kExactBelowPx * w ? PadRenderer::kExactBelowPx
                                                               : R / J.sigma_max();
  if (r_px >= PadRenderer::kExactBelowPx) {
    float nx = 1, ny = 0;
    if (dist > 1e-9f) {
      nx = ex / dist;
      ny = ey / dist;
    }
    return edge_coverage(R - dist, j[0] * nx + j[1] * ny, j[2] * nx + j[3] * ny);
  }
  // Small in the image: the exact area.
  return disc_coverage(ex, ey, R, j[0], j[1], j[2], j[3]);
}

}  // namespace

/// What render_pose needs of one pose, in float.
struct PadRenderer::PoseConstants {
  float r[9];         // R_p_c row-major: d = R_p_c (x, y, 1)
  float cx, cy, cz;   // camera centre, pad frame [m]
  float footprint_k;  // footprint bound factor: max magnification / min(fx, fy)
  const RayTable* rays;
};

namespace {

/// ∂(X, Y)/∂(u, v) of a pixel's ground point (Jacobian::j's order) from its ray
/// (x, y, 1) and the central differences of its neighbours' rays (left, right,
/// above, below), through the ray–plane intersection
/// P = C − C_z d / d_z  ⇒  ∂P_xy = s (∂d_xy − d_xy ∂d_z / d_z),  s = −C_z / d_z.
/// Not finite beside a pixel without a ray.
inline void ground_jacobian(const PadRenderer::PoseConstants& k, float x, float y, float xl,
                            float yl, float xr, float yr, float xa, float ya, float xb, float yb,
                            float j[4]) {
  const float* r = k.r;
  const float dx = r[0] * x + r[1] * y + r[2];
  const float dy = r[3] * x + r[4] * y + r[5];
  const float dz = r[6] * x + r[7] * y + r[8];
  const float s = -k.cz / dz;
  const float jxu = 0.5f * (xr - xl), jyu = 0.5f * (yr - yl);
  const float jxv = 0.5f * (xb - xa), jyv = 0.5f * (yb - ya);
  const float dux = r[0] * jxu + r[1] * jyu, duy = r[3] * jxu + r[4] * jyu,
              duz = r[6] * jxu + r[7] * jyu;
  const float dvx = r[0] * jxv + r[1] * jyv, dvy = r[3] * jxv + r[4] * jyv,
              dvz = r[6] * jxv + r[7] * jyv;
  const float inv_dz = 1.0f / dz;
  j[0] = s * (dux - dx * duz * inv_dz);
  j[1] = s * (duy - dy * duz * inv_dz);
  j[2] = s * (dvx - dx * dvz * inv_dz);
  j[3] = s * (dvy - dy * dvz * inv_dz);
}

/// circle_coverage() without branches where the circle is at least 3 px
/// (R ≥ 3 w: its edge linear over the pixel), given the edge's gradient
/// (gx, gy); `small` set where it is not and the edge is within reach.
inline float linear_circle_coverage(float dist, float R, float w, float gx, float gy,
                                    int32_t& small) {
  const float edge = edge_coverage_flat(R - dist, gx, gy);
  small = (dist < R + w) & (dist > R - w) & (R < 3 * w);
  return dist >= R + w ? 0.0f : (dist <= R - w ? 1.0f : edge);
}

/// Per-row work arrays of render_pose.
struct RowScratch {
  explicit RowScratch(int n)
      : floats(8 * static_cast<size_t>(n)),
        ints(static_cast<size_t>(n)),
        n(static_cast<size_t>(n)) {}
  float* ground_x() { return floats.data(); }
  float* ground_y() { return floats.data() + n; }
  float* footprint() { return floats.data() + 2 * n; }
  float* down() { return floats.data() + 3 * n; }
  float* tx() { return floats.data() + 4 * n; }
  float* ty() { return floats.data() + 5 * n; }
  float* reflectance() { return floats.data() + 6 * n; }
  float* irradiance() { return floats.data() + 7 * n; }
  int32_t* texel() { return ints.data(); }
  std::vector<float> floats;
  std::vector<int32_t> ints;
  size_t n;
};

/// The pixel spans [begin, end) of the runs of consecutive tiles (of `tile`
/// pixels, the last one cut at `width`) for which `wanted(i)` holds, into `spans`.
template <typename Wanted>
void spans_of(int tiles, int tile, int width, Wanted wanted,
              std::vector<std::pair<int, int>>& spans) {
  spans.clear();
  for (int i = 0; i < tiles;) {
    if (!wanted(i)) {
      ++i;
      continue;
    }
    const int first = i;
    while (i < tiles && wanted(i)) ++i;
    spans.emplace_back(first * tile, std::min(width, i * tile));
  }
}

/// out (+)= reflectance × irradiance over n pixels; then irradiance = `lit` again,
/// for the next row.
template <bool kAccumulate>
__attribute__((noinline, target_clones("arch=x86-64-v4", "avx2", "default"))) void shade_row(
    const float* __restrict reflectance, float* __restrict irradiance, int n, float lit,
    float* __restrict out) {
  for (int u = 0; u < n; ++u) {
    if constexpr (kAccumulate)
      out[u] += reflectance[u] * irradiance[u];
    else
      out[u] = reflectance[u] * irradiance[u];
    irradiance[u] = lit;
  }
}

/// For the rays (x, y, 1) of n pixels: the ground points (X, Y), footprint
/// bounds w, d_z of each ray turned into the pad frame (the ray meets the
/// ground where d_z < 0) and, with `texture`, the ground texture's coordinates
/// there (without, dither, texel, tx and ty may be null). Branch-free, so that
/// it vectorises.
__attribute__((noinline, target_clones("arch=x86-64-v4", "avx2", "default"))) void ground_points(
    const float* __restrict xs, const float* __restrict ys, const float* __restrict lengths,
    const float* __restrict dither, int n, const PadRenderer::PoseConstants& k, bool texture,
    float* __restrict ground_x, float* __restrict ground_y, float* __restrict footprint,
    float* __restrict down, int32_t* __restrict texel, float* __restrict tx,
    float* __restrict ty) {
  const float r0 = k.r[0], r1 = k.r[1], r2 = k.r[2], r3 = k.r[3], r4 = k.r[4], r5 = k.r[5],
              r6 = k.r[6], r7 = k.r[7], r8 = k.r[8];
  const float cx = k.cx, cy = k.cy, cz = k.cz, fk = k.footprint_k;
  for (int u = 0; u < n; ++u) {
    const float x = xs[u], y = ys[u];
    const float dx = r0 * x + r1 * y + r2;
    const float dy = r3 * x + r4 * y + r5;
    const float dz = r6 * x + r7 * y + r8;
    const float inv = -1.0f / dz;  // > 0 for rays that meet the ground
    const float s = cz * inv;
    // Bound on the pixel's footprint on the ground [m]: s |d| |∂d| / |d_z|.
    ground_x[u] = cx + s * dx;
    ground_y[u] = cy + s * dy;
    footprint[u] = s * lengths[u] * inv * fk;
    down[u] = dz;
  }
  if (!texture) return;
  for (int u = 0; u < n; ++u) {
    const GroundTexture::Lookup t =
        GroundTexture::lookup(ground_x[u], ground_y[u], footprint[u], dither[u]);
    texel[u] = t.index;
    tx[u] = t.tx;
    ty[u] = t.ty;
  }
}

}  // namespace

PadRenderer::PadRenderer(const landing::CameraModel& camera, const landing::Pad& pad,
                         const Scene& scene)
    : camera_(camera),
      pad_(pad),
      scene_(scene),
      rays_(RayTable::for_camera(camera)),
      ground_(GroundTexture::shared(scene.ground, scene.ground_seed)) {
  half_ = static_cast<float>(pad.size() / 2);
  white_ = static_cast<float>(scene.white_reflectance);
  black_ = static_cast<float>(scene.black_reflectance);
  for (const landing::PadDisc& d : pad.discs())
    discs_.push_back({static_cast<float>(d.center.x()), static_cast<float>(d.center.y()),
                      static_cast<float>(d.radius), static_cast<float>(d.inner_radius)});
  if (discs_.size() > 65535) throw std::invalid_argument("PadRenderer: too many discs");
  for (size_t i = 0; i < discs_.size(); ++i) all_discs_.push_back(static_cast<uint16_t>(i));

  for (int i = 0; i < 3; ++i) grids_[i].build(discs_, half_, kGridCells[i]);
}

void PadRenderer::DiscGrid::build(const std::vector<Disc>& all, float half, int cells) {
  cell = 2 * half / static_cast<float>(cells);
  inv_cell = 1.0f / cell;
  n = cells + 2;
  lo = -half - cell;
  start.assign(static_cast<size_t>(n) * n + 1, 0);
  state.assign(static_cast<size_t>(n) * n, kMixed);
  discs.clear();
  // The cells each disc may reach (a cell more either side): only those ask it.
  struct Range {
    int i0, i1, j0, j1;
  };
  std::vector<Range> ranges;
  for (const Disc& d : all) {
    const double reach = d.r + 1.01 * cell;
    const auto first = [&](double v) {
      return std::clamp(static_cast<int>(std::floor((v - reach - lo) / cell)) - 1, 0, n - 1);
    };
    const auto last = [&](double v) {
      return std::clamp(static_cast<int>(std::ceil((v + reach - lo) / cell)) + 1, 0, n - 1);
    };
    ranges.push_back({first(d.cx), last(d.cx), first(d.cy), last(d.cy)});
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x0 = lo + i * static_cast<double>(cell), y0 = lo + j * static_cast<double>(cell);
      for (size_t k = 0; k < all.size(); ++k) {
        const Range& r = ranges[k];
        if (i < r.i0 || i > r.i1 || j < r.j0 || j > r.j1) continue;
        const Disc& d = all[k];
        const double qx = std::clamp(static_cast<double>(d.cx), x0, x0 + cell);
        const double qy = std::clamp(static_cast<double>(d.cy), y0, y0 + cell);
        const double ex = qx - d.cx, ey = qy - d.cy, reach = d.r + 1.01 * cell;
        if (ex * ex + ey * ey < reach * reach)
          discs.push_back(static_cast<uint16_t>(k));
      }
      const size_t c = static_cast<size_t>(j) * n + i;
      start[c + 1] = static_cast<uint32_t>(discs.size());
      // What every point within one cell of this cell sees, if that is one thing.
      state[c] = start[c + 1] == start[c] ? kWhite : kMixed;
      for (uint32_t m = start[c]; m < start[c + 1]; ++m) {
        const Disc& d = all[discs[m]];
        const double lo_x = x0 - cell, hi_x = x0 + 2.0 * cell, lo_y = y0 - cell,
                     hi_y = y0 + 2.0 * cell;
        const double far_x = std::max(std::abs(lo_x - d.cx), std::abs(hi_x - d.cx));
        const double far_y = std::max(std::abs(lo_y - d.cy), std::abs(hi_y - d.cy));
        const double nx = std::clamp(static_cast<double>(d.cx), lo_x, hi_x) - d.cx,
                     ny = std::clamp(static_cast<double>(d.cy), lo_y, hi_y) - d.cy;
        const double near = std::sqrt(nx * nx + ny * ny);
        if (std::sqrt(far_x * far_x + far_y * far_y) < 0.999 * d.r &&
            (d.ri == 0 || near > 1.001 * d.ri))
          state[c] = kBlack;
      }
    }
}

inline bool PadRenderer::one_colour(float X, float Y, float w, const uint16_t* list, size_t count,
                                    float base, float& rho) const {
  // Pixels well inside or outside every shape need no footprint.
  if (std::abs(X) > half_ - w || std::abs(Y) > half_ - w) return false;
  // Distances compared squared (no square root): within the footprint of
  // the edge, r − w < dist < r + w, the pixel needs its coverage.
  float black = base;
  for (size_t n = 0; n < count; ++n) {
    const Disc& d = discs_[list[n]];
    const float ex = X - d.cx, ey = Y - d.cy, d2 = ex * ex + ey * ey;
    const float reach = d.r + w;
    if (d2 >= reach * reach) continue;
    const float inside = d.r - w;
    if (inside < 0 || d2 > inside * inside) return false;
    if (d.ri > 0) {
      const float lo = d.ri - w, hi = d.ri + w;
      if (d2 < hi * hi && (lo < 0 || d2 > lo * lo)) return false;
    }
    if (d2 >= d.ri * d.ri) black += 1;
  }
  rho = white_ + (black_ - white_) * black;
  return true;
}

namespace {

/// A tile's row of n ≤ N pixels as N full lanes, for the branch-free loops over
/// it: ground points (P, Q) and footprint bounds F [m], zero beyond n.
template <int N>
struct RowLanes {
  float P[N] = {}, Q[N] = {}, F[N] = {};
  __attribute__((always_inline)) RowLanes(int n, const float* X, const float* Y, const float* w) {
    const auto copy = [&](int m) {
      for (int u = 0; u < m; ++u) {
        P[u] = X[u];
        Q[u] = Y[u];
        F[u] = w[u];
      }
    };
    if (n == N)
      copy(N);  // a whole row: vector moves
    else
      copy(n);
  }
  /// Whether lane u's footprint reaches the square's edge (half side `half`).
  __attribute__((always_inline)) int32_t at_square_edge(int u, float half) const {
    return (std::abs(P[u]) > half - F[u]) | (std::abs(Q[u]) > half - F[u]);
  }
};

/// The ground Jacobians (Jacobian::j's order) of pixels u0 … u0 + n − 1 of row
/// v as N full lanes (lanes beyond n, in a cut tile, repeat the last), from
/// each pixel's ray and its four neighbours'; `finite` where they are (not
/// beside a pixel without a ray). Branch-free, for the loops over a tile's row.
template <int N>
struct RowJacobians {
  float j0[N], j1[N], j2[N], j3[N];
  int32_t finite[N];
  __attribute__((always_inline)) RowJacobians(const PadRenderer::PoseConstants& k, int u0, int v,
                                              int n) {
    const float* xs = k.rays->x_row(v) + u0;
    const float* ys = k.rays->y_row(v) + u0;
    const ptrdiff_t row = k.rays->row_stride();
    float x0[N], y0[N], xl[N], yl[N], xr[N], yr[N], xa[N], ya[N], xb[N], yb[N];
    const auto load = [&](auto lane) {
      for (int u = 0; u < N; ++u) {
        const int i = lane(u);
        x0[u] = xs[i];
        y0[u] = ys[i];
        xl[u] = xs[i - 1];
        yl[u] = ys[i - 1];
        xr[u] = xs[i + 1];
        yr[u] = ys[i + 1];
        xa[u] = xs[i - row];
        ya[u] = ys[i - row];
        xb[u] = xs[i + row];
        yb[u] = ys[i + row];
      }
    };
    if (n == N)  // a whole tile's row loads as vectors
      load([](int u) { return u; });
    else
      load([n](int u) { return std::min(u, n - 1); });
    for (int u = 0; u < N; ++u) {
      float j[4];
      ground_jacobian(k, x0[u], y0[u], xl[u], yl[u], xr[u], yr[u], xa[u], ya[u], xb[u], yb[u], j);
      j0[u] = j[0];
      j1[u] = j[1];
      j2[u] = j[2];
      j3[u] = j[3];
      finite[u] = std::isfinite(j0[u]) & std::isfinite(j1[u]) & std::isfinite(j2[u]) &
                  std::isfinite(j3[u]);
    }
  }
};

}  // namespace

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) uint32_t
PadRenderer::near_one_colour(int n, const float* __restrict X, const float* __restrict Y,
                             const float* __restrict w, const NearDiscs& near,
                             float* __restrict rho) const {
  // one_colour()'s tests on every lane, each test's outcome a mask instead of
  // an early return: the same counts of black, so the same reflectance.
  const RowLanes<kTile> lanes(n, X, Y, w);
  const float *P = lanes.P, *Q = lanes.Q, *F = lanes.F;
  float black[kTile];
  int32_t edge[kTile];
  for (int u = 0; u < kTile; ++u) {
    edge[u] = lanes.at_square_edge(u, half_);
    black[u] = near.black;
  }
  for (int m = 0; m < near.count; ++m) {
    const Disc& d = discs_[near.disc[m]];
    const float cx = d.cx, cy = d.cy, R = d.r, Ri = d.ri;
    const int32_t ring = Ri > 0;
    for (int u = 0; u < kTile; ++u) {
      const float ex = P[u] - cx, ey = Q[u] - cy, d2 = ex * ex + ey * ey;
      const float reach = R + F[u], inside = R - F[u];
      const float lo = Ri - F[u], hi = Ri + F[u];
      const int32_t within = d2 < reach * reach;
      const int32_t outer = (inside < 0) | (d2 > inside * inside);
      const int32_t inner = ring & (d2 < hi * hi) & ((lo < 0) | (d2 > lo * lo));
      edge[u] |= within & (outer | inner);
      black[u] += (within & (d2 >= Ri * Ri)) ? 1.0f : 0.0f;
    }
  }
  const float white = white_, dark = black_;
  uint32_t edges = 0;
  for (int u = 0; u < n; ++u) {
    rho[u] = white + (dark - white) * black[u];
    edges |= static_cast<uint32_t>(edge[u] != 0) << u;
  }
  return edges;
}

__attribute__((flatten, target_clones("arch=x86-64-v4", "avx2", "default"))) uint32_t
PadRenderer::near_edges(const PoseConstants& k, int u0, int v, int n, const float* __restrict X,
                        const float* __restrict Y, const float* __restrict w,
                        const NearDiscs& near, float* __restrict rho) const {
  // edge_reflectance() for kTile pixels at once, branch-free (it vectorises),
  // where every edge near is one of a circle of at least 3 w (3 px or more) and
  // the pixel lies inside the square (no ground in it): the same arithmetic,
  // the same results. Lanes where that does not hold are left to
  // edge_reflectance(). (The exact area of a small circle for all lanes at
  // once is slower: most lanes of such a row need none.)
  const RowLanes<kTile> lanes(n, X, Y, w);
  const float *P = lanes.P, *Q = lanes.Q, *F = lanes.F;
  const RowJacobians<kTile> jac(k, u0, v, n);
  const float *j0 = jac.j0, *j1 = jac.j1, *j2 = jac.j2, *j3 = jac.j3;
  float out[kTile], black[kTile];
  int32_t slow[kTile];
  for (int u = 0; u < kTile; ++u) {
    slow[u] = static_cast<int32_t>(!jac.finite[u]) | lanes.at_square_edge(u, half_);
    black[u] = near.black;
  }
  for (int m = 0; m < near.count; ++m) {
    const Disc& d = discs_[near.disc[m]];
    const float cx = d.cx, cy = d.cy, R = d.r, Ri = d.ri;
    const int32_t ring = Ri > 0;
    for (int u = 0; u < kTile; ++u) {
      const float ex = P[u] - cx, ey = Q[u] - cy, d2 = ex * ex + ey * ey;
      const float reach = R + F[u];
      const int32_t within = d2 < reach * reach;
      const float dist = std::sqrt(d2);
      const bool centre = !(dist > 1e-9f);
      const float nx = centre ? 1.0f : ex / dist, ny = centre ? 0.0f : ey / dist;
      const float gx = j0[u] * nx + j1[u] * ny, gy = j2[u] * nx + j3[u] * ny;
      // circle_coverage() of the disc and of its inner disc, where linear.
      int32_t outer_small, inner_small;
      const float outer = linear_circle_coverage(dist, R, F[u], gx, gy, outer_small);
      const float inner = linear_circle_coverage(dist, Ri, F[u], gx, gy, inner_small);
      black[u] += within ? outer : 0.0f;
      black[u] -= (within & ring) ? inner : 0.0f;
      slow[u] |= within & (outer_small | (ring & inner_small));
    }
  }
  const float white = white_, dark = black_;
  uint32_t fallback = 0;
  for (int u = 0; u < kTile; ++u) {
    const float b = std::clamp(black[u], 0.0f, 1.0f);
    out[u] = white * std::max(1.0f - b, 0.0f) + dark * b;
  }
  for (int u = 0; u < n; ++u) {
    rho[u] = out[u];
    fallback |= static_cast<uint32_t>(slow[u] != 0) << u;
  }
  return fallback;
}

__attribute__((flatten, target_clones("arch=x86-64-v4", "avx2", "default"))) void
PadRenderer::border_edges(const PoseConstants& k, int u0, int v, int n, const float* __restrict X,
                          const float* __restrict Y, const float* __restrict w,
                          float* __restrict rho) const {
  // The mixed tiles' way for pixels with no disc within reach, branch-free:
  // beyond the square (by the footprint) the ground, well inside it the white,
  // between them edge_reflectance()'s arithmetic. The same results.
  const RowLanes<kTile> lanes(n, X, Y, w);
  const float *P = lanes.P, *Q = lanes.Q, *F = lanes.F;
  const float half = half_, white = white_;
  int32_t beyond[kTile], edges = 0;
  for (int u = 0; u < kTile; ++u) {
    beyond[u] = (std::abs(P[u]) >= half + F[u]) | (std::abs(Q[u]) >= half + F[u]);
    edges |= lanes.at_square_edge(u, half) & !beyond[u] & (u < n);
  }
  if (!edges) {  // the edge passes by this row: the ground or the white
    for (int u = 0; u < n; ++u) rho[u] = beyond[u] ? rho[u] : white;
    return;
  }
  const RowJacobians<kTile> jac(k, u0, v, n);
  float out[kTile];
  for (int u = 0; u < kTile; ++u) {
    const float ground = u < n ? rho[u] : 0.0f;
    // Beside a pixel without a ray: an isotropic footprint, as edge_reflectance() does.
    const bool finite = jac.finite[u];
    const float j0 = finite ? jac.j0[u] : isotropic_jacobian(F[u]), j1 = finite ? jac.j1[u] : 0.0f;
    const float j2 = finite ? jac.j2[u] : 0.0f, j3 = finite ? jac.j3[u] : isotropic_jacobian(F[u]);
    const float ax = std::abs(P[u]), ay = std::abs(Q[u]);
    const float cover_x = ax > half - F[u] ? edge_coverage_flat(half - ax, j0, j2) : 1.0f;
    const float cover_y = ay > half - F[u] ? edge_coverage_flat(half - ay, j1, j3) : 1.0f;
    const float square = cover_x * cover_y;
    const float edge = square < 1 ? white * square + (1 - square) * ground : white * square;
    out[u] = beyond[u] ? ground : edge;
  }
  for (int u = 0; u < n; ++u) rho[u] = out[u];
}

float PadRenderer::edge_reflectance(float X, float Y, float w, float dither, const PoseConstants& k,
                                    int u, int v, const uint16_t* list, size_t count, float base,
                                    float ground) const {
  const float ax = std::abs(X), ay = std::abs(Y);
  // Second pass with the pixel's footprint: ∂(X, Y)/∂(u, v) from the ray table.
  const float* xs = k.rays->x_row(v);
  const float* ys = k.rays->y_row(v);
  const ptrdiff_t row = k.rays->row_stride();
  Jacobian J;
  ground_jacobian(k, xs[u], ys[u], xs[u - 1], ys[u - 1], xs[u + 1], ys[u + 1], xs[u - row],
                  ys[u - row], xs[u + row], ys[u + row], J.j);
  if (!(std::isfinite(J.j[0]) && std::isfinite(J.j[1]) && std::isfinite(J.j[2]) &&
        std::isfinite(J.j[3]))) {
    // Beside a pixel without a ray (outside the lens model): an isotropic footprint.
    J.j[0] = J.j[3] = isotropic_jacobian(w);
    J.j[1] = J.j[2] = 0;
  }

  float black = base;
  for (size_t n = 0; n < count; ++n) {
    const Disc& d = discs_[list[n]];
    const float ex = X - d.cx, ey = Y - d.cy, d2 = ex * ex + ey * ey;
    const float reach = d.r + w;
    if (d2 >= reach * reach) continue;
    const float dist = std::sqrt(d2);
    black += circle_coverage(ex, ey, dist, d.r, w, J);
    if (d.ri > 0) black -= circle_coverage(ex, ey, dist, d.ri, w, J);
  }
  float square = 1;
  if (ax > half_ - w) square *= edge_coverage(half_ - ax, J.j[0], J.j[2]);
  if (ay > half_ - w) square *= edge_coverage(half_ - ay, J.j[1], J.j[3]);
  black = std::clamp(black, 0.0f, 1.0f);
  float rho = white_ * std::max(square - black, 0.0f) + black_ * black;
  if (square < 1)
    rho += (1 - square) * (ground == ground ? ground : ground_->reflectance(X, Y, w, dither));
  return rho;
}

template <bool kAccumulate, bool kShadow>
void PadRenderer::render_pose(const CameraPose& pose, const ShadowCaster* shadow,
                              float* out) const {
  const int W = width(), H = height();
  const Eigen::Vector3d C = pose.center_p();
  const double E = scene_.lighting.ground_irradiance();
  if (!(C.z() > 1e-6)) {  // at or under the ground: dark
    if constexpr (!kAccumulate) std::fill(out, out + static_cast<size_t>(W) * H, 0.0f);
    return;
  }
  PoseConstants k;
  const Eigen::Matrix3d R_p_c = pose.R_c_p.transpose();
  for (int i = 0; i < 9; ++i) k.r[i] = static_cast<float>(R_p_c(i / 3, i % 3));
  k.cx = static_cast<float>(C.x());
  k.cy = static_cast<float>(C.y());
  k.cz = static_cast<float>(C.z());
  k.footprint_k =
      static_cast<float>(1.01 * rays_->max_magnification() / std::min(camera_.fx(), camera_.fy()));
  k.rays = rays_.get();
  const float sky = static_cast<float>(scene_.sky_factor * E);
  const float lit = static_cast<float>(E);
  const float sun_part = static_cast<float>(E - scene_.lighting.shadow_irradiance());
  const GroundTexture& ground = *ground_;

  // Tile by tile first: what each tile sees, and the shadow's parts over it.
  // Then per row: ground points and the ground's reflectance where the tiles
  // need them (vectorised), what each pixel of a tile sees, the shadow, E·ρ.
  RowScratch row(W);
  std::vector<float> dither(4 * static_cast<size_t>(W));
  for (int j = 0; j < 4; ++j)
    for (int u = 0; u < W; ++u) dither[static_cast<size_t>(j) * W + u] = kDither[j][u & 3];
  const float* ground_x = row.ground_x();
  const float* ground_y = row.ground_y();
  const float* footprint = row.footprint();
  const float* down = row.down();
  float* rho = row.reflectance();
  float* irradiance = row.irradiance();
  const int tiles_x = (W + kTile - 1) / kTile;
  const std::vector<TileBounds> bounds = tile_bounds(tile_corners(k, kTile), kTile);
  std::vector<uint8_t> tile_kind;
  std::vector<NearDiscs> tile_near;
  classify_tiles(bounds, kTile, tile_kind, tile_near);
  std::vector<uint32_t> shadow_parts;
  std::vector<uint8_t> shadow_full;
  if constexpr (kShadow) shadow_tiles(bounds, *shadow, kTile, shadow_parts, shadow_full);
  // Per row of tiles, once for its rows of pixels: the spans that need the
  // ground's reflectance (tiles of the ground, or of the pad's edge) and the
  // ground points it needs, those that need ground points alone (tiles near a
  // few discs' edges, or that the shadow's edge may cross), the tiles that see
  // more than the ground and those the shadow may reach.
  std::vector<std::pair<int, int>> fetch_spans, point_spans;
  std::vector<int> pad_tiles, shade_tiles;
  // (Room for a whole row of tiles, so that no row grows them.)
  for (auto* spans : {&fetch_spans, &point_spans}) spans->reserve(tiles_x);
  for (auto* tiles : {&pad_tiles, &shade_tiles}) tiles->reserve(tiles_x);
  const uint8_t *kinds = nullptr, *full = nullptr;
  const NearDiscs* nears = nullptr;
  const uint32_t* parts = nullptr;
  std::fill(irradiance, irradiance + W, lit);  // and again by shade_row() after each row
  for (int v = 0; v < H; ++v) {
    if (v % kTile == 0) {
      const size_t first = static_cast<size_t>(v / kTile) * tiles_x;
      kinds = tile_kind.data() + first;
      nears = tile_near.data() + first;
      if constexpr (kShadow) {
        full = shadow_full.data() + first;
        parts = shadow_parts.data() + first;
      }
      const auto seen = [&](int i) {
        return kinds[i] == kTileMixed || kinds[i] == kTileGround || kinds[i] == kTileBorder;
      };
      spans_of(tiles_x, kTile, W, seen, fetch_spans);
      spans_of(tiles_x, kTile, W, [&](int i) {
        return !seen(i) && (kinds[i] == kTileNear || (kShadow && !full[i] && parts[i]));
      }, point_spans);
      pad_tiles.clear();
      shade_tiles.clear();
      for (int i = 0; i < tiles_x; ++i) {
        if (kinds[i] != kTileGround) pad_tiles.push_back(i);
        if (kShadow && (full[i] || parts[i])) shade_tiles.push_back(i);
      }
    }
    const float* xs = rays_->x_row(v);
    const float* dither_row = dither.data() + static_cast<size_t>(v & 3) * W;
    const auto points = [&](int begin, int end, bool texture) {
      ground_points(xs + begin, rays_->y_row(v) + begin, rays_->length_row(v) + begin,
                    dither_row + begin, end - begin, k, texture, row.ground_x() + begin,
                    row.ground_y() + begin, row.footprint() + begin, row.down() + begin,
                    row.texel() + begin, row.tx() + begin, row.ty() + begin);
    };
    for (const auto& [begin, end] : fetch_spans) {
      points(begin, end, true);
      ground.fetch_row(row.texel() + begin, row.tx() + begin, row.ty() + begin, end - begin,
                       rho + begin);
    }
    for (const auto& [begin, end] : point_spans) points(begin, end, false);
    // What each pixel sees: the ground (fetched above), one colour of the pad,
    // the edges of the few discs near a tile, or else whatever the grids say.
    const auto near_tile = [&](int begin, int end, const NearDiscs& near) {
      const uint32_t edges = near_one_colour(end - begin, ground_x + begin, ground_y + begin,
                                             footprint + begin, near, rho + begin);
      if (!edges) return;
      // The pixels at an edge: all of the tile's row at once, then one by one
      // where that cannot do.
      float at_edge[kTile];
      const uint32_t slow = near_edges(k, begin, v, end - begin, ground_x + begin,
                                       ground_y + begin, footprint + begin, near, at_edge);
      for (int u = begin; u < end; ++u) {
        const uint32_t bit = 1u << (u - begin);
        if (!(edges & bit)) continue;
        rho[u] = slow & bit ? edge_reflectance(ground_x[u], ground_y[u], footprint[u],
                                               dither_row[u], k, u, v, near.disc, near.count,
                                               near.black)
                            : at_edge[u - begin];
      }
    };
    const auto mixed_tile = [&](int begin, int end) {
      for (int u = begin; u < end; ++u) {
        if (!(down[u] < -kMinDownward)) {
          rho[u] = xs[u] == xs[u] ? sky : 0.0f;  // the sky, or a pixel without a ray
          irradiance[u] = 1;
          continue;
        }
        const float X = ground_x[u], Y = ground_y[u], w = footprint[u];
        // Most pixels see only the ground (fetched above), or a part of the pad
        // that is all white or all black; the others take the longer way.
        const float ax = std::abs(X), ay = std::abs(Y);
        if (ax >= half_ + w || ay >= half_ + w) continue;
        // The discs to ask: the finest grid's that holds the footprint, else all.
        const uint16_t* list = all_discs_.data();
        size_t count = all_discs_.size();
        if (const DiscGrid* grid = grid_for(w)) {
          const size_t c = grid->index(X, Y);
          if (ax <= half_ - w && ay <= half_ - w && grid->state[c] != DiscGrid::kMixed) {
            rho[u] = grid->state[c] == DiscGrid::kWhite ? white_ : black_;
            continue;
          }
          list = grid->discs.data() + grid->start[c];
          count = grid->start[c + 1] - grid->start[c];
        }
        // (one_colour() leaves rho alone where it fails: the ground fetched above.)
        if (!one_colour(X, Y, w, list, count, 0, rho[u]))
          rho[u] = edge_reflectance(X, Y, w, dither_row[u], k, u, v, list, count, 0, rho[u]);
      }
    };
    for (const int i : pad_tiles) {
      const int begin = i * kTile, end = std::min(W, begin + kTile);
      switch (kinds[i]) {
        case kTileWhite:
        case kTileBlack: {
          const float colour = kinds[i] == kTileWhite ? white_ : black_;
          if (end - begin == kTile)  // a whole tile's row: one vector store
            for (int u = 0; u < kTile; ++u) rho[begin + u] = colour;
          else
            std::fill(rho + begin, rho + end, colour);
          break;
        }
        case kTileNear:
          near_tile(begin, end, nears[i]);
          break;
        case kTileBorder:
          border_edges(k, begin, v, end - begin, ground_x + begin, ground_y + begin,
                       footprint + begin, rho + begin);
          break;
        default:
          mixed_tile(begin, end);
      }
    }
    if constexpr (kShadow) {
      for (const int i : shade_tiles) {
        const int begin = i * kTile, end = std::min(W, begin + kTile);
        if (full[i]) {  // its corners see the ground: all of it does
          for (int u = begin; u < end; ++u) irradiance[u] -= sun_part;
          continue;
        }
        float hidden[ShadowCaster::kRow];
        static_assert(ShadowCaster::kRow >= kTile);
        shadow->fraction_row(ground_x + begin, ground_y + begin, footprint + begin, end - begin,
                             parts[i], hidden);
        for (int u = begin; u < end; ++u)
          if (down[u] < -kMinDownward && shadow->may_shadow(ground_x[u], ground_y[u]))
            irradiance[u] -= sun_part * hidden[u - begin];
      }
    }
    shade_row<kAccumulate>(rho, irradiance, W, lit, out + static_cast<size_t>(v) * W);
  }
}

PadRenderer::TileCorners PadRenderer::tile_corners(const PoseConstants& k, int tile) const {
  const int W = width(), H = height();
  TileCorners c;
  c.nx = (W + tile - 1) / tile + 1;
  c.ny = (H + tile - 1) / tile + 1;
  const int nx = c.nx;
  const size_t size = static_cast<size_t>(nx) * c.ny;
  c.x.resize(size);
  c.y.resize(size);
  c.w.resize(size);
  // A row of corners at a time through ground_points (rays gathered from the
  // ray table; no texture coordinates).
  std::vector<float> in(3 * static_cast<size_t>(nx)), down(nx);
  float *xs = in.data(), *ys = xs + nx, *lengths = ys + nx;
  for (int j = 0; j < c.ny; ++j) {
    const int v = std::min(j * tile, H - 1);
    for (int i = 0; i < nx; ++i) {
      const int u = std::min(i * tile, W - 1);
      xs[i] = k.rays->x_row(v)[u];
      ys[i] = k.rays->y_row(v)[u];
      lengths[i] = k.rays->length_row(v)[u];
    }
    const size_t row = static_cast<size_t>(j) * nx;
    float *gx = c.x.data() + row, *gy = c.y.data() + row, *foot = c.w.data() + row;
    ground_points(xs, ys, lengths, nullptr, nx, k, false, gx, gy, foot, down.data(), nullptr,
                  nullptr, nullptr);
    for (int i = 0; i < nx; ++i)
      if (!(down[i] < -kMinDownward)) gx[i] = gy[i] = foot[i] = NAN;
  }
  return c;
}

/// A tile's corners' ground points: the bounding box, the largest footprint and
/// the corners themselves; `ground` false where a corner's ray misses the ground.
struct PadRenderer::TileBounds {
  std::array<Eigen::Vector2f, 4> at;
  float lo_x, hi_x, lo_y, hi_y, w;
  bool ground;
  /// Room for the footprints and for the lens bending the tile's edges [m].
  float margin() const { return 2 * w; }
  Eigen::Vector2f centre;  // the corners' mean
  float radius;            // the farthest corner's distance from it [m]
};

namespace {

/// TileBounds' quantities for a row of n tiles from the rows of their corners
/// above (x0, y0, w0) and below (x1, y1, w1): branch-free, so that it vectorises.
__attribute__((noinline, target_clones("arch=x86-64-v4", "avx2", "default"))) void
tile_row_bounds(const float* __restrict x0, const float* __restrict x1, const float* __restrict y0,
                const float* __restrict y1, const float* __restrict w0, const float* __restrict w1,
                int n, float* __restrict lo_x, float* __restrict hi_x, float* __restrict lo_y,
                float* __restrict hi_y, float* __restrict w, float* __restrict mx,
                float* __restrict my, float* __restrict radius, float* __restrict ground) {
  for (int i = 0; i < n; ++i) {
    const float xs[4] = {x0[i], x0[i + 1], x1[i], x1[i + 1]};
    const float ys[4] = {y0[i], y0[i + 1], y1[i], y1[i + 1]};
    const float ws[4] = {w0[i], w0[i + 1], w1[i], w1[i + 1]};
    float finite = 1;  // NaN where a corner misses the ground
    for (int q = 0; q < 4; ++q) finite *= (xs[q] - xs[q]) + (ys[q] - ys[q]) + (ws[q] - ws[q]) + 1;
    ground[i] = finite;
    lo_x[i] = std::min(std::min(xs[0], xs[1]), std::min(xs[2], xs[3]));
    hi_x[i] = std::max(std::max(xs[0], xs[1]), std::max(xs[2], xs[3]));
    lo_y[i] = std::min(std::min(ys[0], ys[1]), std::min(ys[2], ys[3]));
    hi_y[i] = std::max(std::max(ys[0], ys[1]), std::max(ys[2], ys[3]));
    w[i] = std::max(std::max(ws[0], ws[1]), std::max(ws[2], ws[3]));
    const float cx = 0.25f * (((xs[0] + xs[1]) + xs[2]) + xs[3]);
    const float cy = 0.25f * (((ys[0] + ys[1]) + ys[2]) + ys[3]);
    float farthest = 0;  // squared
    for (int q = 0; q < 4; ++q) {
      const float dx = xs[q] - cx, dy = ys[q] - cy;
      farthest = std::max(farthest, dx * dx + dy * dy);
    }
    mx[i] = cx;
    my[i] = cy;
    radius[i] = std::sqrt(farthest);
  }
}

}  // namespace

std::vector<PadRenderer::TileBounds> PadRenderer::tile_bounds(const TileCorners& c,
                                                              int tile) const {
  const int tiles_x = (width() + tile - 1) / tile, tiles_y = (height() + tile - 1) / tile;
  std::vector<TileBounds> bounds(static_cast<size_t>(tiles_x) * tiles_y);
  // A row of tiles at a time, each quantity over the row (it vectorises), then
  // into the tiles. Corner q of a tile: (i + q % 2, j + q / 2).
  std::vector<float> rows(9 * static_cast<size_t>(tiles_x));
  float *lo_x = rows.data(), *hi_x = lo_x + tiles_x, *lo_y = hi_x + tiles_x,
        *hi_y = lo_y + tiles_x, *w = hi_y + tiles_x, *mx = w + tiles_x, *my = mx + tiles_x,
        *radius = my + tiles_x, *ground = radius + tiles_x;
  for (int j = 0; j < tiles_y; ++j) {
    const size_t top = static_cast<size_t>(j) * c.nx, bottom = top + c.nx;
    const float *x0 = c.x.data() + top, *x1 = c.x.data() + bottom;
    const float *y0 = c.y.data() + top, *y1 = c.y.data() + bottom;
    const float *w0 = c.w.data() + top, *w1 = c.w.data() + bottom;
    tile_row_bounds(x0, x1, y0, y1, w0, w1, tiles_x, lo_x, hi_x, lo_y, hi_y, w, mx, my, radius,
                    ground);
    for (int i = 0; i < tiles_x; ++i) {
      TileBounds& b = bounds[static_cast<size_t>(j) * tiles_x + i];
      b.ground = ground[i] == 1;
      b.at = {Eigen::Vector2f(x0[i], y0[i]), Eigen::Vector2f(x0[i + 1], y0[i + 1]),
              Eigen::Vector2f(x1[i], y1[i]), Eigen::Vector2f(x1[i + 1], y1[i + 1])};
      b.lo_x = lo_x[i];
      b.hi_x = hi_x[i];
      b.lo_y = lo_y[i];
      b.hi_y = hi_y[i];
      b.w = w[i];
      b.centre = Eigen::Vector2f(mx[i], my[i]);
      b.radius = radius[i];
    }
  }
  return bounds;
}

void PadRenderer::classify_tiles(const std::vector<TileBounds>& bounds, int tile,
                                 std::vector<uint8_t>& kind, std::vector<NearDiscs>& near) const {
  const int tiles_x = (width() + tile - 1) / tile, tiles_y = (height() + tile - 1) / tile;
  kind.assign(static_cast<size_t>(tiles_x) * tiles_y, kTileMixed);
  near.assign(kind.size(), NearDiscs{});
  if (!tile_shortcuts_) return;
  if (rays_->invalid_pixels() > 0) return;  // a tile might hold a pixel without a ray
  for (int j = 0; j < tiles_y; ++j)
    for (int i = 0; i < tiles_x; ++i) {
      const TileBounds& b = bounds[static_cast<size_t>(j) * tiles_x + i];
      if (!b.ground) continue;
      const float m = b.margin();
      uint8_t& k = kind[static_cast<size_t>(j) * tiles_x + i];
      if (b.lo_x - m >= half_ || b.hi_x + m <= -half_ || b.lo_y - m >= half_ ||
          b.hi_y + m <= -half_) {
        k = kTileGround;
        continue;
      }
      const Eigen::Vector2f& c = b.centre;
      const float reach = b.radius + m;  // of the tile's pixels' footprints from its centre
      if (!(b.hi_x + m <= half_ && b.lo_x - m >= -half_ && b.hi_y + m <= half_ &&
            b.lo_y - m >= -half_)) {
        // Across the square's edge: a border tile where no disc is within reach.
        const auto clear = [&](const Disc& d) {
          const float ex = c.x() - d.cx, ey = c.y() - d.cy, far = d.r + reach;
          return ex * ex + ey * ey > far * far;
        };
        if (std::all_of(discs_.begin(), discs_.end(), clear)) k = kTileBorder;
        continue;
      }
      // Inside the square: one colour if no disc's edge (outer or inner) comes
      // within reach of the tile's centre (its corners' distance, plus the
      // margin). A grid lists every disc whose edge is within a cell of a cell.
      const DiscGrid* grid = grid_for(reach);
      if (!grid) continue;
      // Else, when the edges of three discs at most are within reach, the
      // tile's pixels need ask only those.
      const size_t cell = grid->index(c.x(), c.y());
      NearDiscs& list = near[static_cast<size_t>(j) * tiles_x + i];
      bool few = true, black = false;
      for (uint32_t n = grid->start[cell]; n < grid->start[cell + 1] && few; ++n) {
        const Disc& d = discs_[grid->discs[n]];
        const float ex = c.x() - d.cx, ey = c.y() - d.cy, dist = std::sqrt(ex * ex + ey * ey);
        if (std::abs(dist - d.r) > reach && (d.ri == 0 || std::abs(dist - d.ri) > reach))
          black = black || (dist < d.r && dist > d.ri);
        else if (list.count < std::size(list.disc))
          list.disc[list.count++] = grid->discs[n];
        else
          few = false;
      }
      if (!few) continue;
      list.black = black;
      k = list.count > 0 ? kTileNear : (black ? kTileBlack : kTileWhite);
    }
}

void PadRenderer::shadow_tiles(const std::vector<TileBounds>& bounds, const ShadowCaster& shadow,
                               int tile, std::vector<uint32_t>& parts,
                               std::vector<uint8_t>& full) const {
  const int tiles_x = (width() + tile - 1) / tile, tiles_y = (height() + tile - 1) / tile;
  parts.assign(static_cast<size_t>(tiles_x) * tiles_y, ShadowCaster::kAll);
  full.assign(parts.size(), 0);
  for (int j = 0; j < tiles_y; ++j)
    for (int i = 0; i < tiles_x; ++i) {
      // A tile's corners: pixels (8i, 8j) … (8i + 8, 8j + 8), the last one
      // the next tile's first (or the image's last pixel).
      const TileBounds& b = bounds[static_cast<size_t>(j) * tiles_x + i];
      if (!b.ground) continue;  // the horizon crosses it: pixel by pixel, every part
      const float margin = b.margin(), w = b.w;
      const size_t t = static_cast<size_t>(j) * tiles_x + i;
      parts[t] =
          shadow.parts_near(b.lo_x - margin, b.hi_x + margin, b.lo_y - margin, b.hi_y + margin);
      // Parts whose shadow stays clear of the whole tile, and a part that
      // hides all of it.
      for (uint32_t bits = parts[t]; bits; bits &= bits - 1) {
        const uint32_t part = bits & -bits;
        if (shadow.lights_all(part, b.centre, b.radius + margin, 2 * w)) parts[t] &= ~part;
      }
      for (uint32_t bits = parts[t]; bits && !full[t]; bits &= bits - 1)
        full[t] = shadow.hides_all(bits & -bits, b.at, 2 * w);
    }
}

void PadRenderer::render(std::span<const CameraPose> poses, const ShadowCaster* shadow,
                         std::span<float> out) const {
  if (out.size() != static_cast<size_t>(width()) * height())
    throw std::invalid_argument("PadRenderer: wrong output size");
  if (poses.empty()) throw std::invalid_argument("PadRenderer: no pose");
  for (size_t i = 0; i < poses.size(); ++i) {
    if (shadow) {
      if (i == 0)
        render_pose<false, true>(poses[i], shadow, out.data());
      else
        render_pose<true, true>(poses[i], shadow, out.data());
    } else {
      if (i == 0)
        render_pose<false, false>(poses[i], nullptr, out.data());
      else
        render_pose<true, false>(poses[i], nullptr, out.data());
    }
  }
  if (poses.size() > 1) {
    const float scale = 1.0f / static_cast<float>(poses.size());
    for (float& x : out) x *= scale;
  }
}

std::vector<float> PadRenderer::render(const CameraPose& pose) const {
  std::vector<float> out(static_cast<size_t>(width()) * height());
  render(std::span<const CameraPose>(&pose, 1), nullptr, out);
  return out;
}

}  // namespace sim_camera
