#include "core/estimation/batch_solve.h"

#include <ceres/solver.h>

namespace semroad {

Result<BatchSolveStats> SolveBatch(ceres::Problem* problem,
                                   int max_iterations,
                                   int threads,
                                   const std::string& what,
                                   BatchLinearSolver solver) {
  ceres::Solver::Options options;
  options.linear_solver_type = solver == BatchLinearSolver::kSparseSchur
                                   ? ceres::SPARSE_SCHUR
                                   : ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = max_iterations;
  options.num_threads = threads;
  ceres::Solver::Summary summary;
  ceres::Solve(options, problem, &summary);
  if (!summary.IsSolutionUsable()) return Error{what + " failed: " + summary.BriefReport()};
  BatchSolveStats stats;
  stats.iterations = static_cast<int>(summary.iterations.size());
  stats.initial_cost = summary.initial_cost;
  stats.final_cost = summary.final_cost;
  stats.solve_time_s = summary.total_time_in_seconds;
  stats.report = summary.BriefReport();
  return stats;
}

}  // namespace semroad
