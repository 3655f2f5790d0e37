#include "core/geometry/hungarian.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "core/geometry/random.h"

namespace semroad {
namespace {

// The best assignment by trying every permutation (small problems only).
double BruteForceCost(const Eigen::MatrixXd& cost) {
  std::vector<int> columns(cost.cols());
  std::iota(columns.begin(), columns.end(), 0);
  double best = 1e18;
  do {
    double total = 0.0;
    for (int r = 0; r < std::min<int>(cost.rows(), cost.cols()); ++r) total += cost(r, columns[r]);
    best = std::min(best, total);
  } while (std::next_permutation(columns.begin(), columns.end()));
  return best;
}

TEST(HungarianTest, MatchesBruteForceOnRandomProblems) {
  Random random(3);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = random.UniformInt(1, 6), m = random.UniformInt(n, 7);
    Eigen::MatrixXd cost(n, m);
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < m; ++c) cost(r, c) = random.Uniform(0.0, 10.0);
    }
    const std::vector<int> assignment = SolveAssignment(cost, 1e9);
    double total = 0.0;
    std::vector<bool> taken(m, false);
    for (int r = 0; r < n; ++r) {
      ASSERT_GE(assignment[r], 0);
      EXPECT_FALSE(taken[assignment[r]]) << "column assigned twice";
      taken[assignment[r]] = true;
      total += cost(r, assignment[r]);
    }
    EXPECT_NEAR(total, BruteForceCost(cost), 1e-9);  // exact optimum
  }
}

TEST(HungarianTest, MoreRowsThanColumnsAndGatedCosts) {
  Eigen::MatrixXd cost(3, 2);
  cost << 1, 9,  //
      9, 1,      //
      0.5, 0.5;
  // Two of three rows get a column: 0 -> 0 and 2 -> 1 cost 1.5, less than 0 -> 0 and 1 -> 1 (2).
  const std::vector<int> a = SolveAssignment(cost, 100.0);
  EXPECT_EQ(a, (std::vector<int>{0, -1, 1}));
  // A gate below the costs rejects every pair.
  const std::vector<int> gated = SolveAssignment(cost, 0.4);
  EXPECT_EQ(gated, (std::vector<int>{-1, -1, -1}));
  EXPECT_TRUE(SolveAssignment(Eigen::MatrixXd(0, 3), 1.0).empty());
}

}  // namespace
}  // namespace semroad
