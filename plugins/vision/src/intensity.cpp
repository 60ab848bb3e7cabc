#include <vision/intensity.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace landing::vision {

SurfaceLevels brightest_surface(const GreyView& image, const BrightestSurfaceOptions& o) {
  SurfaceLevels s;
  if (image.empty()) return s;
  const double pixels = static_cast<double>(image.width) * image.height;
  const int step =
      std::max(1, static_cast<int>(std::floor(std::sqrt(pixels / std::max(o.max_samples, 1)))));
  std::array<uint32_t, 256> hist;
  level_histogram(image, step, hist);
  uint32_t total = 0;
  for (uint32_t h : hist) total += h;
  const auto quantile_from_top = [&](double fraction) {
    const double want = fraction * total;
    double seen = 0;
    for (int v = 255; v >= 0; --v) {
      seen += hist[v];
      if (seen >= want) return v;
    }
    return 0;
  };
  s.white = quantile_from_top(o.top_fraction);
  s.threshold = o.threshold_ratio * s.white;
  return s;
}

void level_histogram(const GreyView& image, int step, std::array<uint32_t, 256>& counts) {
  uint32_t part[4][256] = {};
  const int first = step / 2;
  for (int y = first; y < image.height; y += step) {
    const uint8_t* row = image.row(y);
    int x = first;
    for (; x + 3 * step < image.width; x += 4 * step) {
      ++part[0][row[x]];
      ++part[1][row[x + step]];
      ++part[2][row[x + 2 * step]];
      ++part[3][row[x + 3 * step]];
    }
    for (; x < image.width; x += step) ++part[0][row[x]];
  }
  for (int v = 0; v < 256; ++v) counts[v] = part[0][v] + part[1][v] + part[2][v] + part[3][v];
}

double sample(const GreyView& image, const Eigen::Vector2d& p) {
  const double x = std::clamp(p.x(), 0.0, image.width - 1.0),
               y = std::clamp(p.y(), 0.0, image.height - 1.0);
  const int x0 = std::min(static_cast<int>(x), image.width - 2 < 0 ? 0 : image.width - 2);
  const int y0 = std::min(static_cast<int>(y), image.height - 2 < 0 ? 0 : image.height - 2);
  const int x1 = std::min(x0 + 1, image.width - 1), y1 = std::min(y0 + 1, image.height - 1);
  const double fx = x - x0, fy = y - y0;
  return (1 - fy) * ((1 - fx) * image.at(x0, y0) + fx * image.at(x1, y0)) +
         fy * ((1 - fx) * image.at(x0, y1) + fx * image.at(x1, y1));
}

double median(std::span<double> v) {
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<ptrdiff_t>(mid), v.end());
  return v[mid];
}

}  // namespace landing::vision
