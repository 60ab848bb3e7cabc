#pragma once
/// Small, fast, seeded random numbers for per-pixel noise and procedural
/// textures (std::normal_distribution is too slow for 10⁵–10⁶ draws a frame).

#include <cstdint>

namespace sim_camera {

/// SplitMix64 step: a well-mixed 64-bit value from a counter (used to seed and to hash).
inline uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// A 64-bit hash of two values (order matters).
inline uint64_t hash64(uint64_t a, uint64_t b) {
  uint64_t s = a * 0xd1342543de82ef95ull + b;
  return splitmix64(s);
}

/// xoshiro256++ (Blackman and Vigna): a fast generator with 256 bits of state,
/// seeded through SplitMix64.
class FastRandom {
 public:
  explicit FastRandom(uint64_t seed) {
    for (uint64_t& w : s_) w = splitmix64(seed);
  }
  uint64_t next() {
    const uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Two approximately standard normal values from one draw: each the sum of
  /// four independent 8-bit uniforms (Irwin–Hall, n = 4) scaled to unit
  /// variance. Exact mean and variance, steps of σ/148, tails ending at ±3.45σ
  /// (kurtosis −0.3): ample for sensor noise, at a fraction of the cost of
  /// std::normal_distribution.
  void normal_pair(float& a, float& b) {
    const uint64_t r = next();
    a = irwin_hall(static_cast<uint32_t>(r));
    b = irwin_hall(static_cast<uint32_t>(r >> 32));
  }

 private:
  static float irwin_hall(uint32_t w) {
    // Sum of the four bytes: pairwise in 16-bit lanes, then the two lanes.
    const uint32_t pairs = (w & 0x00ff00ffu) + ((w >> 8) & 0x00ff00ffu);
    const uint32_t sum = (pairs & 0xffffu) + (pairs >> 16);
    // Each byte is uniform on {0..255}: mean 127.5, variance (256² − 1)/12.
    constexpr float kMean = 4 * 127.5f;
    constexpr float kInvSigma = 1.0f / 147.8005f;  // 1 / sqrt(4 (256² − 1) / 12)
    return (static_cast<float>(sum) - kMean) * kInvSigma;
  }
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

}  // namespace sim_camera
