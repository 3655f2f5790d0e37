#pragma once

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/geometry/catmull_rom.h"
#include "core/geometry/pinhole_camera.h"

namespace semroad {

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
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_world_cam);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(p_world_cam);
    const Eigen::Matrix<T, 3, 1> point_world =
        CatmullRomPoint(c0, c1, c2, c3, T(t[0] - double(segment_)), tension_);
    const Eigen::Matrix<T, 3, 1> point_cam = q.conjugate() * (point_world - p);
    return ReprojectionResidual(camera_, point_cam, pixel_, sqrt_info_, residual);
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& pixel,
                                     double sigma_px,
                                     int segment,
                                     double tension,
                                     const PinholeRadtanCamera& camera) {
    return new ceres::AutoDiffCostFunction<SplineObservationFactor, 2, 4, 3, 3, 3, 3, 3, 1>(
        new SplineObservationFactor(pixel, sigma_px, segment, tension, camera));
  }

 private:
  Eigen::Vector2d pixel_;
  double sqrt_info_;
  int segment_;
  double tension_;
  PinholeRadtanCamera camera_;
};

}  // namespace semroad
