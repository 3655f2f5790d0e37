#include "core/geometry/random.h"

#include <cmath>
#include <limits>

#include "core/common/check.h"

namespace semroad {

int Random::UniformInt(int lo, int hi) {
  SEMROAD_CHECK(lo <= hi) << lo << " > " << hi;
  const uint64_t span = static_cast<uint64_t>(static_cast<int64_t>(hi) - lo) + 1;
  // Rejection sampling removes the modulo bias.
  const uint64_t limit =
      std::numeric_limits<uint64_t>::max() - std::numeric_limits<uint64_t>::max() % span;
  uint64_t r = engine_();
  while (r >= limit) r = engine_();
  return static_cast<int>(lo + static_cast<int64_t>(r % span));
}

double Random::Gaussian(double sigma) {
  if (has_spare_) {
    has_spare_ = false;
    return sigma * spare_;
  }
  double u1 = Uniform();
  while (u1 <= 0.0) u1 = Uniform();
  const double u2 = Uniform();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  spare_ = radius * std::sin(2.0 * M_PI * u2);
  has_spare_ = true;
  return sigma * radius * std::cos(2.0 * M_PI * u2);
}

Random Random::Fork(uint64_t stream) const { return Random(MixSeed(seed_, stream)); }

uint64_t MixSeed(uint64_t a, uint64_t b) {
  uint64_t z = a + 0x9e3779b97f4a7c15ULL * (b + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace semroad
