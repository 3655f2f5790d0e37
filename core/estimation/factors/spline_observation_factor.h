#pragma once

#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/geometry/catmull_rom.h"
#include "core/geometry/pinhole_camera.h"

namespace semroad {

/// The curve point C_b(t) of segment `segment` in the camera T_world_cam, T_c^-1 C_b(t).
template <typename T>
Eigen::Matrix<T, 3, 1> CurvePointInCamera(const T* q_world_cam,
                                          const T* p_world_cam,
                                          const T* c0,
                                          const T* c1,
                                          const T* c2,
                                          const T* c3,
                                          const T* t,
                                          int segment,
                                          double tension) {
  const Eigen::Map<const Eigen::Quaternion<T>> q(q_world_cam);
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(p_world_cam);
  return q.conjugate() * (CatmullRomPoint(c0, c1, c2, c3, T(t[0] - double(segment)), tension) - p);
}

/// The spline observation factor of Eq. 6 (Sec. II-F): a detected lane pixel p against the
/// projection of the lane curve's point C_b(t) into the camera, with the association t a variable
/// of the problem (kept within the spline's segment k by bounds the caller sets):
///   r = sqrt_info * (p - pi(T_world_cam^-1 C_b(t))).
/// Parameter blocks: q_world_cam (Eigen quaternion x y z w, with ceres::EigenQuaternionManifold),
/// p_world_cam (3), the segment's control points C_k-1, C_k, C_k+1, C_k+2 (3 each), t (1).
class SplineObservationFactor {
 public:
  SplineObservationFactor(const Eigen::Vector2d& pixel,
                          double sigma_px,
                          int segment,
                          double tension,
                          const PinholeRadtanCamera& camera)
      : pixel_(pixel),
        sqrt_info_(1.0 / sigma_px),
        segment_(segment),
        tension_(tension),
        camera_(camera) {}

  template <typename T>
  bool operator()(const T* q_world_cam,
                  const T* p_world_cam,
                  const T* c0,
                  const T* c1,
                  const T* c2,
                  const T* c3,
                  const T* t,
                  T* residual) const {
    const Eigen::Matrix<T, 3, 1> point_cam =
        CurvePointInCamera(q_world_cam, p_world_cam, c0, c1, c2, c3, t, segment_, tension_);
    return ReprojectionResidual(camera_, point_cam, pixel_, sqrt_info_, residual);
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& pixel,
                                     double sigma_px,
                                     int segment,
                                     double tension,
                                     const PinholeRadtanCamera& camera);

 private:
  Eigen::Vector2d pixel_;
  double sqrt_info_;
  int segment_;
  double tension_;
  PinholeRadtanCamera camera_;
};

/// Eq. 7 for a lane sample: the curve point it is associated with lies on the ground plane G of
/// the keyframe that saw it, r = (n^T T_c^-1 C_b(t) + d) / sigma.
/// Parameter blocks: G (4, PlaneManifold), q_world_cam (4), p_world_cam (3), the segment's control
/// points C_k-1 .. C_k+2 (3 each), t (1).
class SplineCoplanarFactor {
 public:
  SplineCoplanarFactor(int segment, double tension, double sigma_m)
      : segment_(segment), tension_(tension), sqrt_info_(1.0 / sigma_m) {}

  template <typename T>
  bool operator()(const T* plane,
                  const T* q_world_cam,
                  const T* p_world_cam,
                  const T* c0,
                  const T* c1,
                  const T* c2,
                  const T* c3,
                  const T* t,
                  T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_world_cam);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(p_world_cam);
    const Eigen::Matrix<T, 3, 1> point_cam =
        q.conjugate() * (CatmullRomPoint(c0, c1, c2, c3, T(t[0] - double(segment_)), tension_) - p);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> n(plane);
    residual[0] = (n.dot(point_cam) + plane[3]) * sqrt_info_;
    return true;
  }

  static ceres::CostFunction* Create(int segment, double tension, double sigma_m);

 private:
  int segment_;
  double tension_;
  double sqrt_info_;
};

}  // namespace semroad
