#pragma once

// Factors on points in inverse-depth parameterization (Sec. II-F): a point is the bearing
// b = (x, y, 1) of its first observation in the anchor camera a, at inverse depth rho,
//   P_world = R_world_a (b / rho) + p_world_a.

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/geometry/pinhole_camera.h"

namespace semroad {

template <typename T>
Eigen::Matrix<T, 3, 1> InverseDepthPoint(const T* q_world_anchor,
                                         const T* p_world_anchor,
                                         const Eigen::Vector3d& bearing,
                                         const T* rho) {
  const Eigen::Map<const Eigen::Quaternion<T>> q(q_world_anchor);
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(p_world_anchor);
  return q * (bearing.cast<T>() / rho[0]) + p;
}

/// Eq. 5: an observation p of the point in camera c (not the anchor):
///   r = (p - pi(T_world_c^-1 P_world)) / sigma.
/// Parameter blocks: q_world_anchor (4), p_world_anchor (3), q_world_c (4), p_world_c (3),
/// rho (1). Serves the semantic keypoints (sigma from Table I) and GFTT points (1 px) alike.
class PointReprojectionFactor {
 public:
  PointReprojectionFactor(const Eigen::Vector3d& bearing_anchor,
                          const Eigen::Vector2d& pixel,
                          double sigma_px,
                          const PinholeRadtanCamera& camera)
      : bearing_(bearing_anchor), pixel_(pixel), sqrt_info_(1.0 / sigma_px), camera_(camera) {}

  template <typename T>
  bool operator()(const T* q_world_anchor,
                  const T* p_world_anchor,
                  const T* q_world_cam,
                  const T* p_world_cam,
                  const T* rho,
                  T* residual) const {
    const Eigen::Matrix<T, 3, 1> point_world =
        InverseDepthPoint(q_world_anchor, p_world_anchor, bearing_, rho);
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_world_cam);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(p_world_cam);
    const Eigen::Matrix<T, 3, 1> point_cam = q.conjugate() * (point_world - p);
    return ReprojectionResidual(camera_, point_cam, pixel_, sqrt_info_, residual);
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& bearing_anchor,
                                     const Eigen::Vector2d& pixel,
                                     double sigma_px,
                                     const PinholeRadtanCamera& camera) {
    return new ceres::AutoDiffCostFunction<PointReprojectionFactor, 2, 4, 3, 4, 3, 1>(
        new PointReprojectionFactor(bearing_anchor, pixel, sigma_px, camera));
  }

 private:
  Eigen::Vector3d bearing_;
  Eigen::Vector2d pixel_;
  double sqrt_info_;
  PinholeRadtanCamera camera_;
};

/// Eq. 7, ground points: a point on the ground plane G_c (n, d) of camera c,
///   r = (n^T T_world_c^-1 P_world + d) / sigma,  sigma = 0.4 m.
/// Parameter blocks: G_c (4, PlaneManifold), q_world_c (4), p_world_c (3), q_world_anchor (4),
/// p_world_anchor (3), rho (1). For c = a use GroundAnchorCoplanarFactor (Ceres takes a block
/// once per residual).
class GroundCoplanarFactor {
 public:
  explicit GroundCoplanarFactor(const Eigen::Vector3d& bearing_anchor, double sigma_m = 0.4)
      : bearing_(bearing_anchor), sqrt_info_(1.0 / sigma_m) {}

  template <typename T>
  bool operator()(const T* plane,
                  const T* q_world_cam,
                  const T* p_world_cam,
                  const T* q_world_anchor,
                  const T* p_world_anchor,
                  const T* rho,
                  T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_world_cam);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(p_world_cam);
    const Eigen::Matrix<T, 3, 1> point_cam =
        q.conjugate() * (InverseDepthPoint(q_world_anchor, p_world_anchor, bearing_, rho) - p);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> n(plane);
    residual[0] = (n.dot(point_cam) + plane[3]) * sqrt_info_;
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& bearing_anchor, double sigma_m = 0.4) {
    return new ceres::AutoDiffCostFunction<GroundCoplanarFactor, 1, 4, 4, 3, 4, 3, 1>(
        new GroundCoplanarFactor(bearing_anchor, sigma_m));
  }

 private:
  Eigen::Vector3d bearing_;
  double sqrt_info_;
};

/// Eq. 7 in the anchor's own ground plane: r = (n^T (b / rho) + d) / sigma.
/// Parameter blocks: G_a (4, PlaneManifold), rho (1).
class GroundAnchorCoplanarFactor {
 public:
  explicit GroundAnchorCoplanarFactor(const Eigen::Vector3d& bearing_anchor, double sigma_m = 0.4)
      : bearing_(bearing_anchor), sqrt_info_(1.0 / sigma_m) {}

  template <typename T>
  bool operator()(const T* plane, const T* rho, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> n(plane);
    residual[0] = (n.dot(bearing_.cast<T>() / rho[0]) + plane[3]) * sqrt_info_;
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& bearing_anchor, double sigma_m = 0.4) {
    return new ceres::AutoDiffCostFunction<GroundAnchorCoplanarFactor, 1, 4, 1>(
        new GroundAnchorCoplanarFactor(bearing_anchor, sigma_m));
  }

 private:
  Eigen::Vector3d bearing_;
  double sqrt_info_;
};

/// Eq. 7, pole points: a point of a pole object on its vertical plane
/// V_a(phi, e) = [cos phi, sin phi, 0]^T x + e = 0 (world frame),
///   r = (cos phi X + sin phi Y + e) / sigma,  sigma = 0.4 m.
/// Parameter blocks: V_a (2: phi rad, e m), q_world_anchor (4), p_world_anchor (3), rho (1).
class VerticalCoplanarFactor {
 public:
  explicit VerticalCoplanarFactor(const Eigen::Vector3d& bearing_anchor, double sigma_m = 0.4)
      : bearing_(bearing_anchor), sqrt_info_(1.0 / sigma_m) {}

  template <typename T>
  bool operator()(const T* plane,
                  const T* q_world_anchor,
                  const T* p_world_anchor,
                  const T* rho,
                  T* residual) const {
    using std::cos;
    using std::sin;
    const Eigen::Matrix<T, 3, 1> P =
        InverseDepthPoint(q_world_anchor, p_world_anchor, bearing_, rho);
    residual[0] = (cos(plane[0]) * P.x() + sin(plane[0]) * P.y() + plane[1]) * sqrt_info_;
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& bearing_anchor, double sigma_m = 0.4) {
    return new ceres::AutoDiffCostFunction<VerticalCoplanarFactor, 1, 2, 4, 3, 1>(
        new VerticalCoplanarFactor(bearing_anchor, sigma_m));
  }

 private:
  Eigen::Vector3d bearing_;
  double sqrt_info_;
};

}  // namespace semroad
