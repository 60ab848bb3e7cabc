#include <vision/denoise.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace landing::vision {

double noise_sigma(const GreyView& image) {
  if (image.width < 2 || image.height < 1) return 0;
  // About 16 000 differences, spread over the frame.
  const long pixels = static_cast<long>(image.width) * image.height;
  const int step = std::max(1, static_cast<int>(std::sqrt(pixels / 16000.0)));
  uint32_t counts[256] = {};
  uint32_t total = 0;
  for (int y = step / 2; y < image.height; y += step) {
    const uint8_t* row = image.row(y);
    for (int x = 0; x + 1 < image.width; x += step) {
      ++counts[std::abs(row[x + 1] - row[x])];
      ++total;
    }
  }
  // The median |d|, interpolated within its level (differences are integers).
  uint32_t below = 0;
  for (int v = 0; v < 256; ++v) {
    if (below + counts[v] >= total / 2.0) {
      const double within = counts[v] ? (total / 2.0 - below) / counts[v] : 0;
      return 1.4826 * (v - 0.5 + within) / std::sqrt(2.0) * (v > 0 || within > 0.5);
    }
    below += counts[v];
  }
  return 0;
}

GreyView smooth(const GreyView& image, std::vector<uint8_t>& out, std::vector<uint16_t>& scratch) {
  const int W = image.width, H = image.height;
  out.resize(static_cast<size_t>(W) * H);
  scratch.resize(static_cast<size_t>(W) * H);
  // Across (the border extended by its edge pixels), in sixteenths …
  for (int y = 0; y < H; ++y) {
    const uint8_t* row = image.row(y);
    uint16_t* s = scratch.data() + static_cast<size_t>(y) * W;
    for (int x = 0; x < W; ++x) {
      const auto at = [&](int dx) { return row[std::clamp(x + dx, 0, W - 1)]; };
      s[x] = static_cast<uint16_t>(at(-2) + 4 * at(-1) + 6 * at(0) + 4 * at(1) + at(2));
    }
  }
  // … then down, rounded to grey levels.
  for (int y = 0; y < H; ++y) {
    const auto row = [&](int dy) { return scratch.data() + static_cast<size_t>(std::clamp(y + dy, 0, H - 1)) * W; };
    const uint16_t *a = row(-2), *b = row(-1), *c = row(0), *d = row(1), *e = row(2);
    uint8_t* o = out.data() + static_cast<size_t>(y) * W;
    for (int x = 0; x < W; ++x)
      o[x] = static_cast<uint8_t>((a[x] + 4 * b[x] + 6 * c[x] + 4 * d[x] + e[x] + 128) >> 8);
  }
  return GreyView{out.data(), W, H, W};
}

}  // namespace landing::vision
