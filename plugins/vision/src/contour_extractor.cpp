#include <vision/contour_extractor.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace landing::vision {
namespace {

// Headings in image coordinates (y down): 0 east, 1 south, 2 west, 3 north.
// A right turn is +1, a left turn −1 (mod 4).
constexpr int kDx[4] = {1, 0, -1, 0};
constexpr int kDy[4] = {0, 1, 0, -1};
// The pixels ahead-left and ahead-right of a vertex (vx, vy) for each heading,
// as offsets from the vertex (pixel (x, y) has corners (x, y) and (x+1, y+1)).
constexpr int kAheadLeftX[4] = {0, 0, -1, -1};
constexpr int kAheadLeftY[4] = {-1, 0, 0, -1};
constexpr int kAheadRightX[4] = {0, -1, -1, 0};
constexpr int kAheadRightY[4] = {0, 0, -1, -1};

}  // namespace

void ContourExtractor::extract(const GreyView& image, double threshold, ContourSet& out) {
  out.cracks.clear();
  out.contours.clear();
  out.threshold = threshold;
  out.traced = 0;
  if (image.empty()) return;
  const int W = image.width, H = image.height;
  // dark ⇔ level < T ⇔ level < ceil(T) for integer levels.
  const int t_int = static_cast<int>(std::ceil(threshold));
  if (t_int <= 0) return;  // nothing is dark
  const int t_cmp = std::min(t_int, 256);

  // Marks of W + 1 per row: an image of another size (a window of a frame,
  // then the frame) reuses them, as old stamps never match the new one.
  const size_t marks = static_cast<size_t>(W + 1) * H;
  if (marks_.size() < marks) marks_.resize(marks, 0);
  if (++stamp_ == 0) {  // wrapped: forget every old stamp
    std::fill(marks_.begin(), marks_.end(), 0);
    stamp_ = 1;
  }
  const uint16_t stamp = stamp_;
  const int mw = W + 1;

  auto level = [&](int x, int y) -> int { return image.data[y * image.stride + x]; };
  auto dark = [&](int x, int y) -> bool {
    return x >= 0 && y >= 0 && x < W && y < H && image.data[y * image.stride + x] < t_cmp;
  };
  const double min_edge = options_.min_edge_strength;
  // The contrast across a crack: between its two pixels, or between the next
  // pixels out on either side where that is more. A blurred edge (defocus,
  // motion, a camera's own smoothing) spreads its step over several pixels;
  // the wider span still sees it whole, and noise is no larger across it.
  auto contrast = [&](int dark_x, int dark_y, int light_x, int light_y) -> int {
    const int adjacent = level(light_x, light_y) - level(dark_x, dark_y);
    if (adjacent >= 2 * min_edge) return adjacent;  // a sharp edge: the wider span adds nothing to the test
    const int ox = light_x - dark_x, oy = light_y - dark_y;  // dark → light, one step
    const int lx = light_x + ox, ly = light_y + oy, dx = dark_x - ox, dy = dark_y - oy;
    if (lx < 0 || ly < 0 || lx >= W || ly >= H || dx < 0 || dy < 0 || dx >= W || dy >= H)
      return adjacent;
    return std::max(adjacent, level(lx, ly) - level(dx, dy));
  };

  // Follows the contour through the vertical crack at (cx, cy) (between pixels
  // cx − 1 and cx of row cy), whose dark side is east when `dark_east`.
  auto trace = [&](int cx, int cy, bool dark_east) {
    ++out.traced;
    const uint32_t begin = static_cast<uint32_t>(out.cracks.size());
    const uint32_t cap = options_.max_length;
    uint32_t length = 0;
    int vx = cx, vy = dark_east ? cy : cy + 1;
    int h = dark_east ? 1 : 3;
    const int vx0 = vx, vy0 = vy, h0 = h;
    long long twice_area = 0;  // Σ vx·dy over vertical moves (negated at the end)
    double contrast_sum = 0;
    uint32_t inner_cracks = 0;
    bool border = false;
    int min_x = W, min_y = H, max_x = -1, max_y = -1;
    do {
      // Traverse the crack ahead and note it.
      Crack c;
      int dark_x, dark_y, light_x, light_y;
      bool on_border;
      if (h == 1 || h == 3) {
        const int row = (h == 1) ? vy : vy - 1;
        c = Crack{static_cast<uint16_t>(vx), static_cast<uint16_t>(row), 1};
        marks_[static_cast<size_t>(row) * mw + vx] = stamp;
        twice_area += (h == 1) ? vx : -vx;
        dark_x = (h == 1) ? vx : vx - 1;
        light_x = (h == 1) ? vx - 1 : vx;
        dark_y = light_y = row;
        on_border = vx == 0 || vx == W;
      } else {
        const int col = (h == 0) ? vx : vx - 1;
        c = Crack{static_cast<uint16_t>(col), static_cast<uint16_t>(vy), 0};
        dark_x = light_x = col;
        dark_y = (h == 0) ? vy - 1 : vy;
        light_y = (h == 0) ? vy : vy - 1;
        on_border = vy == 0 || vy == H;
      }
      if (on_border) {
        border = true;
      } else {
        contrast_sum += contrast(dark_x, dark_y, light_x, light_y);
        ++inner_cracks;
      }
      min_x = std::min(min_x, dark_x);
      max_x = std::max(max_x, dark_x);
      min_y = std::min(min_y, dark_y);
      max_y = std::max(max_y, dark_y);
      if (length < cap) out.cracks.push_back(c);
      ++length;
      vx += kDx[h];
      vy += kDy[h];
      // Dark stays on the left; diagonal dark neighbours are connected.
      const bool ahead_right = dark(vx + kAheadRightX[h], vy + kAheadRightY[h]);
      if (ahead_right) {
        h = (h + 1) & 3;
      } else if (!dark(vx + kAheadLeftX[h], vy + kAheadLeftY[h])) {
        h = (h + 3) & 3;
      }
    } while (vx != vx0 || vy != vy0 || h != h0);

    const double mean_contrast = inner_cracks ? contrast_sum / inner_cracks : 0.0;
    const bool keep = length >= options_.min_length && length <= cap && mean_contrast >= min_edge &&
                      (options_.keep_border_contours || !border);
    if (!keep) {
      out.cracks.resize(begin);
      return;
    }
    Contour k;
    k.begin = begin;
    k.end = static_cast<uint32_t>(out.cracks.size());
    k.area = -static_cast<double>(twice_area);
    k.mean_contrast = static_cast<float>(mean_contrast);
    k.touches_border = border;
    k.min_x = min_x;
    k.min_y = min_y;
    k.max_x = max_x;
    k.max_y = max_y;
    out.contours.push_back(k);
  };

  // A vertical crack at column x of row y: start a trace there unless visited
  // or too weak.
  auto candidate = [&](const uint8_t* row, int x, int y) {
    if (marks_[static_cast<size_t>(y) * mw + x] == stamp) return;
    const bool dark_west = x > 0 && row[x - 1] < t_cmp;
    const bool dark_east = x < W && row[x] < t_cmp;
    if (dark_west == dark_east) return;
    if (x > 0 && x < W &&
        (dark_east ? contrast(x, y, x - 1, y) : contrast(x - 1, y, x, y)) < min_edge)
      return;
    trace(x, y, dark_east);
  };

  for (int y = 0; y < H; ++y) {
    const uint8_t* row = image.row(y);
    candidate(row, 0, y);
    int x = 1;
#if defined(__SSE2__)
    if (t_cmp <= 255) {
      const __m128i flip = _mm_set1_epi8(static_cast<char>(0x80));
      const __m128i thr = _mm_set1_epi8(static_cast<char>(t_cmp ^ 0x80));
      for (; x + 16 <= W; x += 16) {
        const __m128i a =
            _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x - 1)), flip);
        const __m128i b =
            _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x)), flip);
        unsigned m = static_cast<unsigned>(
            _mm_movemask_epi8(_mm_xor_si128(_mm_cmplt_epi8(a, thr), _mm_cmplt_epi8(b, thr))));
        while (m) {
          candidate(row, x + __builtin_ctz(m), y);
          m &= m - 1;
        }
      }
    }
#endif
    for (; x < W; ++x)
      if ((row[x - 1] < t_cmp) != (row[x] < t_cmp)) candidate(row, x, y);
    candidate(row, W, y);
  }
}

namespace {

/// The pixels of a crack's line that belong to its edge: from the crack out to
/// either side while the levels keep falling towards the dark side and rising
/// towards the light one (within `tolerance`, for noise), at most `reach`
/// pixels: [*from, *to] in steps k from the crack's first pixel (0; its second
/// is 1). A thin ring or gap beside the edge ends it, so that neither its levels
/// nor its crossings are taken for the edge's.
template <typename At>
void edge_span(const At& at, int lo, int hi, int reach, int& from, int& to) {
  const bool dark_first = at(0) < at(1);
  const int tolerance = 2 + std::abs(at(1) - at(0)) / 10;
  // Towards lower k, then towards higher k, from the crack's two pixels.
  const int falling_down = dark_first ? 1 : -1;  // sign of the change that continues the edge
  from = 0;
  while (from - 1 >= lo && from > 1 - reach &&
         falling_down * (at(from) - at(from - 1)) >= -tolerance)
    --from;
  to = 1;
  while (to + 1 <= hi && to < reach && falling_down * (at(to + 1) - at(to)) >= -tolerance) ++to;
}

/// Subpixel points of a contour's cracks. `local`: each point where the grey
/// level crosses the mid-level of its own neighbourhood (the darkest of the
/// three pixels on the dark side, the lightest of the three on the light side),
/// looked for two pixels either side; else where it crosses `threshold`, one
/// pixel either side.
void edge_points(const GreyView& image, const ContourSet& set, const Contour& contour,
                 double threshold, bool local, int reach, uint32_t step,
                 std::vector<Eigen::Vector2d>& out) {
  const int W = image.width, H = image.height;
  for (uint32_t i = contour.begin; i < contour.end; i += step) {
    const Crack& c = set.cracks[i];
    const int x = c.x, y = c.y;
    // The line through the crack's two pixels: pixel k is k steps from the
    // first (k = 0, west or north of the crack) towards the second (k = 1).
    // (Selected, not branched on: a contour's cracks turn unpredictably.)
    const bool vertical = c.vertical;
    const int first = vertical ? x - 1 : y - 1, size = vertical ? W : H;
    if (first < 0 || first + 1 >= size) continue;
    const ptrdiff_t step_k = vertical ? 1 : image.stride;
    const uint8_t* line = image.data + (vertical ? static_cast<ptrdiff_t>(y) * image.stride + first
                                                 : static_cast<ptrdiff_t>(first) * image.stride + x);
    auto at = [&](int k) -> int { return line[k * step_k]; };
    const int lo = -first, hi = size - 1 - first;  // k within the image
    double t = threshold;
    if (local) {
      const bool dark_first = at(0) < at(1);
      int in = 255, outside = 0;
      for (int s = 0; s < 3; ++s) {
        const int kd = dark_first ? -s : 1 + s, kl = dark_first ? 1 + s : -s;
        if (kd >= lo && kd <= hi) in = std::min(in, at(kd));
        if (kl >= lo && kl <= hi) outside = std::max(outside, at(kl));
      }
      t = 0.5 * (in + outside);
    }
    // The crack's own pair first; the edge's span only when the crossing is elsewhere.
    if (!local && lo <= 0 && hi >= 1) {
      const int a = at(0), b = at(1);
      if ((a < t) != (b < t)) {
        const double f = first + (a - t) / static_cast<double>(a - b);
        out.emplace_back(vertical ? f : x, vertical ? y : f);
        continue;
      }
    }
    int from = 0, to = 1;
    const bool spanned = reach > 1 && !local;
    if (spanned) edge_span(at, lo, hi, reach, from, to);
    for (int pair = 0; pair <= 2 * reach; ++pair) {
      // The pairs (0, 1), (−1, 0), (1, 2), (−2, −1), (2, 3): nearest first.
      const int k = pair == 0 ? 0 : (pair % 2 ? -(pair + 1) / 2 : pair / 2);
      if (k < lo || k + 1 > hi || (spanned && (k < from || k + 1 > to))) continue;
      const int a = at(k), b = at(k + 1);
      if ((a < t) == (b < t)) continue;
      const double f = first + k + (a - t) / static_cast<double>(a - b);
      out.emplace_back(vertical ? f : x, vertical ? y : f);
      break;
    }
  }
}

}  // namespace

EdgeProfile edge_profile(const GreyView& image, const ContourSet& set, const Contour& contour,
                         int reach, int most) {
  const int W = image.width, H = image.height;
  constexpr int kMost = 256;
  most = std::clamp(most, 1, kMost);
  double blurs[kMost], darks[kMost], lights[kMost];
  int n = 0;
  const uint32_t spread = static_cast<uint32_t>(most);
  const uint32_t stride = std::max(1u, (contour.length() + spread - 1) / spread);
  for (uint32_t i = contour.begin; i < contour.end && n < most; i += stride) {
    const Crack& c = set.cracks[i];
    const bool vertical = c.vertical;
    const int first = vertical ? c.x - 1 : c.y - 1, size = vertical ? W : H;
    if (first < 0 || first + 1 >= size) continue;
    const ptrdiff_t step_k = vertical ? 1 : image.stride;
    const uint8_t* line = image.data + (vertical ? static_cast<ptrdiff_t>(c.y) * image.stride + first
                                                 : static_cast<ptrdiff_t>(first) * image.stride + c.x);
    // Pixel k is k steps from the crack's first pixel (0) towards its second (1).
    const auto at = [&](int k) -> int { return line[k * step_k]; };
    int lo = 0, hi = 1;
    edge_span(at, -first, size - 1 - first, reach, lo, hi);
    const bool dark_first = line[0] < line[step_k];
    int dark = 255, light = 0, slope = 0;
    for (int k = lo; k <= hi; ++k) {
      const int v = line[k * step_k];
      if ((k <= 0) == dark_first)
        dark = std::min(dark, v);
      else
        light = std::max(light, v);
      if (k >= -2 && k <= 2 && k + 1 <= hi)
        slope = std::max(slope, std::abs(v - static_cast<int>(line[(k + 1) * step_k])));
    }
    if (slope == 0 || light <= dark) continue;
    blurs[n] = (light - dark) / (slope * std::sqrt(2 * std::numbers::pi));
    darks[n] = dark;
    lights[n] = light;
    ++n;
  }
  EdgeProfile p;
  if (n == 0) return p;
  const auto median = [n](double* v) {
    std::nth_element(v, v + n / 2, v + n);
    return v[n / 2];
  };
  p.blur = median(blurs);
  p.dark = median(darks);
  p.light = median(lights);
  p.samples = n;
  return p;
}

void edge_points(const GreyView& image, const ContourSet& set, const Contour& contour,
                 double threshold, std::vector<Eigen::Vector2d>& out, uint32_t step, int reach) {
  edge_points(image, set, contour, threshold, false, reach, std::max(step, 1u), out);
}

void local_edge_points(const GreyView& image, const ContourSet& set, const Contour& contour,
                       std::vector<Eigen::Vector2d>& out, uint32_t step) {
  edge_points(image, set, contour, 0, true, 2, std::max(step, 1u), out);
}

}  // namespace landing::vision
