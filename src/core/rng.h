// Named, seeded random streams. The same (seed, name) gives the same sequence on every platform:
// the generator (xoshiro256**) and every distribution here are written out, not taken from <random>.
#pragma once

#include <cstdint>
#include <string_view>

namespace dmiasim {

class Rng {
 public:
  /// A stream for `name` ("obstacles", "planner.dmia", ...) derived from the scenario seed.
  Rng(std::uint64_t seed, std::string_view name);
  explicit Rng(std::uint64_t raw_seed);

  std::uint64_t next_u64();
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform integer in [lo, hi] (inclusive), unbiased.
  int uniform_int(int lo, int hi);
  /// True with probability p.
  bool bernoulli(double p) { return uniform() < p; }

 private:
  std::uint64_t s_[4];
};

/// 64-bit FNV-1a of a string, for deriving stream seeds.
std::uint64_t fnv1a64(std::string_view s);

}  // namespace dmiasim
