#pragma once

#include <ceres/cost_function.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace semroad {

/// A GNSS fix of the antenna (Sec. II-F): the antenna's position from the camera pose and the
/// lever arm p_cam_antenna, against the fix in the world (ENU) frame, weighted by the
/// receiver's covariance:
///   r = L (p_world_cam + R_world_cam p_cam_antenna - p_fix),  L^T L = covariance^-1.
/// Parameter blocks: q_world_cam (4, EigenQuaternionManifold), p_world_cam (3).
class GnssFactor {
 public:
  GnssFactor(const Eigen::Vector3d& p_world_fix,
             const Eigen::Matrix3d& covariance_m2,
             const Eigen::Vector3d& p_cam_antenna)
      : p_world_fix_(p_world_fix),
        sqrt_info_(Eigen::Matrix3d(covariance_m2.inverse()).llt().matrixU()),
        p_cam_antenna_(p_cam_antenna) {}

  template <typename T>
  bool operator()(const T* q_world_cam, const T* p_world_cam, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_world_cam);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(p_world_cam);
    const Eigen::Matrix<T, 3, 1> antenna = p + q * p_cam_antenna_.cast<T>();
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = sqrt_info_.cast<T>() * (antenna - p_world_fix_.cast<T>());
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& p_world_fix,
                                     const Eigen::Matrix3d& covariance_m2,
                                     const Eigen::Vector3d& p_cam_antenna);

 private:
  Eigen::Vector3d p_world_fix_;
  Eigen::Matrix3d sqrt_info_;
  Eigen::Vector3d p_cam_antenna_;
};

}  // namespace semroad
