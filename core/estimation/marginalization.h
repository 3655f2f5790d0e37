#pragma once

// Marginalization for a sliding window (as VINS-Mono and basalt do it): the factors that touch
// the states leaving the window are linearized at the current estimate, the leaving states are
// eliminated from their normal equations by the Schur complement, and what remains is a linear
// prior on the states that stay,
//   r(x) = r0 + J (x [-] x0),
// with x0 the estimate at marginalization and [-] each block's manifold Minus. Later updates
// keep its Jacobian fixed (first-estimates Jacobians), as both systems do.

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>

#include <Eigen/Core>
#include <map>
#include <memory>
#include <set>
#include <vector>

namespace semroad {

/// One factor of the window: a cost function with its loss (either may be shared with the
/// window's problem; neither is owned here) and its parameter blocks.
struct LinearizedFactorInput {
  const ceres::CostFunction* cost = nullptr;
  const ceres::LossFunction* loss = nullptr;  // null: squared loss
  std::vector<double*> blocks;
};

/// The prior that marginalization leaves on the kept blocks. Its parameter blocks, in order,
/// are blocks(); the caller adds it to the next problems with those.
class MarginalizationPrior : public ceres::CostFunction {
 public:
  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override;
  const std::vector<double*>& blocks() const { return blocks_; }
  bool empty() const { return blocks_.empty(); }

 private:
  friend std::unique_ptr<MarginalizationPrior> Marginalize(
      const std::vector<LinearizedFactorInput>&,
      const std::set<double*>&,
      const std::map<const double*, const ceres::Manifold*>&,
      const std::map<const double*, int>&);
  std::vector<double*> blocks_;
  std::vector<const ceres::Manifold*> manifolds_;  // null: Euclidean
  std::vector<std::vector<double>> x0_;            // each block's value at marginalization
  std::vector<int> tangent_offset_;
  Eigen::MatrixXd J_;  // rows: residuals; columns: the kept blocks' tangent spaces
  Eigen::VectorXd r0_;
};

/// Linearizes `factors` at the blocks' current values and eliminates `leaving` (a subset of
/// their blocks). `manifolds` gives a block's manifold (absent: Euclidean); `sizes` every
/// block's ambient size. Robust losses weigh a factor as Ceres's first-order correction would
/// (residual and Jacobian scaled by sqrt(rho')). Returns an empty prior when no block stays.
std::unique_ptr<MarginalizationPrior> Marginalize(
    const std::vector<LinearizedFactorInput>& factors,
    const std::set<double*>& leaving,
    const std::map<const double*, const ceres::Manifold*>& manifolds,
    const std::map<const double*, int>& sizes);

}  // namespace semroad
