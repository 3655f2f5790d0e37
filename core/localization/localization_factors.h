#pragma once

// The factors of online localization (Sec. II-I): the map is held fixed, so its points and
// spline control points are constants of the factors, not blocks. States are camera poses in
// the map's frame (q_map_cam, p_map_cam); T_M = (q_world_map, p_world_map) takes them to the
// world the GPS measures.

#include <ceres/autodiff_cost_function.h>
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <limits>
#include <vector>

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
    return ReprojectionResidual(camera_,
                                Eigen::Matrix<T, 3, 1>(q.conjugate() * (p_map_.cast<T>() - p)),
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

/// Eq. 6 against a map spline with the association t eliminated (variable projection: the map
/// is fixed, so t is the minimizer of the pixel distance at each evaluation), as the distance
/// from the pixel to the projected curve across it,
///   r = n^T (p - pi(T_map_cam^-1 C_b(t*))) / sigma,
/// n the image normal of the curve at t*, t* found over a few segments around the association
/// (coarse samples, then Gauss-Newton on the scalar). The along-curve part of the offset, which
/// t absorbs, is no information about the pose; at t* the residual's pose derivative is the
/// joint problem's. A window then holds no association blocks.
/// Parameter blocks: q_map_cam (4), p_map_cam (3).
class MapSplineFactor {
 public:
  /// `control`: the control points C_k-1 .. C_k+n+1 of n consecutive segments.
  MapSplineFactor(std::vector<Eigen::Vector3d> control,
                  double tension,
                  const Eigen::Vector2d& pixel,
                  double sigma_px,
                  const PinholeRadtanCamera& camera)
      : control_(std::move(control)),
        tension_(tension),
        pixel_(pixel),
        sqrt_info_(1.0 / sigma_px),
        camera_(camera) {}

  template <typename T>
  bool operator()(const T* q_map_cam, const T* p_map_cam, T* residual) const {
    double q[4], p[3];
    for (int i = 0; i < 4; ++i) q[i] = Scalar(q_map_cam[i]);
    for (int i = 0; i < 3; ++i) p[i] = Scalar(p_map_cam[i]);
    double t = 0.0;
    Eigen::Vector2d normal;
    if (!Closest(q, p, &t, &normal)) return false;
    const int k = std::min(static_cast<int>(t), Segments() - 1);
    std::array<Eigen::Matrix<T, 3, 1>, 4> c;
    for (int i = 0; i < 4; ++i) c[i] = control_[k + i].template cast<T>();
    const Eigen::Matrix<T, 3, 1> on_curve =
        CatmullRomPoint(c[0].data(), c[1].data(), c[2].data(), c[3].data(), T(t - k), tension_);
    const Eigen::Map<const Eigen::Quaternion<T>> qq(q_map_cam);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> pp(p_map_cam);
    T r[2];
    if (!ReprojectionResidual(camera_, Eigen::Matrix<T, 3, 1>(qq.conjugate() * (on_curve - pp)),
                              pixel_, sqrt_info_, r))
      return false;
    residual[0] = normal.x() * r[0] + normal.y() * r[1];
    return true;
  }

  static ceres::CostFunction* Create(std::vector<Eigen::Vector3d> control,
                                     double tension,
                                     const Eigen::Vector2d& pixel,
                                     double sigma_px,
                                     const PinholeRadtanCamera& camera) {
    return new ceres::AutoDiffCostFunction<MapSplineFactor, 1, 4, 3>(
        new MapSplineFactor(std::move(control), tension, pixel, sigma_px, camera));
  }

 private:
  static double Scalar(double v) { return v; }
  template <typename J>
  static double Scalar(const J& j) {
    return j.a;
  }
  int Segments() const { return static_cast<int>(control_.size()) - 3; }

  // The pixel of the curve at t in [0, Segments()] (segment floor(t)); false behind the camera.
  bool PixelAt(const Eigen::Quaterniond& R,
               const Eigen::Vector3d& p,
               double t,
               Eigen::Vector2d* px) const {
    const int k = std::clamp(static_cast<int>(t), 0, Segments() - 1);
    const Eigen::Vector3d c =
        CatmullRomPoint(control_[k].data(), control_[k + 1].data(), control_[k + 2].data(),
                        control_[k + 3].data(), t - k, tension_);
    return ProjectRadtan(camera_, Eigen::Vector3d(R.conjugate() * (c - p)), px);
  }

  // t* nearest the pixel in the image: the best of 8 samples per segment, then Gauss-Newton on
  // the squared distance within the segments; and the curve's unit normal in the image there.
  bool Closest(const double* q, const double* p_cam, double* t, Eigen::Vector2d* normal) const {
    const Eigen::Quaterniond R = Eigen::Map<const Eigen::Quaterniond>(q);
    const Eigen::Vector3d p = Eigen::Map<const Eigen::Vector3d>(p_cam);
    const double t_max = Segments();
    double best_t = -1.0, best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 8 * Segments(); ++i) {
      Eigen::Vector2d px;
      if (PixelAt(R, p, i / 8.0, &px) && (px - pixel_).squaredNorm() < best) {
        best = (px - pixel_).squaredNorm();
        best_t = i / 8.0;
      }
    }
    if (best_t < 0.0) return false;
    constexpr double kH = 1e-4;
    Eigen::Vector2d tangent = Eigen::Vector2d::UnitX();
    for (int iteration = 0; iteration < 5; ++iteration) {
      Eigen::Vector2d a, b, m;
      const double t0 = std::max(best_t - kH, 0.0), t1 = std::min(best_t + kH, t_max);
      if (!PixelAt(R, p, t0, &a) || !PixelAt(R, p, t1, &b) || !PixelAt(R, p, best_t, &m)) break;
      const Eigen::Vector2d d = (b - a) / (t1 - t0);
      if (d.squaredNorm() < 1e-12) break;
      tangent = d;
      best_t = std::clamp(best_t + d.dot(pixel_ - m) / d.squaredNorm(), 0.0, t_max);
    }
    *t = best_t;
    *normal = Eigen::Vector2d(-tangent.y(), tangent.x()).normalized();
    return true;
  }

  std::vector<Eigen::Vector3d> control_;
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

/// A car does not slide sideways or lift off (the nonholonomic constraint of land-vehicle
/// navigation): the IMU's velocity in the body frame (x forward, z up) has no y or z part, within
/// sigma (tyre slip and suspension). With the GPS's velocity it makes the yaw observable off the
/// map, where the fixes alone leave a heading error that turns the IMU's motion sideways.
/// r = (v_body.y, v_body.z) / sigma. Parameter blocks: q_map_cam (4), motion (9: v_map_imu first).
class NonholonomicFactor {
 public:
  NonholonomicFactor(const Eigen::Matrix3d& R_cam_body, double sigma_mps)
      : R_cam_body_(R_cam_body), sigma_mps_(sigma_mps) {}

  template <typename T>
  bool operator()(const T* q_map_cam, const T* motion, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_map_cam);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> v_map(motion);
    const Eigen::Matrix<T, 3, 1> v_body =
        R_cam_body_.transpose().cast<T>() * (q.conjugate() * v_map);
    residual[0] = v_body.y() / T(sigma_mps_);
    residual[1] = v_body.z() / T(sigma_mps_);
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Matrix3d& R_cam_body, double sigma_mps) {
    return new ceres::AutoDiffCostFunction<NonholonomicFactor, 2, 4, 9>(
        new NonholonomicFactor(R_cam_body, sigma_mps));
  }

 private:
  Eigen::Matrix3d R_cam_body_;
  double sigma_mps_;
};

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
