#include "core/geometry/hungarian.h"

#include <limits>

#include "core/common/check.h"

namespace semroad {

std::vector<int> SolveAssignment(const Eigen::MatrixXd& cost, double reject_cost) {
  SEMROAD_CHECK(cost.allFinite()) << "assignment costs must be finite";
  const bool transposed = cost.rows() > cost.cols();
  // The method below wants rows <= columns; solve the transpose otherwise.
  const Eigen::MatrixXd a = transposed ? Eigen::MatrixXd(cost.transpose()) : cost;
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(a.cols());
  std::vector<int> row_of_column(m + 1, 0);  // 1-based rows; 0: free
  if (n > 0) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
    std::vector<int> way(m + 1, 0);
    for (int i = 1; i <= n; ++i) {
      // Grows an alternating path from row i to a free column along reduced costs.
      row_of_column[0] = i;
      int j0 = 0;
      std::vector<double> min_to(m + 1, kInf);
      std::vector<bool> used(m + 1, false);
      do {
        used[j0] = true;
        const int i0 = row_of_column[j0];
        double delta = kInf;
        int j1 = 0;
        for (int j = 1; j <= m; ++j) {
          if (used[j]) continue;
          const double reduced = a(i0 - 1, j - 1) - u[i0] - v[j];
          if (reduced < min_to[j]) {
            min_to[j] = reduced;
            way[j] = j0;
          }
          if (min_to[j] < delta) {
            delta = min_to[j];
            j1 = j;
          }
        }
        for (int j = 0; j <= m; ++j) {
          if (used[j]) {
            u[row_of_column[j]] += delta;
            v[j] -= delta;
          } else {
            min_to[j] -= delta;
          }
        }
        j0 = j1;
      } while (row_of_column[j0] != 0);
      do {  // flip the path
        const int j1 = way[j0];
        row_of_column[j0] = row_of_column[j1];
        j0 = j1;
      } while (j0 != 0);
    }
  }
  std::vector<int> column_of_row(cost.rows(), -1);
  for (int j = 1; j <= m; ++j) {
    if (row_of_column[j] == 0) continue;
    const int r = row_of_column[j] - 1, c = j - 1;
    const int row = transposed ? c : r, column = transposed ? r : c;
    if (cost(row, column) < reject_cost) column_of_row[row] = column;
  }
  return column_of_row;
}

}  // namespace semroad
