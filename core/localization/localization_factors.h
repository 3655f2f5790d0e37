#pragma once

// The factors of online localization (Sec. II-I): the map is held fixed, so its points and
// spline control points are constants of the factors, not blocks. States are camera poses in
// the map's frame (q_map_cam, p_map_cam); T_M = (q_world_map, p_world_map) takes them to the
// world the GPS measures.

#include <ceres/autodiff_cost_function.h>
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "core/geometry/catmull_rom.h"
#include "core/geometry/pinhole_camera.h"

namespace semroad {

/// Eq. 5 against a map point: r = (p - pi(T_map_cam^-1 P_map)) / sigma.
/// Parameter blocks: q_map_cam (4), p_map_cam (3).
class MapPointFactor {
 public:
  MapPointFactor(const Eigen::Vector3d& p_map,
                 const Eigen::Vector2d& pixel,
                 double sigma_px,
                 const PinholeRadtanCamera& camera)
      : p_map_(p_map), pixel_(pixel), sqrt_info_(1.0 / sigma_px), camera_(camera) {}

  template <typename T>
  bool operator()(const T* q_map_cam, const T* p_map_cam, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_map_cam);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(p_map_cam);
    return ReprojectionResidual(camera_, Eigen::Matrix<T, 3, 1>(q.conjugate() * (p_map_.cast<T>() - p)),
                                pixel_, sqrt_info_, residual);
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& p_map,
                                     const Eigen::Vector2d& pixel,
                                     double sigma_px,
                                     const PinholeRadtanCamera& camera) {
    return new ceres::AutoDiffCostFunction<MapPointFactor, 2, 4, 3>(
        new MapPointFactor(p_map, pixel, sigma_px, camera));
  }

 private:
  Eigen::Vector3d p_map_;
  Eigen::Vector2d pixel_;
  double sqrt_info_;
  PinholeRadtanCamera camera_;
};

/// Eq. 6 against a map spline: r = (p - pi(T_map_cam^-1 C_b(t))) / sigma, with the association
/// t a block of its own (bounded to the segment by the caller) and the segment's four control
/// points constants. Parameter blocks: q_map_cam (4), p_map_cam (3), t (1).
class MapSplineFactor {
 public:
  MapSplineFactor(const std::array<Eigen::Vector3d, 4>& control,
                  int segment,
                  double tension,
                  const Eigen::Vector2d& pixel,
                  double sigma_px,
                  const PinholeRadtanCamera& camera)
      : control_(control),
        segment_(segment),
        tension_(tension),
        pixel_(pixel),
        sqrt_info_(1.0 / sigma_px),
        camera_(camera) {}

  template <typename T>
  bool operator()(const T* q_map_cam, const T* p_map_cam, const T* t, T* residual) const {
    std::array<Eigen::Matrix<T, 3, 1>, 4> c;
    for (int i = 0; i < 4; ++i) c[i] = control_[i].cast<T>();
    const Eigen::Matrix<T, 3, 1> on_curve = CatmullRomPoint(
        c[0].data(), c[1].data(), c[2].data(), c[3].data(), T(t[0] - double(segment_)), tension_);
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_map_cam);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(p_map_cam);
    return ReprojectionResidual(camera_, Eigen::Matrix<T, 3, 1>(q.conjugate() * (on_curve - p)),
                                pixel_, sqrt_info_, residual);
  }

  static ceres::CostFunction* Create(const std::array<Eigen::Vector3d, 4>& control,
                                     int segment,
                                     double tension,
                                     const Eigen::Vector2d& pixel,
                                     double sigma_px,
                                     const PinholeRadtanCamera& camera) {
    return new ceres::AutoDiffCostFunction<MapSplineFactor, 2, 4, 3, 1>(
        new MapSplineFactor(control, segment, tension, pixel, sigma_px, camera));
  }

 private:
  std::array<Eigen::Vector3d, 4> control_;
  int segment_;
  double tension_;
  Eigen::Vector2d pixel_;
  double sqrt_info_;
  PinholeRadtanCamera camera_;
};

/// The antenna in the world through T_M: T_M (p_map_cam + R_map_cam p_cam_antenna).
template <typename T>
Eigen::Matrix<T, 3, 1> AntennaInWorld(const T* q_world_map,
                                      const T* p_world_map,
                                      const T* q_map_cam,
                                      const T* p_map_cam,
                                      const Eigen::Vector3d& p_cam_antenna) {
  const Eigen::Map<const Eigen::Quaternion<T>> qm(q_world_map), qc(q_map_cam);
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> pm(p_world_map), pc(p_map_cam);
  return qm * (pc + qc * p_cam_antenna.cast<T>()) + pm;
}

/// A consumer GPS fix, the first of a chain: r = L (antenna_world - fix), L^T L = C^-1, C the
/// receiver's covariance (its wandering error's stationary spread).
/// Parameter blocks: q_world_map (4), p_world_map (3), q_map_cam (4), p_map_cam (3).
class MapGnssFactor {
 public:
  MapGnssFactor(const Eigen::Vector3d& p_world_fix,
                const Eigen::Matrix3d& covariance_m2,
                const Eigen::Vector3d& p_cam_antenna)
      : p_world_fix_(p_world_fix),
        sqrt_info_(Eigen::Matrix3d(covariance_m2.inverse()).llt().matrixU()),
        p_cam_antenna_(p_cam_antenna) {}

  template <typename T>
  bool operator()(const T* q_world_map,
                  const T* p_world_map,
                  const T* q_map_cam,
                  const T* p_map_cam,
                  T* residual) const {
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = sqrt_info_.cast<T>() *
        (AntennaInWorld(q_world_map, p_world_map, q_map_cam, p_map_cam, p_cam_antenna_) -
         p_world_fix_.cast<T>());
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& p_world_fix,
                                     const Eigen::Matrix3d& covariance_m2,
                                     const Eigen::Vector3d& p_cam_antenna) {
    return new ceres::AutoDiffCostFunction<MapGnssFactor, 3, 4, 3, 4, 3>(
        new MapGnssFactor(p_world_fix, covariance_m2, p_cam_antenna));
  }

 private:
  Eigen::Vector3d p_world_fix_;
  Eigen::Matrix3d sqrt_info_;
  Eigen::Vector3d p_cam_antenna_;
};

/// A fix after another of its chain: a consumer receiver's error wanders (first-order
/// Gauss-Markov, phi = exp(-dt / tau)) under white scatter, so the two fixes' errors weigh
/// through the innovation, r = L (e_b - phi e_a), L^T L = S^-1 (as FloatGnssFactor, with T_M).
/// Parameter blocks: q_world_map (4), p_world_map (3), then q_map_cam, p_map_cam of the earlier
/// fix's state (4, 3) and of the later one's (4, 3).
class MapGnssChainFactor {
 public:
  MapGnssChainFactor(const Eigen::Vector3d& p_world_fix_a,
                     const Eigen::Vector3d& p_world_fix_b,
                     const Eigen::Matrix3d& innovation_covariance_m2,
                     double phi,
                     const Eigen::Vector3d& p_cam_antenna)
      : p_world_fix_a_(p_world_fix_a),
        p_world_fix_b_(p_world_fix_b),
        sqrt_info_(Eigen::Matrix3d(innovation_covariance_m2.inverse()).llt().matrixU()),
        phi_(phi),
        p_cam_antenna_(p_cam_antenna) {}

  template <typename T>
  bool operator()(const T* q_world_map,
                  const T* p_world_map,
                  const T* q_map_cam_a,
                  const T* p_map_cam_a,
                  const T* q_map_cam_b,
                  const T* p_map_cam_b,
                  T* residual) const {
    const Eigen::Matrix<T, 3, 1> ea =
        AntennaInWorld(q_world_map, p_world_map, q_map_cam_a, p_map_cam_a, p_cam_antenna_) -
        p_world_fix_a_.cast<T>();
    const Eigen::Matrix<T, 3, 1> eb =
        AntennaInWorld(q_world_map, p_world_map, q_map_cam_b, p_map_cam_b, p_cam_antenna_) -
        p_world_fix_b_.cast<T>();
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = sqrt_info_.cast<T>() * (eb - T(phi_) * ea);
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& p_world_fix_a,
                                     const Eigen::Vector3d& p_world_fix_b,
                                     const Eigen::Matrix3d& innovation_covariance_m2,
                                     double phi,
                                     const Eigen::Vector3d& p_cam_antenna) {
    return new ceres::AutoDiffCostFunction<MapGnssChainFactor, 3, 4, 3, 4, 3, 4, 3>(
        new MapGnssChainFactor(p_world_fix_a, p_world_fix_b, innovation_covariance_m2, phi,
                               p_cam_antenna));
  }

 private:
  Eigen::Vector3d p_world_fix_a_, p_world_fix_b_;
  Eigen::Matrix3d sqrt_info_;
  double phi_;
  Eigen::Vector3d p_cam_antenna_;
};

/// A Gaussian prior on a pose and, optionally, a 9-vector (velocity and biases): where a
/// window starts (from GPS or a local search) and T_M's georeference. The rotation's error is
/// the world-frame angle Log(q q0^-1), as EigenQuaternionManifold perturbs.
/// Parameter blocks: q (4), p (3)[, motion (9)]: 6 residuals, or 15 with the motion.
class StatePriorFactor {
 public:
  StatePriorFactor(const Eigen::Quaterniond& q0,
                   const Eigen::Vector3d& p0,
                   const Eigen::Matrix<double, 9, 1>& motion0,
                   const Eigen::Vector3d& rotation_sigma_rad,
                   const Eigen::Vector3d& position_sigma_m,
                   const Eigen::Matrix<double, 9, 1>& motion_sigma)
      : q0_(q0), p0_(p0), motion0_(motion0) {
    inv_sigma_.head<3>() = rotation_sigma_rad.cwiseInverse();
    inv_sigma_.segment<3>(3) = position_sigma_m.cwiseInverse();
    inv_sigma_.tail<9>() = motion_sigma.cwiseInverse();
  }

  template <typename T>
  bool operator()(const T* q, const T* p, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> qq(q);
    const Eigen::Quaternion<T> dq = qq * q0_.conjugate().cast<T>();
    const T wxyz[4] = {dq.w(), dq.x(), dq.y(), dq.z()};
    T angle_axis[3];
    ceres::QuaternionToAngleAxis(wxyz, angle_axis);
    for (int i = 0; i < 3; ++i) {
      residual[i] = angle_axis[i] * inv_sigma_[i];
      residual[3 + i] = (p[i] - p0_[i]) * inv_sigma_[3 + i];
    }
    return true;
  }
  template <typename T>
  bool operator()(const T* q, const T* p, const T* motion, T* residual) const {
    (*this)(q, p, residual);
    for (int i = 0; i < 9; ++i) residual[6 + i] = (motion[i] - motion0_[i]) * inv_sigma_[6 + i];
    return true;
  }

 private:
  Eigen::Quaterniond q0_;
  Eigen::Vector3d p0_;
  Eigen::Matrix<double, 9, 1> motion0_;
  Eigen::Matrix<double, 15, 1> inv_sigma_;
};

}  // namespace semroad
