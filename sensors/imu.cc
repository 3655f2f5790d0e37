#include "sensors/imu.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/common/check.h"

namespace semroad::sensors {

std::string ImuOptions::Check() const {
  std::ostringstream s;
  if (!(rate_hz >= 10 && rate_hz <= 2000))
    s << "IMU rate must be in [10, 2000] Hz, got " << rate_hz;
  else if (!(gyro_range_rad_s > 0 && accel_range_mps2 > 0))
    s << "IMU ranges must be positive";
  else if (bits < 8 || bits > 24)
    s << "IMU resolution must be 8 to 24 bits, got " << bits;
  else if (noise.gyro_noise_density < 0 || noise.accel_noise_density < 0 ||
           noise.gyro_random_walk < 0 || noise.accel_random_walk < 0)
    s << "IMU noise densities must not be negative";
  return s.str();
}

std::vector<ImuMeasurement> IdealImu(const BodyMotion& motion,
                                     const SE3& T_body_imu,
                                     double gravity_mps2,
                                     double rate_hz,
                                     int64_t t0_ns) {
  const Eigen::Vector3d g_world(0.0, 0.0, -gravity_mps2);
  const Eigen::Matrix3d R_imu_body = T_body_imu.linear().transpose();
  const Eigen::Vector3d p_body_imu = T_body_imu.translation();
  const int64_t period_ns = static_cast<int64_t>(std::llround(1e9 / rate_hz));
  std::vector<ImuMeasurement> out;
  for (int64_t k = 0;; ++k) {
    const double t = 1e-9 * static_cast<double>(k * period_ns);
    if (t > motion.duration_s() + 1e-12) break;
    const SE3 T_world_body = motion.Pose(t);
    const Eigen::Matrix3d& R_world_body = T_world_body.linear();
    const Eigen::Vector3d omega_body = motion.AngularVelocityBody(t);
    // The IMU point accelerates with the body origin plus alpha x r + omega x (omega x r) in the
    // body frame; alpha by a central difference of the exact angular velocity (accurate to
    // ~1e-9 rad/s^2 on these C1 rates; one-sided at the ends).
    constexpr double kStep = 1e-5;
    const double t_lo = std::max(0.0, t - kStep), t_hi = std::min(motion.duration_s(), t + kStep);
    const Eigen::Vector3d alpha_body =
        t_hi > t_lo ? Eigen::Vector3d(
                          (motion.AngularVelocityBody(t_hi) - motion.AngularVelocityBody(t_lo)) /
                          (t_hi - t_lo))
                    : Eigen::Vector3d::Zero();
    const Eigen::Vector3d a_lever =
        alpha_body.cross(p_body_imu) + omega_body.cross(omega_body.cross(p_body_imu));
    const Eigen::Vector3d a_world = motion.AccelerationWorld(t) + R_world_body * a_lever;
    ImuMeasurement m;
    m.t_ns = t0_ns + k * period_ns;
    m.gyro_rad_s = R_imu_body * omega_body;
    m.accel_mps2 = R_imu_body * (R_world_body.transpose() * (a_world - g_world));
    out.push_back(m);
  }
  return out;
}

std::vector<ImuMeasurement> CorruptImu(const std::vector<ImuMeasurement>& ideal,
                                       const ImuOptions& options,
                                       Random& random,
                                       std::vector<ImuBias>* biases) {
  const std::string problem = options.Check();
  SEMROAD_CHECK(problem.empty()) << problem;
  const ImuNoiseOptions& n = options.noise;
  const double dt = 1.0 / options.rate_hz;
  const auto gaussian3 = [&](double sigma) {
    return Eigen::Vector3d(random.Gaussian(sigma), random.Gaussian(sigma), random.Gaussian(sigma));
  };
  ImuBias bias;
  if (options.noisy) {
    bias.gyro_rad_s = gaussian3(n.gyro_turn_on_sigma);
    bias.accel_mps2 = gaussian3(n.accel_turn_on_sigma);
  }
  const auto saturate_quantize = [&](const Eigen::Vector3d& v, double range, double lsb) {
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
      double x = std::clamp(v[i], -range, range - (options.quantize ? lsb : 0.0));
      if (options.quantize) x = std::round(x / lsb) * lsb;
      out[i] = x;
    }
    return out;
  };
  std::vector<ImuMeasurement> out;
  out.reserve(ideal.size());
  if (biases) biases->clear();
  for (const ImuMeasurement& m : ideal) {
    ImuMeasurement noisy = m;
    if (options.noisy) {
      noisy.gyro_rad_s += bias.gyro_rad_s + gaussian3(n.gyro_noise_density / std::sqrt(dt));
      noisy.accel_mps2 += bias.accel_mps2 + gaussian3(n.accel_noise_density / std::sqrt(dt));
    }
    noisy.gyro_rad_s =
        saturate_quantize(noisy.gyro_rad_s, options.gyro_range_rad_s, options.GyroLsb());
    noisy.accel_mps2 =
        saturate_quantize(noisy.accel_mps2, options.accel_range_mps2, options.AccelLsb());
    out.push_back(noisy);
    if (biases) biases->push_back(bias);
    if (options.noisy) {
      bias.gyro_rad_s += gaussian3(n.gyro_random_walk * std::sqrt(dt));
      bias.accel_mps2 += gaussian3(n.accel_random_walk * std::sqrt(dt));
    }
  }
  return out;
}

}  // namespace semroad::sensors
