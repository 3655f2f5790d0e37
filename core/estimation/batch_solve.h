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

enum class BatchLinearSolver {
  kSparseCholesky,  // the whole normal equations
  // Points and curve parameters eliminated first (Ceres picks the independent set in the
  // problem's order, so the result does not depend on memory addresses), then the reduced system
  // over poses, planes and control points: for bundle adjustment. (Conjugate gradients on it
  // halve the time but stop short: lanes 97 -> 91 % within 0.2 m on the mapping test.)
  kSparseSchur,
};

/// Solves a batch problem on `threads` threads; an error naming `what` when Ceres gives no
/// usable solution.
Result<BatchSolveStats> SolveBatch(ceres::Problem* problem,
                                   int max_iterations,
                                   int threads,
                                   const std::string& what,
                                   BatchLinearSolver solver = BatchLinearSolver::kSparseCholesky);

}  // namespace semroad
