// The factors of Sec. II-F: zero at the truth, Jacobians against numeric differentiation, and
// small problems that converge to the truth from perturbed starts.

#include <ceres/ceres.h>
#include <ceres/manifold_test_utils.h>
#include <gtest/gtest.h>

#include <memory>

#include "core/estimation/factors/gnss_factor.h"
#include "core/estimation/factors/imu_factor.h"
#include "core/estimation/factors/point_factors.h"
#include "core/estimation/manifolds.h"
#include "core/geometry/random.h"
#include "tests/analytic_motion.h"
#include "tests/test_camera.h"

namespace semroad {
namespace {

// A pose as the two blocks the factors take.
struct PoseBlocks {
  Eigen::Quaterniond q;
  Eigen::Vector3d p;
  explicit PoseBlocks(const SE3& T) : q(T.linear()), p(T.translation()) {}
  SE3 ToSE3() const { return MakeSE3(q, p); }
};

// Checks a factor's autodiff Jacobians (`autodiff`, from its Create) against central
// differences of the same functor at `blocks` (ambient coordinates; the manifolds only map them
// to tangent spaces).
template <typename Functor, int kResiduals, int... kBlocks>
void ExpectJacobiansMatch(const ceres::CostFunction& autodiff,
                          const Functor& functor,
                          const std::vector<double*>& blocks) {
  ceres::NumericDiffCostFunction<Functor, ceres::CENTRAL, kResiduals, kBlocks...> numeric(
      new Functor(functor));
  const std::vector<int> sizes = {kBlocks...};
  std::vector<Eigen::MatrixXd> J(sizes.size()), N(sizes.size());
  std::vector<double*> j_ptr, n_ptr;
  for (size_t b = 0; b < sizes.size(); ++b) {
    J[b].resize(kResiduals, sizes[b]);
    N[b].resize(kResiduals, sizes[b]);
    j_ptr.push_back(J[b].data());
    n_ptr.push_back(N[b].data());
  }
  // Ceres fills row-major Jacobians; the comparison does not care about the layout.
  Eigen::Matrix<double, kResiduals, 1> r, r_numeric;
  ASSERT_TRUE(autodiff.Evaluate(blocks.data(), r.data(), j_ptr.data()));
  ASSERT_TRUE(numeric.Evaluate(blocks.data(), r_numeric.data(), n_ptr.data()));
  // Central differences agree with exact derivatives to about 1e-8 of each block's largest
  // entry; 1e-6 flags a wrong derivative by orders of magnitude.
  constexpr double kRelativePrecision = 1e-6;
  for (size_t b = 0; b < sizes.size(); ++b) {
    const double scale = std::max(1.0, J[b].cwiseAbs().maxCoeff());
    EXPECT_LT((J[b] - N[b]).cwiseAbs().maxCoeff(), kRelativePrecision * scale)
        << "block " << b << "\nautodiff:\n"
        << J[b] << "\nnumeric:\n"
        << N[b];
  }
}

TEST(PlaneManifoldTest, InvariantsHold) {
  const PlaneManifold manifold;
  Random random(3);
  for (int trial = 0; trial < 10; ++trial) {
    ceres::Vector x(4), y(4), delta(3);
    for (int i = 0; i < 4; ++i) {
      x[i] = random.Gaussian(1.0);
      y[i] = random.Gaussian(1.0);
    }
    x.head(3).normalize();
    y.head(3).normalize();
    for (int i = 0; i < 3; ++i) delta[i] = random.Gaussian(0.3);
    // Ceres's own tolerance for its sphere manifold tests.
    constexpr double kTolerance = 1e-9;
    using namespace ceres;  // NOLINT: the macro names Ceres's matchers unqualified
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, kTolerance);
  }
}

TEST(PlaneManifoldTest, BlockRoundTripsEquationOne) {
  GroundPlane G;
  G.theta_rad = -1.3;
  G.phi_rad = 0.4;
  G.d_m = 1.5;
  const Eigen::Vector4d block = PlaneBlock(G);
  const GroundPlane back = PlaneFromBlock(block.data());
  EXPECT_NEAR(back.theta_rad, G.theta_rad, 1e-12);
  EXPECT_NEAR(back.phi_rad, G.phi_rad, 1e-12);
  EXPECT_NEAR(back.d_m, G.d_m, 1e-12);
}

// --- IMU and GNSS --------------------------------------------------------------------------

struct ImuScene {
  testing::AnalyticMotion motion;
  std::vector<ImuMeasurement> imu = motion.Samples(3.0, 200.0);
  SE3 T_cam_imu = MakeSE3(Eigen::Quaterniond(ExpSO3(Eigen::Vector3d(1.2, -1.2, 1.2))),
                          Eigen::Vector3d(0.1, -0.4, 0.2));
  Eigen::Vector3d p_cam_antenna{0.3, -1.1, -0.5};
  SE3 T_world_imu(double t) const { return MakeSE3(Eigen::Quaterniond(motion.R(t)), motion.P(t)); }
  SE3 T_world_cam(double t) const { return T_world_imu(t) * Inverse(T_cam_imu); }
  Eigen::Matrix<double, 9, 1> Motion(double t) const {
    Eigen::Matrix<double, 9, 1> m = Eigen::Matrix<double, 9, 1>::Zero();
    m.head<3>() = motion.V(t);
    return m;
  }
  ImuPreintegration Pre(double t0, double t1) const {
    return PreintegrateImu(imu, std::llround(t0 * 1e9), std::llround(t1 * 1e9), {0, 0, 0},
                           {0, 0, 0}, ImuNoise{})
        .value();
  }
};

constexpr double kGyroWalk = 2e-5, kAccelWalk = 1e-4;

TEST(ImuFactorTest, ZeroAtTheTruthAndJacobiansMatch) {
  const ImuScene s;
  const ImuFactor functor(s.Pre(0.5, 0.9), s.motion.g_world, s.T_cam_imu, kGyroWalk, kAccelWalk);
  std::unique_ptr<ceres::CostFunction> f(
      ImuFactor::Create(s.Pre(0.5, 0.9), s.motion.g_world, s.T_cam_imu, kGyroWalk, kAccelWalk));
  PoseBlocks a(s.T_world_cam(0.5)), b(s.T_world_cam(0.9));
  Eigen::Matrix<double, 9, 1> ma = s.Motion(0.5), mb = s.Motion(0.9);
  std::vector<double*> blocks = {a.q.coeffs().data(), a.p.data(), ma.data(),
                                 b.q.coeffs().data(), b.p.data(), mb.data()};
  Eigen::Matrix<double, 15, 1> r;
  ASSERT_TRUE(f->Evaluate(blocks.data(), r.data(), nullptr));
  // The trapezoid preintegration is good to 1e-6 m over this interval; weighted by its
  // covariance (a few mm) that is well under a hundredth of a sigma.
  constexpr double kMaxWhitenedResidual = 0.05;
  EXPECT_LT(r.norm(), kMaxWhitenedResidual);
  // Away from the truth, with biases, so every Jacobian term is exercised.
  ma.segment<3>(3) << 0.01, -0.02, 0.005;
  ma.segment<3>(6) << 0.1, 0.05, -0.2;
  b.p += Eigen::Vector3d(0.2, -0.1, 0.05);
  b.q = b.q * Eigen::Quaterniond(ExpSO3(Eigen::Vector3d(0.02, 0.01, -0.03)));
  ExpectJacobiansMatch<ImuFactor, 15, 4, 3, 9, 4, 3, 9>(*f, functor, blocks);
}

TEST(TurnOnBiasPriorTest, WeighsEachBiasByItsSigmaAndJacobiansMatch) {
  std::unique_ptr<ceres::CostFunction> f(TurnOnBiasPrior::Create(0.0175, 0.196));
  Eigen::Matrix<double, 9, 1> motion;
  motion << 10.0, -2.0, 0.1, 0.0175, 0.0, -0.035, 0.0, 0.196, 0.098;
  const double* blocks[] = {motion.data()};
  Eigen::Matrix<double, 6, 1> r;
  ASSERT_TRUE(f->Evaluate(blocks, r.data(), nullptr));
  // Each bias over its sigma; the velocity is not constrained.
  Eigen::Matrix<double, 6, 1> expected;
  expected << 1.0, 0.0, -2.0, 0.0, 1.0, 0.5;
  EXPECT_LT((r - expected).norm(), 1e-12);
  std::vector<double*> mutable_blocks = {motion.data()};
  ExpectJacobiansMatch<TurnOnBiasPrior, 6, 9>(*f, TurnOnBiasPrior(0.0175, 0.196), mutable_blocks);
}

TEST(GnssFactorTest, ZeroAtTheTruthAndJacobiansMatch) {
  const ImuScene s;
  const SE3 T = s.T_world_cam(1.0);
  const Eigen::Vector3d fix = T * s.p_cam_antenna;
  Eigen::Matrix3d cov;
  cov << 4e-4, 1e-5, 0, 1e-5, 4e-4, 2e-5, 0, 2e-5, 9e-4;
  std::unique_ptr<ceres::CostFunction> f(GnssFactor::Create(fix, cov, s.p_cam_antenna));
  PoseBlocks pose(T);
  std::vector<double*> blocks = {pose.q.coeffs().data(), pose.p.data()};
  Eigen::Vector3d r;
  ASSERT_TRUE(f->Evaluate(blocks.data(), r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-9);
  // A 2 cm error along east reads as 2 cm over the east sigma (2 cm): about one.
  pose.p.x() += 0.02;
  ASSERT_TRUE(f->Evaluate(blocks.data(), r.data(), nullptr));
  EXPECT_NEAR(r.norm(), 1.0, 0.01);
  pose.q = pose.q * Eigen::Quaterniond(ExpSO3(Eigen::Vector3d(0.05, -0.02, 0.1)));
  ExpectJacobiansMatch<GnssFactor, 3, 4, 3>(*f, GnssFactor(fix, cov, s.p_cam_antenna), blocks);
}

// A float episode's fixes, a GnssFactor for the first and a FloatGnssFactor for each after it,
// weigh the antenna's errors as their joint Gauss-Markov Gaussian: the residuals' squared sum is
// e^T S^-1 e with S_ij = C exp(-|t_i - t_j| / tau), over uneven steps.
TEST(FloatGnssFactorTest, ChainIsTheEpisodesJointGaussian) {
  const ImuScene s;
  Eigen::Matrix3d C;
  C << 0.5, 0.05, 0.0, 0.05, 0.4, 0.02, 0.0, 0.02, 1.6;
  constexpr double kTauS = 10.0;
  const std::vector<double> times = {1.0, 1.1, 1.3, 1.4, 2.0, 2.05};
  Random random(3);
  std::vector<PoseBlocks> poses;
  std::vector<Eigen::Vector3d> fixes;
  Eigen::VectorXd e(3 * times.size());
  for (size_t i = 0; i < times.size(); ++i) {
    poses.emplace_back(s.T_world_cam(times[i]));
    fixes.push_back(
        s.T_world_cam(times[i]) * s.p_cam_antenna +
        Eigen::Vector3d(random.Gaussian(0.5), random.Gaussian(0.5), random.Gaussian(1.0)));
    e.segment<3>(3 * i) = poses[i].ToSE3() * s.p_cam_antenna - fixes[i];
  }
  double chain = 0.0;
  std::unique_ptr<ceres::CostFunction> first(GnssFactor::Create(fixes[0], C, s.p_cam_antenna));
  std::vector<double*> blocks = {poses[0].q.coeffs().data(), poses[0].p.data()};
  Eigen::Vector3d r;
  ASSERT_TRUE(first->Evaluate(blocks.data(), r.data(), nullptr));
  chain += r.squaredNorm();
  for (size_t i = 1; i < times.size(); ++i) {
    const double phi = std::exp(-(times[i] - times[i - 1]) / kTauS);
    std::unique_ptr<ceres::CostFunction> f(
        FloatGnssFactor::Create(fixes[i - 1], fixes[i], C, phi, s.p_cam_antenna));
    std::vector<double*> pair = {poses[i - 1].q.coeffs().data(), poses[i - 1].p.data(),
                                 poses[i].q.coeffs().data(), poses[i].p.data()};
    ASSERT_TRUE(f->Evaluate(pair.data(), r.data(), nullptr));
    chain += r.squaredNorm();
    ExpectJacobiansMatch<FloatGnssFactor, 3, 4, 3, 4, 3>(
        *f, FloatGnssFactor(fixes[i - 1], fixes[i], C, phi, s.p_cam_antenna), pair);
  }
  Eigen::MatrixXd S(3 * times.size(), 3 * times.size());
  for (size_t i = 0; i < times.size(); ++i)
    for (size_t j = 0; j < times.size(); ++j)
      S.block<3, 3>(3 * i, 3 * j) = C * std::exp(-std::abs(times[i] - times[j]) / kTauS);
  const double joint = e.dot(S.ldlt().solve(e));
  // Both are the same quadratic form: they agree to rounding (S's condition number is ~1e4).
  EXPECT_NEAR(chain, joint, 1e-8 * joint);
}

TEST(ImuGnssProblemTest, ConvergesToTheTruthFromAPerturbedStart) {
  // Eleven keyframes over 2.5 s, IMU factors between them, a GNSS fix (2 cm) at each, the first
  // pose held. Positions, orientations, velocities and biases start perturbed.
  const ImuScene s;
  constexpr int kFrames = 11;
  const double dt = 0.25;
  std::vector<PoseBlocks> poses;
  std::vector<Eigen::Matrix<double, 9, 1>> motions;
  Random random(5);
  for (int k = 0; k < kFrames; ++k) {
    PoseBlocks pose(s.T_world_cam(k * dt));
    Eigen::Matrix<double, 9, 1> m = s.Motion(k * dt);
    if (k > 0) {
      for (int i = 0; i < 3; ++i) {
        pose.p[i] += random.Gaussian(0.3);
        m[i] += random.Gaussian(0.5);
        m[3 + i] += random.Gaussian(0.005);
        m[6 + i] += random.Gaussian(0.05);
      }
      pose.q = pose.q * Eigen::Quaterniond(ExpSO3(Eigen::Vector3d(
                            random.Gaussian(0.03), random.Gaussian(0.03), random.Gaussian(0.03))));
    }
    poses.push_back(pose);
    motions.push_back(m);
  }
  ceres::Problem problem;
  const Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 4e-4;
  for (int k = 0; k < kFrames; ++k) {
    problem.AddParameterBlock(poses[k].q.coeffs().data(), 4, new ceres::EigenQuaternionManifold);
    const Eigen::Vector3d fix = s.T_world_cam(k * dt) * s.p_cam_antenna;
    problem.AddResidualBlock(GnssFactor::Create(fix, cov, s.p_cam_antenna), nullptr,
                             poses[k].q.coeffs().data(), poses[k].p.data());
    if (k == 0) continue;
    problem.AddResidualBlock(ImuFactor::Create(s.Pre((k - 1) * dt, k * dt), s.motion.g_world,
                                               s.T_cam_imu, kGyroWalk, kAccelWalk),
                             nullptr, poses[k - 1].q.coeffs().data(), poses[k - 1].p.data(),
                             motions[k - 1].data(), poses[k].q.coeffs().data(), poses[k].p.data(),
                             motions[k].data());
  }
  problem.SetParameterBlockConstant(poses[0].q.coeffs().data());
  problem.SetParameterBlockConstant(poses[0].p.data());
  ceres::Solver::Options options;
  options.max_num_iterations = 50;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  // Exact fixes and exact IMU data: what is left is the preintegration's 1e-6 m.
  constexpr double kPosTolM = 1e-4, kRotTolRad = 1e-5, kVelTolMps = 1e-3;
  for (int k = 0; k < kFrames; ++k) {
    const SE3 truth = s.T_world_cam(k * dt);
    EXPECT_LT((poses[k].p - truth.translation()).norm(), kPosTolM) << "frame " << k;
    EXPECT_LT(RotationAngle(poses[k].q.toRotationMatrix(), truth.linear()), kRotTolRad);
    EXPECT_LT((motions[k].head<3>() - s.motion.V(k * dt)).norm(), kVelTolMps) << "frame " << k;
  }
}

// --- Points and planes ---------------------------------------------------------------------

// A level camera 1.5 m above the road, looking along world x, moving forward 1 m per frame.
SE3 GroundCamera(int k) {
  Eigen::Matrix3d R_world_cam;
  R_world_cam << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return MakeSE3(Eigen::Quaterniond(R_world_cam), Eigen::Vector3d(k * 1.0, 0.0, 1.5));
}

// The inverse-depth block (x, y, rho) of a world point in the anchor camera.
Eigen::Vector3d InverseDepthBlock(const SE3& T_world_anchor, const Eigen::Vector3d& p_world) {
  const Eigen::Vector3d p = Inverse(T_world_anchor) * p_world;
  return {p.x() / p.z(), p.y() / p.z(), 1.0 / p.z()};
}

TEST(PointFactorsTest, ZeroAtTheTruthAndJacobiansMatch) {
  const PinholeRadtanCamera camera = testing::TestCamera640x400();
  const SE3 Ta = GroundCamera(0), Tc = GroundCamera(2);
  const Eigen::Vector3d P(12.0, 1.5, 0.0);  // on the road, 12 m ahead
  Eigen::Vector3d point = InverseDepthBlock(Ta, P);
  PoseBlocks a(Ta), c(Tc);

  const Eigen::Vector2d pixel = camera.Project(Inverse(Tc) * P).value();
  const Eigen::Vector2d anchor_pixel = camera.Project(Inverse(Ta) * P).value();
  std::unique_ptr<ceres::CostFunction> reprojection(
      PointReprojectionFactor::Create(pixel, 0.8, camera));
  std::vector<double*> blocks = {a.q.coeffs().data(), a.p.data(), c.q.coeffs().data(), c.p.data(),
                                 point.data()};
  Eigen::Vector2d r2;
  ASSERT_TRUE(reprojection->Evaluate(blocks.data(), r2.data(), nullptr));
  EXPECT_LT(r2.norm(), 1e-9);
  std::unique_ptr<ceres::CostFunction> anchor(
      AnchorReprojectionFactor::Create(anchor_pixel, 0.8, camera));
  std::vector<double*> anchor_blocks = {point.data()};
  ASSERT_TRUE(anchor->Evaluate(anchor_blocks.data(), r2.data(), nullptr));
  EXPECT_LT(r2.norm(), 1e-9);

  // The road plane in camera c's frame: y = 1.5 (camera y points down).
  Eigen::Vector4d G_c = PlaneBlock(GroundPlane::FromNormalOffset({0, 1, 0}, -1.5));
  std::unique_ptr<ceres::CostFunction> ground(GroundCoplanarFactor::Create());
  std::vector<double*> ground_blocks = {G_c.data(),          c.q.coeffs().data(), c.p.data(),
                                        a.q.coeffs().data(), a.p.data(),          point.data()};
  double r1 = 1.0;
  ASSERT_TRUE(ground->Evaluate(ground_blocks.data(), &r1, nullptr));
  EXPECT_NEAR(r1, 0.0, 1e-9);
  Eigen::Vector4d G_a = G_c;
  std::unique_ptr<ceres::CostFunction> anchored(GroundAnchorCoplanarFactor::Create());
  std::vector<double*> anchored_blocks = {G_a.data(), point.data()};
  ASSERT_TRUE(anchored->Evaluate(anchored_blocks.data(), &r1, nullptr));
  EXPECT_NEAR(r1, 0.0, 1e-9);

  // A pole at (12, 1.5): the vertical plane through it facing the x axis, x - 12 = 0.
  Eigen::Vector2d V(0.0, -12.0);
  std::unique_ptr<ceres::CostFunction> vertical(VerticalCoplanarFactor::Create());
  std::vector<double*> vertical_blocks = {V.data(), a.q.coeffs().data(), a.p.data(), point.data()};
  ASSERT_TRUE(vertical->Evaluate(vertical_blocks.data(), &r1, nullptr));
  EXPECT_NEAR(r1, 0.0, 1e-9);

  // Jacobians away from the truth.
  point += Eigen::Vector3d(0.01, -0.02, 0.1 * point.z());
  c.p += Eigen::Vector3d(0.1, -0.05, 0.02);
  c.q = c.q * Eigen::Quaterniond(ExpSO3(Eigen::Vector3d(0.01, -0.02, 0.01)));
  G_c.head<3>() = (G_c.head<3>() + Eigen::Vector3d(0.02, 0.0, -0.03)).normalized();
  V << 0.1, -11.5;
  ExpectJacobiansMatch<PointReprojectionFactor, 2, 4, 3, 4, 3, 3>(
      *reprojection, PointReprojectionFactor(pixel, 0.8, camera), blocks);
  ExpectJacobiansMatch<AnchorReprojectionFactor, 2, 3>(
      *anchor, AnchorReprojectionFactor(anchor_pixel, 0.8, camera), anchor_blocks);
  ExpectJacobiansMatch<GroundCoplanarFactor, 1, 4, 4, 3, 4, 3, 3>(*ground, GroundCoplanarFactor(),
                                                                  ground_blocks);
  ExpectJacobiansMatch<GroundAnchorCoplanarFactor, 1, 4, 3>(*anchored, GroundAnchorCoplanarFactor(),
                                                            anchored_blocks);
  ExpectJacobiansMatch<VerticalCoplanarFactor, 1, 2, 4, 3, 3>(*vertical, VerticalCoplanarFactor(),
                                                              vertical_blocks);
}

TEST(PointFactorsTest, UprightPoleIsZeroForAnUprightPoleAndJacobiansMatch) {
  // A 6 m pole at (14, -3) seen from two cameras: its top exactly above its base gives zero;
  // the top 0.1 m off in x gives 0.1 / sigma.
  const SE3 Ta = GroundCamera(0), Tb = GroundCamera(2);
  const Eigen::Vector3d base(14.0, -3.0, 0.0), top(14.0, -3.0, 6.0);
  PoseBlocks a(Ta), b(Tb);
  Eigen::Vector3d base_point = InverseDepthBlock(Ta, base), top_point = InverseDepthBlock(Tb, top);
  Eigen::Vector3d top_in_a = InverseDepthBlock(Ta, top);
  constexpr double kSigmaM = 0.05;
  std::unique_ptr<ceres::CostFunction> upright(UprightPoleFactor::Create(kSigmaM));
  std::vector<double*> blocks = {a.q.coeffs().data(), a.p.data(), base_point.data(),
                                 b.q.coeffs().data(), b.p.data(), top_point.data()};
  Eigen::Vector2d r;
  ASSERT_TRUE(upright->Evaluate(blocks.data(), r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-9);
  std::unique_ptr<ceres::CostFunction> same(UprightPoleSameAnchorFactor::Create(kSigmaM));
  std::vector<double*> same_blocks = {a.q.coeffs().data(), base_point.data(), top_in_a.data()};
  ASSERT_TRUE(same->Evaluate(same_blocks.data(), r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-9);

  top_in_a = InverseDepthBlock(Ta, top + Eigen::Vector3d(0.1, 0.0, 0.0));
  ASSERT_TRUE(same->Evaluate(same_blocks.data(), r.data(), nullptr));
  EXPECT_NEAR(r.x(), 0.1 / kSigmaM, 1e-9);
  EXPECT_NEAR(r.y(), 0.0, 1e-9);

  base_point += Eigen::Vector3d(0.01, -0.02, 0.1 * base_point.z());
  b.q = b.q * Eigen::Quaterniond(ExpSO3(Eigen::Vector3d(0.01, -0.02, 0.01)));
  ExpectJacobiansMatch<UprightPoleFactor, 2, 4, 3, 3, 4, 3, 3>(*upright, UprightPoleFactor(kSigmaM),
                                                               blocks);
  ExpectJacobiansMatch<UprightPoleSameAnchorFactor, 2, 4, 3, 3>(
      *same, UprightPoleSameAnchorFactor(kSigmaM), same_blocks);
}

TEST(PointFactorsTest, PanelFacingIsZeroAcrossTheRoadAndJacobiansMatch) {
  // The road runs along (1, 1); across it is (-1, 1). A plane along that (its normal (1, 1),
  // phi 45 deg, or the other normal at 225 deg) gives zero; turned 5 deg, sin 5 / sin sigma.
  const Eigen::Vector2d across(-1.0, 1.0);
  constexpr double kSigmaRad = 3.0 * M_PI / 180.0;
  std::unique_ptr<ceres::CostFunction> facing(PanelFacingFactor::Create(across, kSigmaRad));
  Eigen::Vector2d V(M_PI / 4, -2.0);
  std::vector<double*> blocks = {V.data()};
  double r = 1.0;
  ASSERT_TRUE(facing->Evaluate(blocks.data(), &r, nullptr));
  EXPECT_NEAR(r, 0.0, 1e-12);
  V[0] = M_PI / 4 + M_PI;
  ASSERT_TRUE(facing->Evaluate(blocks.data(), &r, nullptr));
  EXPECT_NEAR(r, 0.0, 1e-12);
  V[0] = M_PI / 4 + 5.0 * M_PI / 180.0;
  ASSERT_TRUE(facing->Evaluate(blocks.data(), &r, nullptr));
  EXPECT_NEAR(std::abs(r), std::sin(5.0 * M_PI / 180.0) / std::sin(kSigmaRad), 1e-12);
  ExpectJacobiansMatch<PanelFacingFactor, 1, 2>(*facing, PanelFacingFactor(across, kSigmaRad),
                                                blocks);
}

TEST(PointFactorsTest, RoadContactIsZeroOnTheRoadAndJacobiansMatch) {
  // The camera 1.5 m above the road (camera y down): the road under it is (0, 1.5, 0), on the
  // plane y = 1.5; a plane 0.1 m lower leaves it 0.1 m above, -0.1 / sigma.
  const Eigen::Vector3d road_under_camera(0.0, 1.5, 0.0);
  constexpr double kSigmaM = 0.05;
  Eigen::Vector4d G = PlaneBlock(GroundPlane::FromNormalOffset({0, 1, 0}, -1.5));
  std::unique_ptr<ceres::CostFunction> contact(
      RoadContactFactor::Create(road_under_camera, kSigmaM));
  std::vector<double*> blocks = {G.data()};
  double r = 1.0;
  ASSERT_TRUE(contact->Evaluate(blocks.data(), &r, nullptr));
  EXPECT_NEAR(r, 0.0, 1e-12);
  G = PlaneBlock(GroundPlane::FromNormalOffset({0, 1, 0}, -1.6));
  ASSERT_TRUE(contact->Evaluate(blocks.data(), &r, nullptr));
  EXPECT_NEAR(r, -0.1 / kSigmaM, 1e-9);
  // A tilted plane: the normal alone moves the contact.
  G.head<3>() = (G.head<3>() + Eigen::Vector3d(0.02, 0.0, -0.03)).normalized();
  ExpectJacobiansMatch<RoadContactFactor, 1, 4>(
      *contact, RoadContactFactor(road_under_camera, kSigmaM), blocks);
}

TEST(PointFactorsTest, LevelAcrossIsTheRollBetweenRoadAndBodyAndJacobiansMatch) {
  // Camera x right, y down; the body's lateral axis (left) is -x in the camera. A road plane
  // rolled by 0.2 deg about the viewing direction gives sin(0.2 deg) / sigma; pitching it (about
  // the camera's x) changes nothing.
  const Eigen::Vector3d lateral_in_camera(-1.0, 0.0, 0.0);
  constexpr double kSigmaRad = 0.1 * M_PI / 180.0;
  const RoadLevelAcrossFactor level(lateral_in_camera, kSigmaRad);
  const auto residual = [&](const Eigen::Vector3d& normal) {
    Eigen::Vector4d G = PlaneBlock(GroundPlane::FromNormalOffset(normal, -1.5));
    double r = 1.0;
    EXPECT_TRUE(level(G.data(), &r));
    return r;
  };
  const double roll = 0.2 * M_PI / 180.0;
  EXPECT_NEAR(residual({0, 1, 0}), 0.0, 1e-12);
  EXPECT_NEAR(residual({0, std::cos(0.05), std::sin(0.05)}), 0.0, 1e-12);
  EXPECT_NEAR(residual({-std::sin(roll), std::cos(roll), 0}), std::sin(roll) / kSigmaRad, 1e-9);
  Eigen::Vector4d G = PlaneBlock(GroundPlane::FromNormalOffset({0.01, 1.0, -0.02}, -1.5));
  std::vector<double*> blocks = {G.data()};
  ExpectJacobiansMatch<RoadLevelAcrossFactor, 1, 4>(
      *std::unique_ptr<ceres::CostFunction>(
          RoadLevelAcrossFactor::Create(lateral_in_camera, kSigmaRad)),
      level, blocks);
}

TEST(PointFactorsTest, GroundPointsAndPlanesConvergeFromPerturbedStarts) {
  // Five known camera poses see 30 road points (a ground sign's keypoints and lane corners);
  // each camera has its own ground plane. Points (bearings by 0.01, inverse depths by +-30 %)
  // and planes (3 deg, 10 cm) start perturbed; exact reprojections and the coplanar priors of
  // Eq. 7 bring them back.
  const PinholeRadtanCamera camera = testing::TestCamera640x400();
  Random random(9);
  constexpr int kCameras = 5, kPoints = 30;
  std::vector<PoseBlocks> poses;
  for (int k = 0; k < kCameras; ++k) poses.emplace_back(GroundCamera(k));
  std::vector<Eigen::Vector3d> truth, points;
  for (int i = 0; i < kPoints; ++i) {
    truth.emplace_back(random.Uniform(8.0, 25.0), random.Uniform(-4.0, 4.0), 0.0);
    points.push_back(InverseDepthBlock(GroundCamera(0), truth.back()));
    points.back() += Eigen::Vector3d(random.Gaussian(0.01), random.Gaussian(0.01), 0.0);
    points.back().z() *= random.Uniform(0.7, 1.3);
  }
  std::vector<Eigen::Vector4d> planes;
  for (int k = 0; k < kCameras; ++k) {
    Eigen::Vector4d G = PlaneBlock(GroundPlane::FromNormalOffset({0, 1, 0}, -1.5));
    G.head<3>() = (G.head<3>() + Eigen::Vector3d(random.Gaussian(0.05), 0.0, random.Gaussian(0.05)))
                      .normalized();
    G[3] += random.Gaussian(0.1);
    planes.push_back(G);
  }
  ceres::Problem problem;
  for (int k = 0; k < kCameras; ++k) {
    problem.AddParameterBlock(poses[k].q.coeffs().data(), 4, new ceres::EigenQuaternionManifold);
    problem.SetParameterBlockConstant(poses[k].q.coeffs().data());
    problem.AddParameterBlock(poses[k].p.data(), 3);
    problem.SetParameterBlockConstant(poses[k].p.data());
    problem.AddParameterBlock(planes[k].data(), 4, new PlaneManifold);
  }
  ceres::LossFunction* cauchy = new ceres::CauchyLoss(1.0);  // Sec. II-F: every semantic factor
  for (int i = 0; i < kPoints; ++i) {
    const Eigen::Vector2d anchor_pixel =
        camera.Project(Inverse(GroundCamera(0)) * truth[i]).value();
    problem.AddResidualBlock(AnchorReprojectionFactor::Create(anchor_pixel, 0.5, camera), cauchy,
                             points[i].data());
    problem.AddResidualBlock(GroundAnchorCoplanarFactor::Create(), cauchy, planes[0].data(),
                             points[i].data());
    for (int k = 1; k < kCameras; ++k) {
      const auto pixel = camera.Project(Inverse(GroundCamera(k)) * truth[i]);
      if (!pixel || !camera.InImage(*pixel)) continue;
      problem.AddResidualBlock(PointReprojectionFactor::Create(*pixel, 0.5, camera), cauchy,
                               poses[0].q.coeffs().data(), poses[0].p.data(),
                               poses[k].q.coeffs().data(), poses[k].p.data(), points[i].data());
      problem.AddResidualBlock(GroundCoplanarFactor::Create(), cauchy, planes[k].data(),
                               poses[k].q.coeffs().data(), poses[k].p.data(),
                               poses[0].q.coeffs().data(), poses[0].p.data(), points[i].data());
    }
  }
  ceres::Solver::Options options;
  options.num_threads = 1;
  options.max_num_iterations = 100;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  // Exact data: what is left is the solver's tolerance, far under a millimetre (a wrong factor
  // leaves decimetres: forward motion triangulates weakly).
  constexpr double kPointTolM = 1e-4;
  for (int i = 0; i < kPoints; ++i) {
    const Eigen::Vector3d P =
        InverseDepthPoint(poses[0].q.coeffs().data(), poses[0].p.data(), points[i].data());
    EXPECT_LT((P - truth[i]).norm(), kPointTolM) << "point " << i;
  }
  for (int k = 0; k < kCameras; ++k) {
    const GroundPlane G = PlaneFromBlock(planes[k].data());
    const double angle_deg =
        std::acos(std::min(1.0, G.Normal().dot(Eigen::Vector3d(0, 1, 0)))) * 180.0 / M_PI;
    // Thirty exact points on each plane fix it far within the 0.3 deg and 3 cm.
    EXPECT_LT(angle_deg, 0.01) << "camera " << k;
    EXPECT_NEAR(G.d_m, -1.5, 1e-3) << "camera " << k;
  }
}

}  // namespace
}  // namespace semroad
