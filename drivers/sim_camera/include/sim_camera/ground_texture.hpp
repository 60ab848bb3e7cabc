#pragma once
/// Procedural ground around the pad: grass, snow or concrete, as a reflectance
/// map on the ground plane. Seeded; built once as a periodic mip-mapped tile of
/// 1024 × 1024 texels of 1.5 cm (15.36 m, from fine grain to patches of metres),
/// then sampled with the pixel's footprint so that distant ground averages
/// instead of aliasing. Texels are stored as 8-bit levels between the ground's
/// darkest and brightest reflectance (steps of under 0.0015 for grass, a tenth
/// of the sensor's noise), each with its bilinear neighbours: one 32-bit load a
/// lookup.

#include <sim_camera/huge_pages.hpp>

#include <bit>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sim_camera {

enum class Ground { kGrass, kSnow, kConcrete };

/// "grass", "snow", "concrete".
std::optional<Ground> parse_ground(std::string_view name);
std::string_view ground_name(Ground ground);

class GroundTexture {
 public:
  GroundTexture(Ground kind, uint64_t seed);
  /// The texture of (kind, seed), built once and shared while in use. Thread-safe.
  static std::shared_ptr<const GroundTexture> shared(Ground kind, uint64_t seed);

  /// Diffuse reflectance [0..1] at ground point (x, y) [m, pad frame], averaged
  /// over a footprint about `footprint` metres wide: bilinear in the mip level
  /// whose texels are as wide as the footprint. Between two levels the level is
  /// chosen by comparing the fraction with `dither` ∈ [0, 1) (an ordered dither
  /// over pixels gives trilinear filtering on average at the cost of one
  /// bilinear lookup).
  float reflectance(float x, float y, float footprint, float dither) const {
    const Lookup l = lookup(x, y, footprint, dither);
    return fetch(l.index, l.tx, l.ty);
  }

  /// reflectance() in two steps, the first branch-free (it vectorises over a
  /// row of pixels): where in the texture atlas the bilinear cell of a point
  /// is, then the lookup.
  struct Lookup {
    int32_t index;  // of the cell's first texel in the atlas
    float tx, ty;   // bilinear weights [0, 1)
  };
  static Lookup lookup(float x, float y, float footprint, float dither) {
    // Level of detail: log2(footprint / texel) plus the dither, floored.
    const float lod = approx_log2(footprint * (1.0f / kTexel)) + dither;
    int32_t level = static_cast<int32_t>(lod);
    level = level < 0 ? 0 : (level > kLevels - 1 ? kLevels - 1 : level);
    // 2^−level from the float's exponent: the level's texels per metre, its
    // size, and where in the atlas it starts: level 0 at the left, the others
    // one under the other beside it (row Σ_{0<k<level} size_k).
    const float p = std::bit_cast<float>(static_cast<uint32_t>(127 - level) << 23);
    const float scale = p * (1.0f / kTexel);
    const int32_t size = static_cast<int32_t>(p * kSize);
    const int32_t row0 = level > 0 ? static_cast<int32_t>(kSize - 2.0f * kSize * p) : 0;
    const int32_t column0 = level > 0 ? kSize : 0;
    const float fx = x * scale - 0.5f, fy = y * scale - 0.5f;
    int32_t x0 = static_cast<int32_t>(fx), y0 = static_cast<int32_t>(fy);
    x0 -= fx < static_cast<float>(x0);  // floor
    y0 -= fy < static_cast<float>(y0);
    const float tx = fx - static_cast<float>(x0), ty = fy - static_cast<float>(y0);
    x0 &= size - 1;  // the tile repeats
    y0 &= size - 1;
    return {(row0 + y0) * kStride + column0 + x0, tx, ty};
  }
  float fetch(int32_t index, float tx, float ty) const {
    return bilinear(atlas_[static_cast<size_t>(index)], tx, ty);
  }
  /// fetch() for n lookups at once (vectorised: gathers where the CPU has them).
  void fetch_row(const int32_t* index, const float* tx, const float* ty, int n, float* out) const;

  /// Mean reflectance of the whole texture.
  double mean() const { return mean_; }
  Ground kind() const { return kind_; }
  /// Texel size at full resolution [m], texels a side, mip levels (1024² down to
  /// 1², the mean).
  static constexpr float kTexel = 0.015f;
  static constexpr int kSize = 1024;
  static constexpr int32_t kLevels = 11;

 private:
  /// All mip levels in one array of kSize rows of kStride: level 0 in columns
  /// 0..kSize − 1, level l > 0 (size n = 1024 / 2^l) in rows Σ_{0<k<l} size_k
  /// onwards, columns kSize..kSize + n − 1. Each entry holds the 8-bit levels of the texel (byte 0), of its
  /// right neighbour (1), of the one below (2) and of the one diagonally below right (3),
  /// wrapped around the tile: the bilinear cell whose first texel it is.
  static constexpr int32_t kStride = kSize + kSize / 2;
  float bilinear(uint32_t cell, float tx, float ty) const {
    const float a = static_cast<float>(cell & 0xffu), b = static_cast<float>((cell >> 8) & 0xffu),
                c = static_cast<float>((cell >> 16) & 0xffu), d = static_cast<float>(cell >> 24);
    const float top = a + (b - a) * tx, bottom = c + (d - c) * tx;
    return lo_ + step_ * (top + (bottom - top) * ty);
  }
  /// log2 for the level of detail: exponent plus linear mantissa (error < 0.09).
  static float approx_log2(float x) {
    const uint32_t bits = std::bit_cast<uint32_t>(x);
    const float exponent = static_cast<float>(static_cast<int32_t>(bits >> 23) - 127);
    const float mantissa = std::bit_cast<float>((bits & 0x007fffffu) | 0x3f800000u);  // [1, 2)
    return exponent + (mantissa - 1.0f);
  }

  Ground kind_;
  std::vector<uint32_t, HugePageAllocator<uint32_t>> atlas_;
  float lo_ = 0, step_ = 1;  // reflectance of level 0 and per level
  double mean_ = 0;
};

}  // namespace sim_camera
