#include "core/estimation/imu_preintegration.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/common/check.h"
#include "core/geometry/se3.h"

namespace semroad {

std::string ImuNoise::Check() const {
  if (!(gyro_noise_density > 0.0)) return "gyro_noise_density must be > 0";
  if (!(accel_noise_density > 0.0)) return "accel_noise_density must be > 0";
  return "";
}

Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  const Eigen::Matrix3d S = Skew(phi);
  if (angle < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * S + S * S / 6.0;
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(angle)) / (angle * angle) * S +
         (angle - std::sin(angle)) / (angle * angle * angle) * S * S;
}

ImuPreintegration::ImuPreintegration(const Eigen::Vector3d& gyro_bias_rad_s,
                                     const Eigen::Vector3d& accel_bias_mps2,
                                     const ImuNoise& noise)
    : gyro_bias_(gyro_bias_rad_s), accel_bias_(accel_bias_mps2), noise_(noise) {
  SEMROAD_CHECK(noise.Check().empty()) << noise.Check();
}

void ImuPreintegration::Integrate(const Eigen::Vector3d& gyro_rad_s,
                                  const Eigen::Vector3d& accel_mps2,
                                  double dt) {
  SEMROAD_CHECK(dt > 0.0) << "IMU interval must be positive, got " << dt;
  const Eigen::Vector3d w = gyro_rad_s - gyro_bias_;
  const Eigen::Vector3d a = accel_mps2 - accel_bias_;
  const Eigen::Matrix3d dR_inc = ExpSO3(w * dt);
  const Eigen::Matrix3d Jr = RightJacobianSO3(w * dt);
  const Eigen::Matrix3d Ra_skew = delta_R_ * Skew(a);

  // Error propagation (Forster Eq. 63) with discrete noise sigma_c^2 / dt.
  Eigen::Matrix<double, 9, 9> A = Eigen::Matrix<double, 9, 9>::Identity();
  A.block<3, 3>(0, 0) = dR_inc.transpose();
  A.block<3, 3>(3, 0) = -Ra_skew * dt;
  A.block<3, 3>(6, 0) = -0.5 * Ra_skew * dt * dt;
  A.block<3, 3>(6, 3) = Eigen::Matrix3d::Identity() * dt;
  Eigen::Matrix<double, 9, 3> Bg = Eigen::Matrix<double, 9, 3>::Zero();
  Eigen::Matrix<double, 9, 3> Ba = Eigen::Matrix<double, 9, 3>::Zero();
  Bg.block<3, 3>(0, 0) = Jr * dt;
  Ba.block<3, 3>(3, 0) = delta_R_ * dt;
  Ba.block<3, 3>(6, 0) = 0.5 * delta_R_ * dt * dt;
  const double var_g = noise_.gyro_noise_density * noise_.gyro_noise_density / dt;
  const double var_a = noise_.accel_noise_density * noise_.accel_noise_density / dt;
  covariance_ =
      A * covariance_ * A.transpose() + var_g * Bg * Bg.transpose() + var_a * Ba * Ba.transpose();

  // Bias Jacobians (Forster Appendix B), updated with the rotation before this step.
  dp_dba_ += dv_dba_ * dt - 0.5 * delta_R_ * dt * dt;
  dp_dbg_ += dv_dbg_ * dt - 0.5 * Ra_skew * dR_dbg_ * dt * dt;
  dv_dba_ -= delta_R_ * dt;
  dv_dbg_ -= Ra_skew * dR_dbg_ * dt;
  dR_dbg_ = dR_inc.transpose() * dR_dbg_ - Jr * dt;

  delta_p_ += delta_v_ * dt + 0.5 * delta_R_ * a * dt * dt;
  delta_v_ += delta_R_ * a * dt;
  delta_R_ = delta_R_ * dR_inc;
  dt_s_ += dt;
}

Eigen::Matrix3d ImuPreintegration::DeltaR(const Eigen::Vector3d& gyro_bias) const {
  return delta_R_ * ExpSO3(dR_dbg_ * (gyro_bias - gyro_bias_));
}

Eigen::Vector3d ImuPreintegration::DeltaV(const Eigen::Vector3d& gyro_bias,
                                          const Eigen::Vector3d& accel_bias) const {
  return delta_v_ + dv_dbg_ * (gyro_bias - gyro_bias_) + dv_dba_ * (accel_bias - accel_bias_);
}

Eigen::Vector3d ImuPreintegration::DeltaP(const Eigen::Vector3d& gyro_bias,
                                          const Eigen::Vector3d& accel_bias) const {
  return delta_p_ + dp_dbg_ * (gyro_bias - gyro_bias_) + dp_dba_ * (accel_bias - accel_bias_);
}

Result<ImuPreintegration> PreintegrateImu(const std::vector<ImuMeasurement>& imu,
                                          int64_t t0_ns,
                                          int64_t t1_ns,
                                          const Eigen::Vector3d& gyro_bias_rad_s,
                                          const Eigen::Vector3d& accel_bias_mps2,
                                          const ImuNoise& noise,
                                          double max_gap_s) {
  std::ostringstream why;
  if (t1_ns <= t0_ns) {
    why << "IMU preintegration needs t1 > t0, got " << t0_ns << " and " << t1_ns;
    return Error{why.str()};
  }
  if (imu.empty() || imu.front().t_ns > t0_ns || imu.back().t_ns < t1_ns) {
    why << "IMU samples do not cover [" << t0_ns << ", " << t1_ns << "] ns";
    return Error{why.str()};
  }
  // The sample interpolated at t inside [imu[k], imu[k + 1]].
  const auto at = [&](size_t k, int64_t t) {
    if (imu[k].t_ns == t || k + 1 >= imu.size()) return imu[k];
    const double alpha =
        static_cast<double>(t - imu[k].t_ns) / static_cast<double>(imu[k + 1].t_ns - imu[k].t_ns);
    ImuMeasurement m;
    m.t_ns = t;
    m.gyro_rad_s = (1.0 - alpha) * imu[k].gyro_rad_s + alpha * imu[k + 1].gyro_rad_s;
    m.accel_mps2 = (1.0 - alpha) * imu[k].accel_mps2 + alpha * imu[k + 1].accel_mps2;
    return m;
  };
  // The last sample at or before t0.
  size_t k = static_cast<size_t>(
      std::upper_bound(imu.begin(), imu.end(), t0_ns,
                       [](int64_t t, const ImuMeasurement& m) { return t < m.t_ns; }) -
      imu.begin() - 1);
  ImuPreintegration pre(gyro_bias_rad_s, accel_bias_mps2, noise);
  ImuMeasurement a = at(k, t0_ns);
  while (a.t_ns < t1_ns) {
    const ImuMeasurement b = imu[k + 1].t_ns <= t1_ns ? imu[k + 1] : at(k, t1_ns);
    const double dt = SecondsFromNs(b.t_ns - a.t_ns);
    if (SecondsFromNs(imu[k + 1].t_ns - imu[k].t_ns) > max_gap_s) {
      why << "IMU samples leave a gap of " << SecondsFromNs(imu[k + 1].t_ns - imu[k].t_ns)
          << " s at " << imu[k].t_ns << " ns (more than " << max_gap_s << " s)";
      return Error{why.str()};
    }
    if (dt > 0.0) {
      // The trapezoid rule on the specific force in the frame at the interval's start: the
      // end's force is rotated back by the interval's rotation first, which keeps the rule
      // second-order accurate while the vehicle turns.
      const Eigen::Vector3d gyro = 0.5 * (a.gyro_rad_s + b.gyro_rad_s);
      const Eigen::Vector3d b_accel_in_a =
          ExpSO3((gyro - gyro_bias_rad_s) * dt) * (b.accel_mps2 - accel_bias_mps2) +
          accel_bias_mps2;
      pre.Integrate(gyro, 0.5 * (a.accel_mps2 + b_accel_in_a), dt);
    }
    a = b;
    ++k;
  }
  return pre;
}

}  // namespace semroad
