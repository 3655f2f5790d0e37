#pragma once

// On-manifold IMU preintegration (Forster et al., "On-Manifold Preintegration for Real-Time
// Visual-Inertial Odometry", T-RO 2017): the rotation, velocity and position increments between
// two times in the IMU frame of the first, independent of the states at either end, with their
// covariance and their first-order Jacobians with respect to the biases so that a change of bias
// estimate does not need a re-integration.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/io/messages.h"

namespace semroad {

/// White measurement noise of the IMU as continuous densities (Kalibr's sensor.yaml).
struct ImuNoise {
  double gyro_noise_density = 2.44e-4;   // rad/s/sqrt(Hz)
  double accel_noise_density = 1.72e-3;  // m/s^2/sqrt(Hz)
  std::string Check() const;
};

/// The increments of Forster et al. Eq. 33 between t_i and t_j, in the IMU frame at t_i:
///   R_j = R_i dR,  v_j = v_i + g dt + R_i dv,  p_j = p_i + v_i dt + g dt^2 / 2 + R_i dp.
class ImuPreintegration {
 public:
  ImuPreintegration(const Eigen::Vector3d& gyro_bias_rad_s,
                    const Eigen::Vector3d& accel_bias_mps2,
                    const ImuNoise& noise);

  /// Adds one interval of `dt_s` with constant rate and specific force (already in the IMU
  /// frame, biases not removed).
  void Integrate(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_mps2, double dt_s);

  double dt_s() const { return dt_s_; }
  const Eigen::Matrix3d& delta_R() const { return delta_R_; }
  const Eigen::Vector3d& delta_v() const { return delta_v_; }
  const Eigen::Vector3d& delta_p() const { return delta_p_; }
  /// Covariance of the increments' errors, order (rotation, velocity, position).
  const Eigen::Matrix<double, 9, 9>& covariance() const { return covariance_; }
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }

  /// The increments corrected to first order for other biases (Forster Eq. 44).
  Eigen::Matrix3d DeltaR(const Eigen::Vector3d& gyro_bias) const;
  Eigen::Vector3d DeltaV(const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias) const;
  Eigen::Vector3d DeltaP(const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias) const;

  // Jacobians of the increments with respect to the biases at the linearization point.
  const Eigen::Matrix3d& dR_dbg() const { return dR_dbg_; }
  const Eigen::Matrix3d& dv_dbg() const { return dv_dbg_; }
  const Eigen::Matrix3d& dv_dba() const { return dv_dba_; }
  const Eigen::Matrix3d& dp_dbg() const { return dp_dbg_; }
  const Eigen::Matrix3d& dp_dba() const { return dp_dba_; }

 private:
  Eigen::Vector3d gyro_bias_, accel_bias_;
  ImuNoise noise_;
  double dt_s_ = 0.0;
  Eigen::Matrix3d delta_R_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d delta_v_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d delta_p_ = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 9, 9> covariance_ = Eigen::Matrix<double, 9, 9>::Zero();
  Eigen::Matrix3d dR_dbg_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dv_dbg_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dv_dba_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dp_dbg_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dp_dba_ = Eigen::Matrix3d::Zero();
};

/// Preintegrates the samples of `imu` (sorted by time) over [t0_ns, t1_ns]. Each interval
/// between samples uses the mean of its two ends (the specific force compared in one frame);
/// the partial intervals at t0 and t1 use the samples interpolated there. Fails when the samples do
/// not cover [t0, t1] or leave a gap longer than `max_gap_s`.
Result<ImuPreintegration> PreintegrateImu(const std::vector<ImuMeasurement>& imu,
                                          int64_t t0_ns,
                                          int64_t t1_ns,
                                          const Eigen::Vector3d& gyro_bias_rad_s,
                                          const Eigen::Vector3d& accel_bias_mps2,
                                          const ImuNoise& noise,
                                          double max_gap_s = 0.05);

/// The right Jacobian of SO(3) (Forster Eq. 8): Exp(phi + dphi) ~ Exp(phi) Exp(Jr(phi) dphi).
Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& phi);

}  // namespace semroad
