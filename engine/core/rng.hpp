#pragma once
// A small, portable random stream: SplitMix64 seeding a xoshiro256** generator. Written out here
// (rather than std::uniform_real_distribution) because the standard distributions are not
// specified bit for bit, and the same seed must give the same scene on every build.
#include <cstdint>

namespace vibrochute {

class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  std::uint64_t next();
  double uniform();                      // [0, 1)
  double uniform(double lo, double hi);  // [lo, hi)

 private:
  std::uint64_t s_[4];
};

// Derives an independent stream seed from a base seed and a purpose label.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream);

}  // namespace vibrochute
