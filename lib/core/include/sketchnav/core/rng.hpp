#pragma once
/// @file
/// A seeded, portable random number generator: PCG32 (O'Neill 2014) seeded through SplitMix64,
/// with its own distributions, so the same seed gives the same numbers with every standard library
/// (std::*_distribution differ between implementations). Each component draws from its own stream:
/// `Rng(seed, stream)`.

#include <cstdint>

namespace sketchnav::core {

/// SplitMix64 step: a good 64-bit mixer for deriving seeds.
uint64_t SplitMix64(uint64_t& state);

class Rng {
 public:
  /// `seed` selects the sequence; `stream` selects one of 2^63 independent streams for that seed.
  explicit Rng(uint64_t seed, uint64_t stream = 0);

  /// Next 32 uniformly distributed bits.
  uint32_t NextU32();
  /// Next 64 uniformly distributed bits.
  uint64_t NextU64();
  /// Uniform in [0, 1), 53 bits of resolution.
  double Uniform();
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi);
  /// Uniform integer in [lo, hi] (inclusive), without modulo bias. Precondition: lo <= hi.
  int64_t UniformInt(int64_t lo, int64_t hi);
  /// Normal with mean and standard deviation (Marsaglia polar method, deterministic).
  double Normal(double mean = 0.0, double stddev = 1.0);
  /// True with probability p.
  bool Bernoulli(double p);

 private:
  uint64_t state_ = 0;
  uint64_t inc_ = 1;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace sketchnav::core
