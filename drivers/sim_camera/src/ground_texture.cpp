#include <sim_camera/fast_random.hpp>
#include <sim_camera/ground_texture.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <mutex>

namespace sim_camera {

std::optional<Ground> parse_ground(std::string_view name) {
  if (name == "grass") return Ground::kGrass;
  if (name == "snow") return Ground::kSnow;
  if (name == "concrete") return Ground::kConcrete;
  return std::nullopt;
}

std::string_view ground_name(Ground ground) {
  switch (ground) {
    case Ground::kGrass:
      return "grass";
    case Ground::kSnow:
      return "snow";
    case Ground::kConcrete:
      return "concrete";
  }
  return "?";
}

namespace {

using Texels = std::vector<float, HugePageAllocator<float>>;

/// Octaves of periodic value noise on an n×n tile, each uniform random values
/// in [−1, 1] on a lattice of cells × cells (cells divides n), smoothly
/// interpolated, times its amplitude: added to `tile` one octave after the
/// other, their lattices drawn from `rng` in turn. An octave of a value per
/// texel is added as drawn; the others a row at a time, all of a run of them
/// in one pass over the tile (the same sums, in the same order).
class ValueNoise {
 public:
  explicit ValueNoise(int n) : n_(n) {}

  void add(Texels& tile, const std::vector<std::pair<int, float>>& octaves, FastRandom& rng) {
    // Every lattice in one block (on a huge page: one page fault, not hundreds).
    size_t values = 0;
    for (const auto& [cells, amplitude] : octaves)
      if (cells != n_) values += static_cast<size_t>(cells) * cells;
    lattices_.reserve(std::max(values, HugePageAllocator<float>::kHuge / sizeof(float)));
    pending_.reserve(octaves.size());  // (the lattices' places stay put)
    for (const auto& [cells, amplitude] : octaves) {
      if (cells != n_) {
        draw(cells, amplitude, rng);
        continue;
      }
      flush(tile);
      for (float& v : tile) v += amplitude * static_cast<float>(2 * rng.uniform() - 1);
    }
    flush(tile);
  }

 private:
  struct Octave {
    int cells;
    float amplitude;
    float* lattice;                      // cells × cells, in lattices_
    std::vector<int> left, right;        // per texel column (and row): the lattice's either side
    std::vector<float> weight;           // per column (and row): the smoothstep weight
    std::vector<float> top, bottom;      // the lattice rows either side, along x
  };

  void draw(int cells, float amplitude, FastRandom& rng) {
    Octave& o = pending_.emplace_back();
    o.cells = cells;
    o.amplitude = amplitude;
    const size_t first = lattices_.size(), size = static_cast<size_t>(cells) * cells;
    lattices_.resize(first + size);  // (within the reserved block: no reallocation)
    o.lattice = lattices_.data() + first;
    for (size_t i = 0; i < size; ++i) o.lattice[i] = static_cast<float>(2 * rng.uniform() - 1);
    const int per_cell = n_ / cells;
    o.left.resize(n_);
    o.right.resize(n_);
    o.weight.resize(n_);
    for (int x = 0; x < n_; ++x) {
      o.left[x] = x / per_cell;
      o.right[x] = (o.left[x] + 1) % cells;
      const float t = static_cast<float>(x % per_cell) / per_cell;
      o.weight[x] = t * t * (3 - 2 * t);
    }
    o.top.resize(n_);
    o.bottom.resize(n_);
  }

  /// Adds the octaves drawn since the last flush.
  void flush(Texels& tile) {
    if (pending_.empty()) return;
    for (int y = 0; y < n_; ++y) {
      float* out = tile.data() + static_cast<size_t>(y) * n_;
      for (Octave& o : pending_) {
        const int per_cell = n_ / o.cells;
        if (y % per_cell == 0) {  // the two lattice rows along x, once per cell row
          const float* row0 = o.lattice + static_cast<size_t>(o.left[y]) * o.cells;
          const float* row1 = o.lattice + static_cast<size_t>(o.right[y]) * o.cells;
          for (int x = 0; x < n_; ++x) {
            o.top[x] = row0[o.left[x]] + (row0[o.right[x]] - row0[o.left[x]]) * o.weight[x];
            o.bottom[x] = row1[o.left[x]] + (row1[o.right[x]] - row1[o.left[x]]) * o.weight[x];
          }
        }
      }
      // Octave by octave over the row (it stays in the cache).
      for (const Octave& o : pending_) {
        const float sy = o.weight[y], a = o.amplitude;
        const float *top = o.top.data(), *bottom = o.bottom.data();
        for (int x = 0; x < n_; ++x) out[x] += a * (top[x] + (bottom[x] - top[x]) * sy);
      }
    }
    pending_.clear();
    lattices_.clear();
  }

  int n_;
  std::vector<Octave> pending_;
  Texels lattices_;
};

/// Mean reflectance, limits and octaves (lattice cells a side of the 15.36 m
/// tile, amplitude) of each ground.
struct Recipe {
  float mean, lo, hi;
  std::vector<std::pair<int, float>> octaves;
};

Recipe recipe(Ground g) {
  switch (g) {
    case Ground::kGrass:  // dark and busy: blades, tufts, patches of a few metres
      return {0.14f,
              0.03f,
              0.40f,
              {{1024, 0.05f}, {512, 0.04f}, {256, 0.03f}, {64, 0.02f}, {16, 0.02f}, {4, 0.02f}}};
    case Ground::kSnow:  // bright and smooth: drifts
      return {
          0.85f, 0.60f, 0.94f, {{1024, 0.008f}, {256, 0.01f}, {32, 0.02f}, {8, 0.02f}, {2, 0.02f}}};
    case Ground::kConcrete:  // mid grey: fine grain and stains
      return {0.36f,
              0.15f,
              0.60f,
              {{1024, 0.035f}, {512, 0.02f}, {128, 0.015f}, {32, 0.03f}, {8, 0.02f}, {4, 0.03f}}};
  }
  return {};
}

}  // namespace

GroundTexture::GroundTexture(Ground kind, uint64_t seed) : kind_(kind) {
  const Recipe r = recipe(kind);
  FastRandom rng(hash64(seed, static_cast<uint64_t>(kind) + 0x67726f756e64ull));
  Texels tile(static_cast<size_t>(kSize) * kSize, r.mean);
  ValueNoise(kSize).add(tile, r.octaves, rng);
  for (float& v : tile) v = std::clamp(v, r.lo, r.hi);

  // Mip levels by 2 × 2 box filtering down to 1 × 1 (the mean), into the atlas
  // as 8-bit levels, each texel with its bilinear neighbours.
  lo_ = r.lo;
  step_ = (r.hi - r.lo) / 255;
  const auto level_of = [&](float v) {  // v within [lo, hi]: rounded half up
    return static_cast<uint32_t>(std::clamp((v - r.lo) / step_ + 0.5f, 0.0f, 255.0f));
  };
  atlas_.resize(static_cast<size_t>(kSize) * kStride);
  std::vector<uint32_t> top(kSize), bottom(kSize);  // a row's levels and the next's
  int n = kSize, row0 = 0;
  for (int32_t l = 0; l < kLevels; ++l) {
    const int column0 = l > 0 ? kSize : 0;
    for (int x = 0; x < n; ++x) bottom[x] = level_of(tile[x]);
    for (int y = 0; y < n; ++y) {
      std::swap(top, bottom);  // row y; then row y + 1 (wrapped), of this level
      const float* next = tile.data() + static_cast<size_t>((y + 1) % n) * n;
      for (int x = 0; x < n; ++x) bottom[x] = level_of(next[x]);
      uint32_t* to = atlas_.data() + static_cast<size_t>(row0 + y) * kStride + column0;
      // (The last texel's right neighbours wrap to the first: no division per texel.)
      for (int x = 0; x + 1 < n; ++x)
        to[x] = top[x] | top[x + 1] << 8 | bottom[x] << 16 | bottom[x + 1] << 24;
      to[n - 1] = top[n - 1] | top[0] << 8 | bottom[n - 1] << 16 | bottom[0] << 24;
    }
    if (l > 0) row0 += n;
    if (n == 1) {
      mean_ = lo_ + step_ * static_cast<float>(level_of(tile[0]));  // as stored
      break;
    }
    // The next level over the first m × m of the tile: each value is written
    // after the four it averages were read (y·m + x ≤ 2y·n + 2x).
    const int m = n / 2;
    for (int y = 0; y < m; ++y)
      for (int x = 0; x < m; ++x) {
        const size_t s = static_cast<size_t>(2 * y) * n + 2 * x;
        tile[static_cast<size_t>(y) * m + x] =
            0.25f * (tile[s] + tile[s + 1] + tile[s + n] + tile[s + n + 1]);
      }
    n = m;
  }
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void GroundTexture::fetch_row(
    const int32_t* __restrict index, const float* __restrict tx, const float* __restrict ty, int n,
    float* __restrict out) const {
  const uint32_t* cells = atlas_.data();
  for (int i = 0; i < n; ++i) out[i] = bilinear(cells[index[i]], tx[i], ty[i]);
}

std::shared_ptr<const GroundTexture> GroundTexture::shared(Ground kind, uint64_t seed) {
  static std::mutex mutex;
  static std::map<std::pair<int, uint64_t>, std::weak_ptr<const GroundTexture>> cache;
  const std::pair<int, uint64_t> key{static_cast<int>(kind), seed};
  std::lock_guard lock(mutex);
  if (auto it = cache.find(key); it != cache.end())
    if (auto texture = it->second.lock()) return texture;
  auto texture = std::make_shared<const GroundTexture>(kind, seed);
  cache[key] = texture;
  return texture;
}

}  // namespace sim_camera
