#pragma once

#include <vector>

namespace semroad::sensors {

/// Overlapping Allan deviation of a rate signal sampled every dt_s (IEEE Std 952), at cluster
/// times tau = m * dt_s for each m in cluster_sizes (m < n / 2). White noise of density sigma_c
/// gives sigma_c / sqrt(tau); a random walk of density sigma_b gives sigma_b * sqrt(tau / 3).
std::vector<double> AllanDeviation(const std::vector<double>& samples,
                                   double dt_s,
                                   const std::vector<int>& cluster_sizes);

}  // namespace semroad::sensors
