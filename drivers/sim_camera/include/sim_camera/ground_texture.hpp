#pragma once
/// Procedural ground around the pad: grass, snow or concrete, as a reflectance
/// map on the ground plane. Seeded; built once as a periodic mip-mapped tile of
/// 1024 × 1024 texels of 1.5 cm (15.36 m, from fine grain to patches of metres),
/// then sampled with the pixel's footprint so that distant ground averages
/// instead of aliasing.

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
    const Coordinates c = coordinates(x, y, footprint, dither);
    return fetch(c.level, c.x0, c.y0, c.tx, c.ty);
  }

  /// reflectance() in two steps, the first branch-free (it vectorises over a
  /// row of pixels): the level and the bilinear cell of a point, then the lookup.
  struct Coordinates {
    int32_t level, x0, y0;  // x0, y0 not yet wrapped into the level
    float tx, ty;           // bilinear weights [0, 1)
  };
  static Coordinates coordinates(float x, float y, float footprint, float dither) {
    // Level of detail: log2(footprint / texel) plus the dither, floored, in [0, kLevels].
    const float lod = approx_log2(footprint * (1.0f / kTexel)) + dither;
    int32_t level = static_cast<int32_t>(lod);
    level = level < 0 ? 0 : (level > kLevels ? kLevels : level);
    // Texels per metre at that level: 2^−level / kTexel, by the float's exponent.
    const float scale =
        std::bit_cast<float>(static_cast<uint32_t>(127 - level) << 23) * (1.0f / kTexel);
    const float fx = x * scale - 0.5f, fy = y * scale - 0.5f;
    int32_t x0 = static_cast<int32_t>(fx), y0 = static_cast<int32_t>(fy);
    x0 -= fx < static_cast<float>(x0);  // floor
    y0 -= fy < static_cast<float>(y0);
    return {level, x0, y0, fx - static_cast<float>(x0), fy - static_cast<float>(y0)};
  }
  float fetch(int32_t level, int32_t x0, int32_t y0, float tx, float ty) const {
    if (level >= kLevels) return mean_f_;
    const Level& l = levels_[level];
    const uint32_t m = l.mask, shift = l.shift;
    const uint32_t xa = static_cast<uint32_t>(x0) & m, xb = static_cast<uint32_t>(x0 + 1) & m;
    const uint32_t ya = (static_cast<uint32_t>(y0) & m) << shift,
                   yb = (static_cast<uint32_t>(y0 + 1) & m) << shift;
    const float* t = l.texels.data();
    const float a = t[ya + xa], b = t[ya + xb], c = t[yb + xa], d = t[yb + xb];
    const float top = a + (b - a) * tx, bottom = c + (d - c) * tx;
    return top + (bottom - top) * ty;
  }

  /// Mean reflectance of the whole texture.
  double mean() const { return mean_; }
  Ground kind() const { return kind_; }
  /// Texel size at full resolution [m], texels a side, mip levels (1024² down to
  /// 4²; beyond them the mean).
  static constexpr float kTexel = 0.015f;
  static constexpr int kSize = 1024;
  static constexpr int32_t kLevels = 9;

 private:
  struct Level {
    std::vector<float> texels;  // reflectance, row-major
    uint32_t mask = 0;          // size − 1 (sizes are powers of two)
    uint32_t shift = 0;         // log2(size)
  };
  /// log2 for the level of detail: exponent plus linear mantissa (error < 0.09).
  static float approx_log2(float x) {
    const uint32_t bits = std::bit_cast<uint32_t>(x);
    const float exponent = static_cast<float>(static_cast<int32_t>(bits >> 23) - 127);
    const float mantissa = std::bit_cast<float>((bits & 0x007fffffu) | 0x3f800000u);  // [1, 2)
    return exponent + (mantissa - 1.0f);
  }

  Ground kind_;
  std::vector<Level> levels_;
  float mean_f_ = 0;
  double mean_ = 0;
};

}  // namespace sim_camera
