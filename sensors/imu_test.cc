#include "sensors/imu.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sensors/allan_deviation.h"
#include "tests/imu_integration.h"

namespace semroad::sensors {
namespace {

constexpr double kGravity = 9.79;
const Eigen::Vector3d kGravityWorld(0, 0, -kGravity);

// A body turning on a circle at constant speed with a gentle pitch oscillation: rich enough to
// exercise rotation, lever arm and specific force, with exact derivatives.
class CircleMotion : public BodyMotion {
 public:
  double duration_s() const override { return 60.0; }
  SE3 Pose(double t) const override {
    SE3 T = SE3::Identity();
    T.linear() = Rotation(t);
    T.translation() =
        Eigen::Vector3d(kR * std::cos(kW * t), kR * std::sin(kW * t), kH * std::sin(kP * t));
    return T;
  }
  Eigen::Vector3d AngularVelocityBody(double t) const override {
    // R = Rz(wt + pi/2) Ry(a sin(pt)): omega_body = Ry^T (0, 0, w) + (0, a p cos(pt), 0).
    const double pitch = kA * std::sin(kP * t);
    return Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix().transpose() *
               Eigen::Vector3d(0, 0, kW) +
           Eigen::Vector3d(0, kA * kP * std::cos(kP * t), 0);
  }
  Eigen::Vector3d VelocityWorld(double t) const override {
    return Eigen::Vector3d(-kR * kW * std::sin(kW * t), kR * kW * std::cos(kW * t),
                           kH * kP * std::cos(kP * t));
  }
  Eigen::Vector3d AccelerationWorld(double t) const override {
    return Eigen::Vector3d(-kR * kW * kW * std::cos(kW * t), -kR * kW * kW * std::sin(kW * t),
                           -kH * kP * kP * std::sin(kP * t));
  }

 private:
  Eigen::Matrix3d Rotation(double t) const {
    return (Eigen::AngleAxisd(kW * t + M_PI / 2, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(kA * std::sin(kP * t), Eigen::Vector3d::UnitY()))
        .toRotationMatrix();
  }
  static constexpr double kR = 40.0, kW = 0.25, kH = 0.5, kP = 0.7, kA = 0.03;
};

using testing::ImuState;
ImuState Integrate(const std::vector<ImuMeasurement>& imu, const ImuState& s, size_t steps) {
  return testing::IntegrateImu(imu, s, steps, kGravityWorld);
}

TEST(Imu, ExactStreamIntegratesBackToTheTrajectory) {
  const CircleMotion motion;
  SE3 T_body_imu = SE3::Identity();
  T_body_imu.linear() = ExpSO3(Eigen::Vector3d(0.02, -0.01, 0.03));
  T_body_imu.translation() = Eigen::Vector3d(0.3, -0.1, 0.5);  // a lever arm
  const std::vector<ImuMeasurement> imu = IdealImu(motion, T_body_imu, kGravity, 200.0, 0);
  ASSERT_EQ(imu.size(), 12001u);
  const SE3 T0 = motion.Pose(0) * T_body_imu;
  const Eigen::Vector3d v0 =
      motion.VelocityWorld(0) +
      motion.Pose(0).linear() * motion.AngularVelocityBody(0).cross(T_body_imu.translation());
  const ImuState end = Integrate(imu, {T0.linear(), v0, T0.translation()}, imu.size() - 1);
  const SE3 T60 = motion.Pose(60.0) * T_body_imu;
  // 1 cm after 60 s (the bound); the integrator's own error is ~1 mm here.
  EXPECT_LT((end.p_world - T60.translation()).norm(), 0.01);
  EXPECT_LT(RotationAngle(end.R_world_imu, T60.linear()), 1e-4);
}

TEST(Imu, AtRestTheAccelerometerReadsGravityUp) {
  SE3 T = SE3::Identity();
  T.linear() = ExpSO3(Eigen::Vector3d(0.1, 0.2, 0.3));
  const StaticMotion still(T, 1.0);
  const auto imu = IdealImu(still, SE3::Identity(), kGravity, 200.0, 0);
  EXPECT_LT((imu[0].accel_mps2 - T.linear().transpose() * Eigen::Vector3d(0, 0, kGravity)).norm(),
            1e-12);
  EXPECT_LT(imu[0].gyro_rad_s.norm(), 1e-12);
}

TEST(Imu, SaturatesAndQuantizesLikeA16BitSensor) {
  ImuOptions o;
  o.noisy = false;
  std::vector<ImuMeasurement> ideal(1);
  ideal[0].gyro_rad_s = Eigen::Vector3d(100.0, -100.0, 0.123456);
  ideal[0].accel_mps2 = Eigen::Vector3d(1000.0, 9.81, -3.3);
  Random random(1);
  const ImuMeasurement m = CorruptImu(ideal, o, random)[0];
  EXPECT_NEAR(m.gyro_rad_s.x(), o.gyro_range_rad_s,
              1.01 * o.GyroLsb());  // the top code is range - 1 LSB
  EXPECT_NEAR(m.gyro_rad_s.y(), -o.gyro_range_rad_s, 1e-12);
  EXPECT_NEAR(m.accel_mps2.x(), o.accel_range_mps2, 1.01 * o.AccelLsb());
  for (double v : {m.gyro_rad_s.z()}) EXPECT_NEAR(std::remainder(v, o.GyroLsb()), 0.0, 1e-12);
  for (double v : {m.accel_mps2.y(), m.accel_mps2.z()})
    EXPECT_NEAR(std::remainder(v, o.AccelLsb()), 0.0, 1e-12);
  EXPECT_NEAR(m.gyro_rad_s.z(), 0.123456, 0.5 * o.GyroLsb());
}

TEST(Imu, AllanDeviationOfAStaticBmi088MatchesItsDensities) {
  // Two hours at rest at 200 Hz (the issue asks for at least 20 minutes; the random walk needs
  // long clusters to show), with every noise term of the default BMI088 model.
  const StaticMotion still(SE3::Identity(), 7200.0);
  ImuOptions o;
  Random random(2024);
  const auto imu = CorruptImu(IdealImu(still, SE3::Identity(), kGravity, o.rate_hz, 0), o, random);
  const double dt = 1.0 / o.rate_hz;
  const std::vector<int> clusters = {200, 12000, 120000};  // tau = 1 s, 60 s, 600 s
  for (const bool gyro : {true, false}) {
    const double white = gyro ? o.noise.gyro_noise_density : o.noise.accel_noise_density;
    const double walk = gyro ? o.noise.gyro_random_walk : o.noise.accel_random_walk;
    std::vector<double> avar(clusters.size(), 0.0);  // pooled over the three axes
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<double> signal;
      signal.reserve(imu.size());
      for (const auto& m : imu) signal.push_back(gyro ? m.gyro_rad_s[axis] : m.accel_mps2[axis]);
      const std::vector<double> adev = AllanDeviation(signal, dt, clusters);
      // tau = 1 s: white noise alone (the walk adds 0.1 %), within the 10 % per axis.
      EXPECT_NEAR(adev[0], white, 0.10 * white) << (gyro ? "gyro" : "accel") << " axis " << axis;
      for (size_t i = 0; i < adev.size(); ++i) avar[i] += adev[i] * adev[i] / 3.0;
    }
    // Long tau: the bias random walk shows as a rising curve, slope +1/2 in log-log where it
    // dominates; between 60 s and 600 s the model gives 0.47. A single 2 h realization leaves
    // about 25 % of scatter at 600 s, hence the bounds.
    const double slope = std::log(std::sqrt(avar[2] / avar[1])) / std::log(10.0);
    EXPECT_GT(slope, 0.25) << (gyro ? "gyro" : "accel");
    const double expected = std::hypot(white / std::sqrt(600.0), walk * std::sqrt(600.0 / 3.0));
    EXPECT_NEAR(std::sqrt(avar[2]), expected, 0.5 * expected) << (gyro ? "gyro" : "accel");
  }
}

TEST(Imu, DriftFromNoiseGrowsAsTheoryPredicts) {
  // At rest, integrate many noisy streams with only one noise term each and compare the spread
  // of the errors with the closed forms: accelerometer white noise sigma_a gives a position
  // error sigma_a sqrt(t^3 / 3) per axis; gyro white noise sigma_g an attitude error
  // sigma_g sqrt(t) per axis. 150 runs: the RMS is estimated to about 5 %; the bound is 20 %.
  constexpr int kRuns = 150;
  const StaticMotion still(SE3::Identity(), 20.0);
  const auto ideal = IdealImu(still, SE3::Identity(), kGravity, 200.0, 0);
  ImuOptions accel_only;
  accel_only.quantize = false;
  accel_only.noise = {0.0, 1.72e-3, 0.0, 0.0, 0.0, 0.0};
  ImuOptions gyro_only = accel_only;
  gyro_only.noise = {2.44e-4, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (double t : {5.0, 20.0}) {
    const size_t steps = static_cast<size_t>(t * 200.0);
    double p2 = 0.0, theta2 = 0.0;
    for (int run = 0; run < kRuns; ++run) {
      Random random(1000 + run);
      const ImuState a = Integrate(CorruptImu(ideal, accel_only, random),
                                   {Eigen::Matrix3d::Identity(), {0, 0, 0}, {0, 0, 0}}, steps);
      p2 += a.p_world.squaredNorm() / 3.0;
      const ImuState g = Integrate(CorruptImu(ideal, gyro_only, random),
                                   {Eigen::Matrix3d::Identity(), {0, 0, 0}, {0, 0, 0}}, steps);
      theta2 += LogSO3(g.R_world_imu).squaredNorm() / 3.0;
    }
    const double p_rms = std::sqrt(p2 / kRuns), theta_rms = std::sqrt(theta2 / kRuns);
    EXPECT_NEAR(p_rms, 1.72e-3 * std::sqrt(t * t * t / 3.0),
                0.2 * 1.72e-3 * std::sqrt(t * t * t / 3.0))
        << "t=" << t;
    EXPECT_NEAR(theta_rms, 2.44e-4 * std::sqrt(t), 0.2 * 2.44e-4 * std::sqrt(t)) << "t=" << t;
  }
}

}  // namespace
}  // namespace semroad::sensors
