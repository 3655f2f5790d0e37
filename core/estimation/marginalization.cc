#include "core/estimation/marginalization.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace semroad {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Eigenvalues below this (relative to the largest) are directions the factors do not see.
constexpr double kRelativeEigenvalueFloor = 1e-10;

}  // namespace

bool MarginalizationPrior::Evaluate(double const* const* parameters,
                                    double* residuals,
                                    double** jacobians) const {
  const int n = static_cast<int>(J_.cols());
  Eigen::VectorXd dx(n);
  for (size_t i = 0; i < blocks_.size(); ++i) {
    const int tangent = i + 1 < blocks_.size() ? tangent_offset_[i + 1] - tangent_offset_[i]
                                               : n - tangent_offset_[i];
    if (manifolds_[i] != nullptr) {
      if (!manifolds_[i]->Minus(parameters[i], x0_[i].data(), dx.data() + tangent_offset_[i]))
        return false;
    } else {
      for (int k = 0; k < tangent; ++k) dx[tangent_offset_[i] + k] = parameters[i][k] - x0_[i][k];
    }
  }
  Eigen::Map<Eigen::VectorXd>(residuals, J_.rows()) = r0_ + J_ * dx;
  if (jacobians == nullptr) return true;
  for (size_t i = 0; i < blocks_.size(); ++i) {
    if (jacobians[i] == nullptr) continue;
    const int ambient = static_cast<int>(x0_[i].size());
    const int tangent = i + 1 < blocks_.size() ? tangent_offset_[i + 1] - tangent_offset_[i]
                                               : n - tangent_offset_[i];
    Eigen::Map<RowMajor> out(jacobians[i], J_.rows(), ambient);
    const Eigen::MatrixXd J_block = J_.middleCols(tangent_offset_[i], tangent);
    if (manifolds_[i] != nullptr) {
      RowMajor minus_jacobian(tangent, ambient);
      if (!manifolds_[i]->MinusJacobian(parameters[i], minus_jacobian.data())) return false;
      out = J_block * minus_jacobian;
    } else {
      out = J_block;
    }
  }
  return true;
}

std::unique_ptr<MarginalizationPrior> Marginalize(
    const std::vector<LinearizedFactorInput>& factors,
    const std::set<double*>& leaving,
    const std::map<const double*, const ceres::Manifold*>& manifolds,
    const std::map<const double*, int>& sizes) {
  // The blocks, leaving ones first, each with its place in the tangent vector.
  std::vector<double*> order;
  std::map<const double*, int> offset;
  int m = 0, n = 0;
  const auto tangent_size = [&](const double* block) {
    const auto it = manifolds.find(block);
    return it != manifolds.end() ? it->second->TangentSize() : sizes.at(block);
  };
  for (int pass = 0; pass < 2; ++pass) {
    for (const LinearizedFactorInput& f : factors) {
      for (double* block : f.blocks) {
        if ((leaving.count(block) > 0) != (pass == 0) || offset.count(block) > 0) continue;
        offset[block] = n;
        order.push_back(block);
        n += tangent_size(block);
      }
    }
    if (pass == 0) m = n;
  }
  auto prior = std::unique_ptr<MarginalizationPrior>(new MarginalizationPrior);
  if (n == m) return prior;

  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  for (const LinearizedFactorInput& f : factors) {
    const int rows = f.cost->num_residuals();
    const std::vector<int32_t>& block_sizes = f.cost->parameter_block_sizes();
    SEMROAD_CHECK(block_sizes.size() == f.blocks.size()) << "factor blocks do not match its cost";
    std::vector<RowMajor> ambient(f.blocks.size());
    std::vector<double*> jacobian_ptrs(f.blocks.size());
    for (size_t i = 0; i < f.blocks.size(); ++i) {
      ambient[i].resize(rows, block_sizes[i]);
      jacobian_ptrs[i] = ambient[i].data();
    }
    Eigen::VectorXd r(rows);
    std::vector<const double*> values(f.blocks.begin(), f.blocks.end());
    if (!f.cost->Evaluate(values.data(), r.data(), jacobian_ptrs.data())) continue;
    double scale = 1.0;
    if (f.loss != nullptr) {
      double rho[3];
      f.loss->Evaluate(r.squaredNorm(), rho);
      scale = std::sqrt(std::max(rho[1], 0.0));
    }
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows, n);
    for (size_t i = 0; i < f.blocks.size(); ++i) {
      const auto it = manifolds.find(f.blocks[i]);
      const int tangent = tangent_size(f.blocks[i]);
      if (it != manifolds.end()) {
        RowMajor plus_jacobian(block_sizes[i], tangent);
        it->second->PlusJacobian(f.blocks[i], plus_jacobian.data());
        J.middleCols(offset[f.blocks[i]], tangent) += ambient[i] * plus_jacobian;
      } else {
        J.middleCols(offset[f.blocks[i]], tangent) += ambient[i];
      }
    }
    J *= scale;
    r *= scale;
    H.noalias() += J.transpose() * J;
    b.noalias() += J.transpose() * r;
  }

  // Schur complement of the leaving blocks; their normal matrix inverted on its range.
  Eigen::MatrixXd H_rr = H.bottomRightCorner(n - m, n - m);
  Eigen::VectorXd b_r = b.tail(n - m);
  if (m > 0) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(
        0.5 * (H.topLeftCorner(m, m) + H.topLeftCorner(m, m).transpose()));
    const double floor = kRelativeEigenvalueFloor * std::max(es.eigenvalues().maxCoeff(), 1e-300);
    const Eigen::VectorXd inverse =
        es.eigenvalues().unaryExpr([&](double s) { return s > floor ? 1.0 / s : 0.0; });
    const Eigen::MatrixXd H_mm_inv =
        es.eigenvectors() * inverse.asDiagonal() * es.eigenvectors().transpose();
    const Eigen::MatrixXd H_rm = H.bottomLeftCorner(n - m, m);
    H_rr -= H_rm * H_mm_inv * H_rm.transpose();
    b_r -= H_rm * H_mm_inv * b.head(m);
  }
  // H* = J^T J and b* = J^T r0 with J = sqrt(S) V^T, r0 = sqrt(S)^-1 V^T b*.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (H_rr + H_rr.transpose()));
  const double floor = kRelativeEigenvalueFloor * std::max(es.eigenvalues().maxCoeff(), 1e-300);
  const Eigen::VectorXd s =
      es.eigenvalues().unaryExpr([&](double v) { return v > floor ? v : 0.0; });
  const Eigen::VectorXd sqrt_s = s.cwiseSqrt();
  const Eigen::VectorXd inv_sqrt_s = sqrt_s.unaryExpr([](double v) { return v > 0 ? 1 / v : 0.0; });
  prior->J_ = sqrt_s.asDiagonal() * es.eigenvectors().transpose();
  prior->r0_ = inv_sqrt_s.asDiagonal() * es.eigenvectors().transpose() * b_r;

  for (size_t i = 0; i < order.size(); ++i) {
    double* block = order[i];
    if (leaving.count(block) > 0) continue;
    prior->blocks_.push_back(block);
    const auto it = manifolds.find(block);
    prior->manifolds_.push_back(it != manifolds.end() ? it->second : nullptr);
    prior->x0_.emplace_back(block, block + sizes.at(block));
    prior->tangent_offset_.push_back(offset[block] - m);
    prior->mutable_parameter_block_sizes()->push_back(sizes.at(block));
  }
  prior->set_num_residuals(n - m);
  return prior;
}

}  // namespace semroad
