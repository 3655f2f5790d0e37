#pragma once

#include <ceres/cost_function.h>
#include <ceres/rotation.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/estimation/imu_preintegration.h"
#include "core/geometry/se3.h"

namespace semroad {

/// The IMU preintegration factor between keyframes i and j (Forster et al. Eq. 45, with the
/// first-order bias correction of Eq. 44), on camera poses: the IMU frame is T_world_cam T_cam_imu.
///   r_R = Log(dR(bg_i)^T R_i^T R_j)
///   r_v = R_i^T (v_j - v_i - g dt) - dv(bg_i, ba_i)
///   r_p = R_i^T (p_j - p_i - v_i dt - g dt^2 / 2) - dp(bg_i, ba_i)
///   r_bg = bg_j - bg_i,  r_ba = ba_j - ba_i   (the biases' random walk over dt)
/// with R, p, v of the IMU frame in the world. The first nine are weighted by the
/// preintegration's covariance, the last six by the random walk densities.
/// Parameter blocks: q_world_cam_i (4), p_world_cam_i (3), motion_i (9: v_world_imu, gyro bias,
/// accel bias), q_world_cam_j (4), p_world_cam_j (3), motion_j (9).
class ImuFactor {
 public:
  ImuFactor(const ImuPreintegration& pre,
            const Eigen::Vector3d& g_world,
            const SE3& T_cam_imu,
            double gyro_random_walk,
            double accel_random_walk)
      : pre_(pre), g_world_(g_world), T_cam_imu_(T_cam_imu) {
    const Eigen::Matrix<double, 9, 9> info = pre.covariance().inverse();
    sqrt_info_.setZero();
    sqrt_info_.topLeftCorner<9, 9>() = info.llt().matrixU();
    const double dt = pre.dt_s();
    sqrt_info_.block<3, 3>(9, 9) = Eigen::Matrix3d::Identity() / (gyro_random_walk * std::sqrt(dt));
    sqrt_info_.block<3, 3>(12, 12) =
        Eigen::Matrix3d::Identity() / (accel_random_walk * std::sqrt(dt));
  }

  template <typename T>
  bool operator()(const T* q_world_cam_i,
                  const T* p_world_cam_i,
                  const T* motion_i,
                  const T* q_world_cam_j,
                  const T* p_world_cam_j,
                  const T* motion_j,
                  T* residual) const {
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    using Quat = Eigen::Quaternion<T>;
    const Quat q_cam_imu(T_cam_imu_.linear().cast<T>());
    const Vec3 p_cam_imu = T_cam_imu_.translation().cast<T>();
    const Quat q_ci(q_world_cam_i), q_cj(q_world_cam_j);
    const Quat q_i = q_ci * q_cam_imu, q_j = q_cj * q_cam_imu;
    const Vec3 p_i = Eigen::Map<const Vec3>(p_world_cam_i) + q_ci * p_cam_imu;
    const Vec3 p_j = Eigen::Map<const Vec3>(p_world_cam_j) + q_cj * p_cam_imu;
    const Eigen::Map<const Vec3> v_i(motion_i), bg_i(motion_i + 3), ba_i(motion_i + 6);
    const Eigen::Map<const Vec3> v_j(motion_j), bg_j(motion_j + 3), ba_j(motion_j + 6);

    const Vec3 dbg = bg_i - pre_.gyro_bias().cast<T>();
    const Vec3 dba = ba_i - pre_.accel_bias().cast<T>();
    const Vec3 correction = pre_.dR_dbg().cast<T>() * dbg;
    T dq_wxyz[4];
    ceres::AngleAxisToQuaternion(correction.data(), dq_wxyz);
    const Quat delta_q =
        Quat(pre_.delta_R().cast<T>()) * Quat(dq_wxyz[0], dq_wxyz[1], dq_wxyz[2], dq_wxyz[3]);
    const Vec3 delta_v =
        pre_.delta_v().cast<T>() + pre_.dv_dbg().cast<T>() * dbg + pre_.dv_dba().cast<T>() * dba;
    const Vec3 delta_p =
        pre_.delta_p().cast<T>() + pre_.dp_dbg().cast<T>() * dbg + pre_.dp_dba().cast<T>() * dba;

    const T dt(pre_.dt_s());
    const Vec3 g = g_world_.cast<T>();
    const Quat q_err = delta_q.conjugate() * q_i.conjugate() * q_j;
    const T err_wxyz[4] = {q_err.w(), q_err.x(), q_err.y(), q_err.z()};
    Eigen::Matrix<T, 15, 1> r;
    ceres::QuaternionToAngleAxis(err_wxyz, r.data());
    r.template segment<3>(3) = q_i.conjugate() * (v_j - v_i - g * dt) - delta_v;
    r.template segment<3>(6) =
        q_i.conjugate() * (p_j - p_i - v_i * dt - T(0.5) * g * dt * dt) - delta_p;
    r.template segment<3>(9) = bg_j - bg_i;
    r.template segment<3>(12) = ba_j - ba_i;
    Eigen::Map<Eigen::Matrix<T, 15, 1>> whitened(residual);
    whitened = sqrt_info_.cast<T>() * r;
    return true;
  }

  static ceres::CostFunction* Create(const ImuPreintegration& pre,
                                     const Eigen::Vector3d& g_world,
                                     const SE3& T_cam_imu,
                                     double gyro_random_walk,
                                     double accel_random_walk);

 private:
  ImuPreintegration pre_;
  Eigen::Vector3d g_world_;
  SE3 T_cam_imu_;
  Eigen::Matrix<double, 15, 15> sqrt_info_;
};

/// The turn-on biases' prior: the IMU's datasheet bounds its zero-rate and zero-g offsets, and
/// without that bound a drive with little turning leaves the accelerometer bias and the tilt
/// free to trade (a body-y bias reads as roll):
///   r = (bg / sigma_g, ba / sigma_a).
/// Parameter block: motion (9: v_world_imu, gyro bias, accel bias).
class TurnOnBiasPrior {
 public:
  TurnOnBiasPrior(double gyro_sigma, double accel_sigma)
      : gyro_sigma_(gyro_sigma), accel_sigma_(accel_sigma) {}

  template <typename T>
  bool operator()(const T* motion, T* residual) const {
    for (int i = 0; i < 3; ++i) {
      residual[i] = motion[3 + i] / gyro_sigma_;
      residual[3 + i] = motion[6 + i] / accel_sigma_;
    }
    return true;
  }

  static ceres::CostFunction* Create(double gyro_sigma, double accel_sigma);

 private:
  double gyro_sigma_, accel_sigma_;
};

}  // namespace semroad
