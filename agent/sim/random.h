/// @file
/// Deterministic random numbers for the simulator. The standard library's distributions are not
/// specified bit-for-bit across implementations, so the simulator draws from its own generator
/// (xoshiro256** seeded by splitmix64) and its own normal deviate (Box–Muller): the same seed gives
/// the same flight, images and dataset bytes on every platform.
#pragma once

#include <cstdint>

namespace vireo::sim {

/// splitmix64 step: a good 64-bit mix, used to seed and to derive independent stream seeds.
std::uint64_t mix64(std::uint64_t x);

/// A seed for an independent stream (`stream` names the consumer: wind, gps, camera 3, ...).
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream);

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0);
  std::uint64_t next_u64();
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal deviate.
  double normal();

 private:
  std::uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0;
};

/// A first-order Gauss–Markov process x' = -x/tau + w, sampled exactly at any step:
/// stationary standard deviation `sigma`, correlation time `tau_s`.
/// tau_s = 0 gives white noise of deviation sigma at each sample.
class GaussMarkov {
 public:
  GaussMarkov() = default;
  GaussMarkov(double sigma, double tau_s, std::uint64_t seed);
  /// Advance by dt_s (>= 0) and return the new value.
  double step(double dt_s);
  double value() const { return x_; }

 private:
  double sigma_ = 0;
  double tau_s_ = 0;
  Rng rng_;
  double x_ = 0;
};

}  // namespace vireo::sim
