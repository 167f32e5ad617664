/// @file
/// The random sampler of the stereo RANSAC loops (plane fit, rigid fit): xorshift64*, small,
/// deterministic and the same on every platform, so a replay gives the same estimates.
#pragma once

#include <cstdint>

namespace vireo::stereo {

struct RansacRng {
  std::uint64_t s;
  explicit RansacRng(std::uint64_t seed) : s(seed * 0x9E3779B97F4A7C15ull + 1) {}
  std::uint64_t next() {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return s * 0x2545F4914F6CDD1Dull;
  }
  /// Uniform-enough in [0, n) for sampling a few indices out of a few hundred.
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
};

}  // namespace vireo::stereo
