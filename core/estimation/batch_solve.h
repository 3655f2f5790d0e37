#pragma once

#include <ceres/problem.h>

#include <string>

#include "core/common/result.h"

namespace semroad {

/// What a batch solve reports (printed by the mapping CLI).
struct BatchSolveStats {
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0, solve_time_s = 0.0;
  std::string report;  // Ceres's brief report
};

/// Solves a batch problem with sparse normal Cholesky on `threads` threads; an error naming
/// `what` when Ceres gives no usable solution.
Result<BatchSolveStats> SolveBatch(ceres::Problem* problem,
                                   int max_iterations,
                                   int threads,
                                   const std::string& what);

}  // namespace semroad
