#pragma once

#include <cstdint>
#include <random>

namespace semroad {

/// The one source of randomness. Every stochastic component takes a Random& (or a seed) from its
/// caller; there is no global generator and no time-based seed. Draws are computed from the raw
/// 64-bit engine output (not std:: distributions, whose algorithms differ between standard
/// libraries), so a seed gives the same numbers everywhere.
class Random {
 public:
  explicit Random(uint64_t seed) : seed_(seed), engine_(seed) {}

  uint64_t seed() const { return seed_; }

  /// Uniform in [0, 1).
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Uniform integer in [lo, hi] (inclusive).
  int UniformInt(int lo, int hi);
  /// True with probability p.
  bool Bernoulli(double p) { return Uniform() < p; }
  /// Zero-mean Gaussian with standard deviation sigma (Box-Muller).
  double Gaussian(double sigma);

  /// An independent generator for a named sub-component, derived from this one's seed and the
  /// stream number, so adding draws in one component never shifts the draws of another.
  Random Fork(uint64_t stream) const;

 private:
  uint64_t seed_;
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// Mixes two 64-bit values into a well-distributed seed (splitmix64 finalizer).
uint64_t MixSeed(uint64_t a, uint64_t b);

}  // namespace semroad
