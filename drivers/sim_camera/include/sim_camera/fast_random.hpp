#pragma once
/// Small, fast, seeded random numbers for per-pixel noise and procedural
/// textures (std::normal_distribution is too slow for 10⁵–10⁶ draws a frame).
/// Our own implementations of the published algorithms.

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

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

/// Sixteen independent xoshiro128++ generators (Blackman and Vigna) side by
/// side, seeded through SplitMix64: standard normal values sixteen at a time,
/// in the compiler's portable vector types (one AVX-512 register a state word
/// where the caller is compiled for it, two AVX2 or four SSE2 ones otherwise:
/// the same numbers; the widths side by side keep the state updates' chains of
/// dependent operations from serialising the draws).
class FastRandom16 {
 public:
  static constexpr int kLanes = 16;
  explicit FastRandom16(uint64_t seed) {
    for (int lane = 0; lane < kLanes; ++lane) {
      const uint64_t a = splitmix64(seed), b = splitmix64(seed);
      s0_[lane] = static_cast<uint32_t>(a);
      s1_[lane] = static_cast<uint32_t>(a >> 32);
      s2_[lane] = static_cast<uint32_t>(b);
      s3_[lane] = static_cast<uint32_t>(b >> 32) | 1u;  // never all zero
    }
  }
  /// n (a multiple of kLanes) approximately standard normal values: each the
  /// sum of the four bytes of one 32-bit draw (Irwin–Hall, n = 4), scaled to
  /// unit variance. Exact mean and variance, steps of σ/148, tails ending at
  /// ±3.45σ (kurtosis −0.3): ample for sensor noise.
  void normals(float* out, int n) {
    for (int i = 0; i < n; i += kLanes) {
      // (Rotations written out: a helper returning a 64-byte vector would
      // change the ABI with the target.)
      const U16 x = s0_ + s3_;
      const U16 r = ((x << 7) | (x >> 25)) + s0_;
      const U16 t = s1_ << 9;
      s2_ ^= s0_;
      s3_ ^= s1_;
      s1_ ^= s2_;
      s0_ ^= s3_;
      s2_ ^= t;
      s3_ = (s3_ << 11) | (s3_ >> 21);
      // Sum of the four bytes: pairwise in 16-bit halves, then the two halves.
      const U16 pairs = (r & 0x00ff00ffu) + ((r >> 8) & 0x00ff00ffu);
      const U16 sum = (pairs & 0xffffu) + (pairs >> 16);
      // Each byte is uniform on {0..255}: mean 127.5, variance (256² − 1)/12.
      const F16 z = (__builtin_convertvector(reinterpret_cast<const I16&>(sum), F16) - 4 * 127.5f) *
                   (1.0f / 147.8005f);
      __builtin_memcpy(out + i, &z, sizeof z);
    }
  }

 private:
  typedef uint32_t U16 __attribute__((vector_size(64)));
  typedef int32_t I16 __attribute__((vector_size(64)));
  typedef float F16 __attribute__((vector_size(64)));
  U16 s0_, s1_, s2_, s3_;
};

}  // namespace sim_camera
