#include "core/estimation/marginalization.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace semroad {
namespace {

// r = (x_j - x_i - d) / sigma on 3-vectors.
struct Between {
  Eigen::Vector3d d;
  double sigma;
  template <typename T>
  bool operator()(const T* xi, const T* xj, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = (xj[k] - xi[k] - T(d[k])) / T(sigma);
    return true;
  }
};
struct Absolute {
  Eigen::Vector3d at;
  double sigma;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = (x[k] - T(at[k])) / T(sigma);
    return true;
  }
};

// A linear Gaussian chain: eliminating its first state by the Schur complement leaves the
// others' estimate exactly where the whole chain has it (to solver precision, 1e-9 m).
TEST(MarginalizationTest, LinearChainKeepsTheFullSolution) {
  double x[4][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  const Eigen::Vector3d steps[3] = {{1.0, 0.2, 0}, {1.1, -0.1, 0.05}, {0.9, 0.0, -0.02}};
  const Eigen::Vector3d fixes[4] = {{0.1, 0, 0}, {1.0, 0.3, 0}, {2.2, 0.0, 0.1}, {3.0, 0.2, 0}};
  const auto build = [&](ceres::Problem* problem, bool with_first) {
    for (int i = with_first ? 0 : 1; i < 4; ++i) {
      auto* c = new ceres::AutoDiffCostFunction<Absolute, 3, 3>(new Absolute{fixes[i], 0.5});
      problem->AddResidualBlock(c, nullptr, x[i]);
    }
    for (int i = with_first ? 0 : 1; i < 3; ++i) {
      auto* c = new ceres::AutoDiffCostFunction<Between, 3, 3, 3>(new Between{steps[i], 0.05});
      problem->AddResidualBlock(c, nullptr, x[i], x[i + 1]);
    }
  };
  ceres::Solver::Options options;
  options.function_tolerance = options.gradient_tolerance = options.parameter_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  {
    ceres::Problem full;
    build(&full, true);
    ceres::Solve(options, &full, &summary);
  }
  double expected[4][3];
  std::copy(&x[0][0], &x[0][0] + 12, &expected[0][0]);

  // Linearize somewhere else than the optimum (the chain is linear: any point is exact).
  for (auto& xi : x)
    for (double& v : xi) v += 0.3;
  const auto absolute0 = ceres::AutoDiffCostFunction<Absolute, 3, 3>(new Absolute{fixes[0], 0.5});
  const auto between0 = ceres::AutoDiffCostFunction<Between, 3, 3, 3>(new Between{steps[0], 0.05});
  const std::map<const double*, int> sizes = {{x[0], 3}, {x[1], 3}};
  std::unique_ptr<MarginalizationPrior> prior = Marginalize(
      {{&absolute0, nullptr, {x[0]}}, {&between0, nullptr, {x[0], x[1]}}}, {x[0]}, {}, sizes);
  ASSERT_EQ(prior->blocks().size(), 1u);
  ceres::Problem::Options keep;
  keep.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem reduced(keep);
  std::vector<std::unique_ptr<ceres::CostFunction>> owned;
  reduced.AddResidualBlock(prior.get(), nullptr, prior->blocks());
  for (int i = 1; i < 4; ++i) {
    owned.emplace_back(
        new ceres::AutoDiffCostFunction<Absolute, 3, 3>(new Absolute{fixes[i], 0.5}));
    reduced.AddResidualBlock(owned.back().get(), nullptr, x[i]);
  }
  for (int i = 1; i < 3; ++i) {
    owned.emplace_back(
        new ceres::AutoDiffCostFunction<Between, 3, 3, 3>(new Between{steps[i], 0.05}));
    reduced.AddResidualBlock(owned.back().get(), nullptr, x[i], x[i + 1]);
  }
  ceres::Solve(options, &reduced, &summary);
  for (int i = 1; i < 4; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(x[i][k], expected[i][k], 1e-9) << i << " " << k;
}

// r = (R_a^T (p_b - p_a) - d) / sigma: a relative position seen in a's rotating frame, with a
// rotation prior. Nonlinear: marginalized at the optimum, the rest stays at the optimum.
struct Seen {
  Eigen::Vector3d d;
  template <typename T>
  bool operator()(const T* q, const T* pa, const T* pb, T* r) const {
    const Eigen::Map<const Eigen::Quaternion<T>> qa(q);
    const Eigen::Matrix<T, 3, 1> rel =
        qa.conjugate() * (Eigen::Map<const Eigen::Matrix<T, 3, 1>>(pb) -
                          Eigen::Map<const Eigen::Matrix<T, 3, 1>>(pa));
    for (int k = 0; k < 3; ++k) r[k] = (rel[k] - T(d[k])) / T(0.1);
    return true;
  }
};
struct YawPrior {
  template <typename T>
  bool operator()(const T* q, T* r) const {
    r[0] = q[0] / T(0.01);
    r[1] = q[1] / T(0.01);
    r[2] = (q[2] - T(std::sin(0.25))) / T(0.1);
    return true;
  }
};

TEST(MarginalizationTest, QuaternionBlocksKeepTheOptimum) {
  Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  double qa[4] = {q.x(), q.y(), q.z(), q.w()};
  double pa[3] = {0, 0, 0}, pb[3] = {5, 1, 0}, pc[3] = {9, 3, 0};
  ceres::EigenQuaternionManifold quaternion;
  auto seen_ab = ceres::AutoDiffCostFunction<Seen, 3, 4, 3, 3>(new Seen{{5.0, -0.5, 0.1}});
  auto seen_ac = ceres::AutoDiffCostFunction<Seen, 3, 4, 3, 3>(new Seen{{9.5, 0.2, 0.0}});
  auto yaw = ceres::AutoDiffCostFunction<YawPrior, 3, 4>(new YawPrior);
  auto anchor = ceres::AutoDiffCostFunction<Absolute, 3, 3>(new Absolute{{0, 0, 0}, 0.01});
  auto fix_c = ceres::AutoDiffCostFunction<Absolute, 3, 3>(new Absolute{{9.2, 3.1, 0.0}, 0.3});
  ceres::Problem::Options keep;
  keep.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  keep.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Solver::Options options;
  options.function_tolerance = options.gradient_tolerance = options.parameter_tolerance = 1e-15;
  options.max_num_iterations = 200;
  ceres::Solver::Summary summary;
  {
    ceres::Problem full(keep);
    full.AddResidualBlock(&seen_ab, nullptr, qa, pa, pb);
    full.AddResidualBlock(&seen_ac, nullptr, qa, pa, pc);
    full.AddResidualBlock(&yaw, nullptr, qa);
    full.AddResidualBlock(&anchor, nullptr, pa);
    full.AddResidualBlock(&fix_c, nullptr, pc);
    full.SetManifold(qa, &quaternion);
    ceres::Solve(options, &full, &summary);
  }
  const Eigen::Vector3d b_opt(pb[0], pb[1], pb[2]), c_opt(pc[0], pc[1], pc[2]);
  const Eigen::Vector4d q_opt(qa[0], qa[1], qa[2], qa[3]);
  // Marginalize the anchor's position and the rotation: b and c keep a prior.
  std::unique_ptr<MarginalizationPrior> prior =
      Marginalize({{&seen_ab, nullptr, {qa, pa, pb}},
                   {&seen_ac, nullptr, {qa, pa, pc}},
                   {&yaw, nullptr, {qa}},
                   {&anchor, nullptr, {pa}}},
                  {qa, pa}, {{qa, &quaternion}}, {{qa, 4}, {pa, 3}, {pb, 3}, {pc, 3}});
  ASSERT_EQ(prior->blocks().size(), 2u);
  for (double* p : {pb, pc})
    for (int k = 0; k < 3; ++k) p[k] += 0.2;
  ceres::Problem reduced(keep);
  reduced.AddResidualBlock(prior.get(), nullptr, prior->blocks());
  reduced.AddResidualBlock(&fix_c, nullptr, pc);
  ceres::Solve(options, &reduced, &summary);
  // Linear in b and c once the rotation is gone: back to the optimum to 1e-8 m.
  EXPECT_LT((Eigen::Vector3d(pb[0], pb[1], pb[2]) - b_opt).norm(), 1e-8);
  EXPECT_LT((Eigen::Vector3d(pc[0], pc[1], pc[2]) - c_opt).norm(), 1e-8);
  EXPECT_NEAR(q_opt.norm(), 1.0, 1e-12);
}

}  // namespace
}  // namespace semroad
