// Deterministic pseudo-random numbers (PCG32, O'Neill 2014). Everything seeded
// in hairbench goes through this, so a seed means the same numbers on every
// machine and standard library.
#pragma once

#include <cstdint>

namespace hb {

/// SplitMix64 finaliser: mixes a 64-bit key into a well-spread value.
inline constexpr uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

class Rng {
 public:
  explicit constexpr Rng(uint64_t seed, uint64_t stream = 0)
      : state_(0), inc_((mix64(stream) << 1) | 1u) {
    next_u32();
    state_ += mix64(seed);
    next_u32();
  }
  constexpr uint32_t next_u32() {
    uint64_t old = state_;
    state_ = old * 6364136223846793005ull + inc_;
    uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
    uint32_t rot = uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((-rot) & 31));
  }
  /// Uniform in [0, 1).
  constexpr float uniform() { return float(next_u32() >> 8) * (1.0f / 16777216.0f); }
  constexpr float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n), n > 0 (Lemire's multiply-shift, slight bias is irrelevant here).
  constexpr uint32_t below(uint32_t n) { return uint32_t((uint64_t(next_u32()) * n) >> 32); }

 private:
  uint64_t state_, inc_;
};

}  // namespace hb
