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

/// A float fix after another of the same float episode. A float solution's error wanders
/// slowly (its ambiguities converge over tens of seconds): modelled as first-order Gauss-Markov
/// with time constant tau, e_b = phi e_a + w, phi = exp(-dt / tau), w ~ N(0, (1 - phi^2) C_b),
/// the two fixes' errors e = antenna - p_fix weigh through the innovation w:
///   r = L (e_b - phi e_a),  L^T L = ((1 - phi^2) C_b)^-1.
/// An episode's first fix is a GnssFactor (its stationary covariance); the chain of these after
/// it is then the whole episode's joint Gaussian, whose information is tridiagonal in time.
/// Parameter blocks: q_world_cam and p_world_cam of the earlier fix's keyframe (4, 3), then of
/// the later one's (4, 3).
class FloatGnssFactor {
 public:
  FloatGnssFactor(const Eigen::Vector3d& p_world_fix_a,
                  const Eigen::Vector3d& p_world_fix_b,
                  const Eigen::Matrix3d& covariance_b_m2,
                  double phi,
                  const Eigen::Vector3d& p_cam_antenna)
      : p_world_fix_a_(p_world_fix_a),
        p_world_fix_b_(p_world_fix_b),
        sqrt_info_(
            Eigen::Matrix3d(((1.0 - phi * phi) * covariance_b_m2).inverse()).llt().matrixU()),
        phi_(phi),
        p_cam_antenna_(p_cam_antenna) {}

  template <typename T>
  bool operator()(const T* q_world_cam_a,
                  const T* p_world_cam_a,
                  const T* q_world_cam_b,
                  const T* p_world_cam_b,
                  T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> qa(q_world_cam_a), qb(q_world_cam_b);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> pa(p_world_cam_a), pb(p_world_cam_b);
    const Eigen::Matrix<T, 3, 1> ea = pa + qa * p_cam_antenna_.cast<T>() - p_world_fix_a_.cast<T>();
    const Eigen::Matrix<T, 3, 1> eb = pb + qb * p_cam_antenna_.cast<T>() - p_world_fix_b_.cast<T>();
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = sqrt_info_.cast<T>() * (eb - T(phi_) * ea);
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& p_world_fix_a,
                                     const Eigen::Vector3d& p_world_fix_b,
                                     const Eigen::Matrix3d& covariance_b_m2,
                                     double phi,
                                     const Eigen::Vector3d& p_cam_antenna);

 private:
  Eigen::Vector3d p_world_fix_a_, p_world_fix_b_;
  Eigen::Matrix3d sqrt_info_;
  double phi_;
  Eigen::Vector3d p_cam_antenna_;
};

}  // namespace semroad
