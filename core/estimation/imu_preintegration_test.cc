#include "core/estimation/imu_preintegration.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry/random.h"
#include "core/geometry/se3.h"
#include "tests/analytic_motion.h"

namespace semroad {
namespace {

const testing::AnalyticMotion kMotion;
const Eigen::Vector3d kGravity = kMotion.g_world;
Eigen::Matrix3d R(double t) { return kMotion.R(t); }
Eigen::Vector3d P(double t) { return kMotion.P(t); }
Eigen::Vector3d V(double t) { return kMotion.V(t); }
std::vector<ImuMeasurement> Samples(double t_end_s, double rate_hz) {
  return kMotion.Samples(t_end_s, rate_hz);
}

TEST(ImuPreintegrationTest, PredictsTheAnalyticMotion) {
  const auto imu = Samples(2.0, 200.0);
  // 0.3 s to 1.3 s, both ends between samples (partial intervals).
  const double t0 = 0.3012, t1 = 1.3027;
  const auto pre = PreintegrateImu(imu, std::llround(t0 * 1e9), std::llround(t1 * 1e9),
                                   Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ImuNoise{});
  ASSERT_TRUE(pre.ok()) << pre.error().message;
  const double dt = pre.value().dt_s();
  EXPECT_NEAR(dt, t1 - t0, 1e-9);
  const Eigen::Matrix3d R_j = R(t0) * pre.value().delta_R();
  const Eigen::Vector3d v_j = V(t0) + kGravity * dt + R(t0) * pre.value().delta_v();
  const Eigen::Vector3d p_j =
      P(t0) + V(t0) * dt + 0.5 * kGravity * dt * dt + R(t0) * pre.value().delta_p();
  // The trapezoid rule is second-order accurate: at 200 Hz over 1 s the errors measure 2e-16
  // rad, 1.7e-6 m/s and 1.4e-6 m. Ignoring the rotation within each interval gives 3e-3 m/s,
  // a sign or frame mistake metres.
  constexpr double kRotTolRad = 1e-6, kVelTolMps = 2e-5, kPosTolM = 2e-5;
  EXPECT_LT(RotationAngle(R_j, R(t1)), kRotTolRad);
  EXPECT_LT((v_j - V(t1)).norm(), kVelTolMps);
  EXPECT_LT((p_j - P(t1)).norm(), kPosTolM);
}

TEST(ImuPreintegrationTest, BiasJacobiansMatchReintegration) {
  const auto imu = Samples(1.0, 200.0);
  const Eigen::Vector3d bg(0.002, -0.001, 0.003), ba(0.05, 0.02, -0.04);
  const Eigen::Vector3d dbg(4e-4, -3e-4, 2e-4), dba(5e-3, -4e-3, 6e-3);
  const auto at = [&](const Eigen::Vector3d& g, const Eigen::Vector3d& a) {
    return PreintegrateImu(imu, 0, 1'000'000'000, g, a, ImuNoise{}).value();
  };
  const ImuPreintegration pre = at(bg, ba);
  const ImuPreintegration truth = at(bg + dbg, ba + dba);
  const ImuPreintegration zeroth = pre;
  // First order in the bias change: the remainder is quadratic, so far smaller than what the
  // correction itself moves (checked by comparing with the uncorrected increments).
  const double rot_err = RotationAngle(pre.DeltaR(bg + dbg), truth.delta_R());
  const double rot_moved = RotationAngle(zeroth.delta_R(), truth.delta_R());
  EXPECT_LT(rot_err, 1e-3 * rot_moved);
  const double v_err = (pre.DeltaV(bg + dbg, ba + dba) - truth.delta_v()).norm();
  const double v_moved = (zeroth.delta_v() - truth.delta_v()).norm();
  EXPECT_LT(v_err, 1e-2 * v_moved);
  const double p_err = (pre.DeltaP(bg + dbg, ba + dba) - truth.delta_p()).norm();
  const double p_moved = (zeroth.delta_p() - truth.delta_p()).norm();
  EXPECT_LT(p_err, 1e-2 * p_moved);
}

TEST(ImuPreintegrationTest, CovarianceMatchesMonteCarlo) {
  const auto ideal = Samples(1.0, 200.0);
  const ImuNoise noise;
  const double dt = 1.0 / 200.0;
  // Reference and noisy runs integrate the same per-interval inputs, so the sample covariance
  // holds the noise alone.
  ImuPreintegration exact({0, 0, 0}, {0, 0, 0}, noise);
  for (size_t k = 0; k + 1 < ideal.size(); ++k) {
    exact.Integrate(0.5 * (ideal[k].gyro_rad_s + ideal[k + 1].gyro_rad_s),
                    0.5 * (ideal[k].accel_mps2 + ideal[k + 1].accel_mps2), dt);
  }
  Random random(7);
  constexpr int kRuns = 400;
  Eigen::Matrix<double, 9, 9> sample = Eigen::Matrix<double, 9, 9>::Zero();
  for (int run = 0; run < kRuns; ++run) {
    // Noise per interval, as the propagation assumes (discrete sigma_c / sqrt(dt)).
    ImuPreintegration pre({0, 0, 0}, {0, 0, 0}, noise);
    for (size_t k = 0; k + 1 < ideal.size(); ++k) {
      Eigen::Vector3d wn, an;
      for (int i = 0; i < 3; ++i) {
        wn[i] = random.Gaussian(noise.gyro_noise_density / std::sqrt(dt));
        an[i] = random.Gaussian(noise.accel_noise_density / std::sqrt(dt));
      }
      pre.Integrate(0.5 * (ideal[k].gyro_rad_s + ideal[k + 1].gyro_rad_s) + wn,
                    0.5 * (ideal[k].accel_mps2 + ideal[k + 1].accel_mps2) + an, dt);
    }
    Eigen::Matrix<double, 9, 1> e;
    e << LogSO3(exact.delta_R().transpose() * pre.delta_R()), pre.delta_v() - exact.delta_v(),
        pre.delta_p() - exact.delta_p();
    sample += e * e.transpose() / kRuns;
  }
  // 400 runs estimate a variance to about +-7 % (1 sigma, sqrt(2/400)); 25 % is over 3 sigma.
  constexpr double kRelTol = 0.25;
  const auto& cov = exact.covariance();
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(sample(i, i), cov(i, i), kRelTol * cov(i, i)) << "diagonal entry " << i;
  }
}

TEST(ImuPreintegrationTest, RefusesSamplesThatDoNotCoverTheInterval) {
  const auto imu = Samples(1.0, 200.0);
  EXPECT_FALSE(PreintegrateImu(imu, 0, 2'000'000'000, {0, 0, 0}, {0, 0, 0}, ImuNoise{}).ok());
  EXPECT_FALSE(PreintegrateImu(imu, 500, 400, {0, 0, 0}, {0, 0, 0}, ImuNoise{}).ok());
  auto gappy = imu;
  gappy.erase(gappy.begin() + 50, gappy.begin() + 80);  // 0.15 s without samples
  const auto r = PreintegrateImu(gappy, 0, 1'000'000'000, {0, 0, 0}, {0, 0, 0}, ImuNoise{});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("gap"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace semroad
