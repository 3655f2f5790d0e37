#pragma once

#include <Eigen/Core>
#include <vector>

namespace semroad {

/// Minimum-cost assignment of rows to columns (the Hungarian method, Kuhn-Munkres with
/// potentials, O(n^2 m)) for a rectangular cost matrix. Returns for each row its column, or -1
/// when the row is left unassigned: rows beyond the number of columns, and rows whose assigned
/// cost is at least `reject_cost` (the caller's gate: IoU or distance thresholds, Sec. II-D).
/// Debian ships no maintained C++ assignment solver, hence this one.
std::vector<int> SolveAssignment(const Eigen::MatrixXd& cost, double reject_cost);

}  // namespace semroad
