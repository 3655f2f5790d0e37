#include "sensors/allan_deviation.h"

#include <cmath>

#include "core/common/check.h"

namespace semroad::sensors {

std::vector<double> AllanDeviation(const std::vector<double>& samples,
                                   double dt_s,
                                   const std::vector<int>& cluster_sizes) {
  const size_t n = samples.size();
  // theta[k] = dt * sum of the first k samples (the integrated signal).
  std::vector<double> theta(n + 1, 0.0);
  for (size_t k = 0; k < n; ++k) theta[k + 1] = theta[k] + samples[k] * dt_s;
  std::vector<double> out;
  for (int m : cluster_sizes) {
    SEMROAD_CHECK(m > 0 && 2 * static_cast<size_t>(m) < n)
        << "cluster size " << m << " for " << n << " samples";
    const double tau = m * dt_s;
    double sum = 0.0;
    const size_t terms = n + 1 - 2 * static_cast<size_t>(m);
    for (size_t k = 0; k < terms; ++k) {
      const double d = theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k];
      sum += d * d;
    }
    out.push_back(std::sqrt(sum / (2.0 * tau * tau * terms)));
  }
  return out;
}

}  // namespace semroad::sensors
