#include <sim_camera/motion_blur.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace sim_camera {

namespace {

/// The image motion [px] from pose a to pose b of what pixel `px` sees at a:
/// the ground, or for rays above the horizon a point 1 km away; (1e6, 1e6)
/// for a point behind the camera at b.
Eigen::Vector2d motion_at(const landing::CameraModel& camera, const CameraPose& a,
                          const CameraPose& b, const Eigen::Vector2d& px) {
  const Eigen::Vector3d C = a.center_p();
  const Eigen::Vector2d n = camera.unproject(px);
  const Eigen::Vector3d d = a.R_c_p.transpose() * Eigen::Vector3d(n.x(), n.y(), 1.0);
  Eigen::Vector3d X = C + 1000.0 * d.normalized();
  if (d.z() < -1e-9 && C.z() > 0) {
    const double s = -C.z() / d.z();
    if (s * d.norm() < 1000.0) X = C + s * d;
  }
  const auto q = camera.project(b.R_c_p * X + b.t_c_p);
  return q ? Eigen::Vector2d(*q - px) : Eigen::Vector2d(1e6, 1e6);
}

/// The motion at the (n + 1)² corners of n × n tiles, row-major.
std::vector<Eigen::Vector2d> motion_lattice(const landing::CameraModel& camera, const CameraPose& a,
                                            const CameraPose& b, int n) {
  std::vector<Eigen::Vector2d> m;
  m.reserve(static_cast<size_t>(n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.push_back(motion_at(camera, a, b,
                            {(camera.width() - 1) * i / static_cast<double>(n),
                             (camera.height() - 1) * j / static_cast<double>(n)}));
  return m;
}

/// The mean of `m` and the largest distance of one of them from it.
std::pair<Eigen::Vector2d, double> mean_and_spread(std::span<const Eigen::Vector2d> m) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& v : m) mean += v / static_cast<double>(m.size());
  double spread = 0;
  for (const Eigen::Vector2d& v : m) spread = std::max(spread, (v - mean).norm());
  return {mean, spread};
}

}  // namespace

double image_motion_px(const landing::CameraModel& camera, const CameraPose& a,
                       const CameraPose& b) {
  double worst = 0;
  for (const Eigen::Vector2d& m : motion_lattice(camera, a, b, 4)) worst = std::max(worst, m.norm());
  return worst;
}

ExposurePlan plan_exposure(const std::function<CameraPose(double)>& pose_at,
                           const landing::CameraModel& camera, const BlurOptions& options) {
  ExposurePlan plan;
  if (options.max_samples <= 1 || options.px_per_sample <= 0) {
    plan.poses.push_back(pose_at(0.5));
    return plan;
  }
  const CameraPose open = pose_at(0.0), close = pose_at(1.0);
  const std::vector<Eigen::Vector2d> coarse = motion_lattice(camera, open, close, 4);
  double worst = 0;
  for (const Eigen::Vector2d& m : coarse) worst = std::max(worst, m.norm());
  if (options.streak_tolerance_px > 0) {
    const auto [mean, spread] = mean_and_spread(coarse);
    if (spread <= options.streak_tolerance_px) {
      plan.poses.push_back(pose_at(0.5));
      plan.tiles = 1;
      plan.streaks = {mean};
      return plan;
    }
    // Tile by tile, finer where need be: each tile's corners must move alike.
    for (const int tiles : kStreakTiles) {
      const std::vector<Eigen::Vector2d> fine = motion_lattice(camera, open, close, tiles);
      std::vector<Eigen::Vector2d> streaks;
      streaks.reserve(static_cast<size_t>(tiles) * tiles);
      bool uniform = true;
      for (int j = 0; j < tiles && uniform; ++j)
        for (int i = 0; i < tiles && uniform; ++i) {
          const int c = j * (tiles + 1) + i;
          const std::array<Eigen::Vector2d, 4> corners{fine[c], fine[c + 1], fine[c + tiles + 1],
                                                       fine[c + tiles + 2]};
          const auto [mean, spread] = mean_and_spread(corners);
          uniform = spread <= options.streak_tolerance_px;
          streaks.push_back(mean);
        }
      if (uniform) {
        plan.poses.push_back(pose_at(0.5));
        plan.tiles = tiles;
        plan.streaks = std::move(streaks);
        return plan;
      }
    }
  }
  const int n = static_cast<int>(std::clamp(std::ceil(worst / options.px_per_sample), 1.0,
                                            static_cast<double>(options.max_samples)));
  plan.poses.reserve(n);
  for (int i = 0; i < n; ++i) plan.poses.push_back(pose_at((i + 0.5) / n));
  return plan;
}

namespace {

/// n floats side by side (GCC's vector extension: one register where the
/// target has one that wide, else several).
template <int n>
using Floats __attribute__((vector_size(n * sizeof(float)))) = float;

/// A streak's kernel: its weights on a square of integer offsets, and those
/// that are not zero as a list. Reused from tile to tile.
struct SmearKernel {
  struct Tap {
    int ox, oy;
    float w;
  };
  std::vector<double> dense;
  std::vector<Tap> taps;
  std::vector<const float*> rows;  // each tap's source row, for the row at hand
};

/// dst over the rectangle [x0, x1) × [y0, y1) from src smeared along `streak`
/// (the whole of src readable, edges clamped).
__attribute__((flatten, target_clones("arch=x86-64-v4", "avx2", "default"))) void smear(
    const float* src, float* dst, int width, int height, int x0, int x1, int y0, int y1,
    const Eigen::Vector2d& streak, SmearKernel& kernel) {
  const double length = streak.norm();
  if (!(length >= 0.1)) {
    // Copied 16 floats at a time: a tile's row is short, and a copy of
    // variable length would be a `rep movs`, slow to start.
    for (int y = y0; y < y1; ++y) {
      const float* from = src + static_cast<size_t>(y) * width;
      float* to = dst + static_cast<size_t>(y) * width;
      int x = x0;
      for (; x + 16 <= x1; x += 16) {
        Floats<16> v;
        std::memcpy(&v, from + x, sizeof v);
        std::memcpy(to + x, &v, sizeof v);
      }
      for (; x < x1; ++x) to[x] = from[x];
    }
    return;
  }
  // The segment as taps a quarter pixel apart, each bilinear: a small kernel
  // of integer offsets and weights.
  const int taps = std::max(2, static_cast<int>(std::ceil(length / 0.25)) + 1);
  const int reach =
      static_cast<int>(std::ceil(0.5 * std::max(std::abs(streak.x()), std::abs(streak.y())))) + 1;
  const int side = 2 * reach + 1;
  std::vector<double>& dense = kernel.dense;
  dense.assign(static_cast<size_t>(side) * side, 0.0);
  for (int k = 0; k < taps; ++k) {
    const Eigen::Vector2d o = streak * (static_cast<double>(k) / (taps - 1) - 0.5);
    const double fx = std::floor(o.x()), fy = std::floor(o.y());
    const double tx = o.x() - fx, ty = o.y() - fy;
    const int ix = static_cast<int>(fx) + reach, iy = static_cast<int>(fy) + reach;
    dense[iy * side + ix] += (1 - tx) * (1 - ty);
    dense[iy * side + ix + 1] += tx * (1 - ty);
    dense[(iy + 1) * side + ix] += (1 - tx) * ty;
    dense[(iy + 1) * side + ix + 1] += tx * ty;
  }
  // The kernel's taps with their weights; then row by row, every tap (the
  // few source rows a row needs stay in the cache).
  kernel.taps.clear();
  for (int oy = -reach; oy <= reach; ++oy)
    for (int ox = -reach; ox <= reach; ++ox) {
      const double sum = dense[(oy + reach) * side + ox + reach];
      if (!(sum > 0)) continue;
      const float w = static_cast<float>(sum / taps);
      if (w > 0) kernel.taps.push_back({ox, oy, w});
    }
  // Columns whose sources x + ox lie inside the image for every tap: there,
  // blocks of pixels sum all their taps in registers; at the image's edges the
  // sources are clamped. The same sums in the same order either way.
  int lo = x0, room = width;  // room: x + ox < width for every tap where x < room
  for (const SmearKernel::Tap& t : kernel.taps) {
    lo = std::max(lo, -t.ox);
    room = std::min(room, width - t.ox);
  }
  const int hi = std::max(std::min(x1, room), lo);
  // Rows a few at a time: their sums are independent, so that each tap's
  // additions need not wait for the tap before.
  const size_t n = kernel.taps.size();
  std::vector<const float*>& rows = kernel.rows;  // each row's source row, tap by tap
  rows.resize(3 * n);
  const auto group = [&]<int kRows>(int y) {
    for (int r = 0; r < kRows; ++r)
      for (size_t k = 0; k < n; ++k)
        rows[r * n + k] =
            src + static_cast<size_t>(std::clamp(y + r + kernel.taps[k].oy, 0, height - 1)) * width;
    const auto clamped = [&](int x) {
      for (int r = 0; r < kRows; ++r) {
        float sum = 0;
        for (size_t k = 0; k < n; ++k)
          sum += kernel.taps[k].w * rows[r * n + k][std::clamp(x + kernel.taps[k].ox, 0, width - 1)];
        dst[static_cast<size_t>(y + r) * width + x] = sum;
      }
    };
    // m pixels at a time, every tap's; `stored` of them kept.
    const auto block = [&]<int m>(int x, int stored) {
      Floats<m> sum[kRows] = {};
      for (size_t k = 0; k < n; ++k) {
        const int ox = kernel.taps[k].ox;
        const float w = kernel.taps[k].w;
        for (int r = 0; r < kRows; ++r) {
          Floats<m> v;
          std::memcpy(&v, rows[r * n + k] + x + ox, sizeof v);
          sum[r] += w * v;
        }
      }
      for (int r = 0; r < kRows; ++r) {
        float* to = dst + static_cast<size_t>(y + r) * width + x;
        if (stored == m)  // one vector store (a copy of variable length is a `rep movs`)
          std::memcpy(to, &sum[r], sizeof sum[r]);
        else
          for (int i = 0; i < stored; ++i) to[i] = sum[r][i];
      }
    };
    for (int x = x0; x < lo; ++x) clamped(x);
    // Blocks of 16 where the rows have room for 16 from every tap (the last
    // may reach beyond the span: computed, not stored), then of 8 and 4, then
    // one by one.
    int x = lo;
    for (; x < hi && x + 16 <= room; x += 16) block.template operator()<16>(x, std::min(16, hi - x));
    x = std::min(x, hi);
    for (; x + 8 <= hi; x += 8) block.template operator()<8>(x, 8);
    for (; x + 4 <= hi; x += 4) block.template operator()<4>(x, 4);
    for (; x < x1; ++x) clamped(x);
  };
  int y = y0;
  for (; y + 3 <= y1; y += 3) group.template operator()<3>(y);
  for (; y < y1; ++y) group.template operator()<1>(y);
}

}  // namespace

void blur_streaks(std::vector<float>& image, int width, int height, const ExposurePlan& plan,
                  std::vector<float>& scratch) {
  if (image.size() != static_cast<size_t>(width) * height)
    throw std::invalid_argument("blur_streaks: wrong image size");
  if (!plan.streaked() || width < 1 || height < 1) return;
  if (plan.streaks.size() != static_cast<size_t>(plan.tiles) * plan.tiles)
    throw std::invalid_argument("blur_streaks: a streak per tile needed");
  bool any = false;
  for (const Eigen::Vector2d& s : plan.streaks) any = any || s.norm() >= 0.1;
  if (!any) return;
  scratch.resize(image.size());
  SmearKernel kernel;  // one for every tile, in turn
  const int n = plan.tiles;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      smear(image.data(), scratch.data(), width, height, width * i / n, width * (i + 1) / n,
            height * j / n, height * (j + 1) / n, plan.streaks[static_cast<size_t>(j) * n + i],
            kernel);
  image.swap(scratch);  // the smeared frame, without copying it back
}

}  // namespace sim_camera
