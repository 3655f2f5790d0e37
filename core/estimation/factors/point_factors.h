#pragma once

// Factors on points in inverse-depth parameterization (Sec. II-F; Civera et al., "Inverse Depth
// Parametrization for Monocular SLAM", T-RO 2008): a point is the block (x, y, rho) in its
// anchor camera a, the bearing (x, y, 1) on the normalized image plane at inverse depth rho,
//   P_a = (x, y, 1) / rho,   P_world = R_world_a P_a + p_world_a.
// The bearing is estimated with the depth, so the anchor's own pixel is a measurement like any
// other (AnchorReprojectionFactor) rather than a constant.

#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "core/geometry/pinhole_camera.h"

namespace semroad {

/// The point in its anchor camera's frame.
template <typename T>
Eigen::Matrix<T, 3, 1> PointInAnchor(const T* point) {
  return Eigen::Matrix<T, 3, 1>(point[0], point[1], T(1.0)) / point[2];
}

template <typename T>
Eigen::Matrix<T, 3, 1> InverseDepthPoint(const T* q_world_anchor,
                                         const T* p_world_anchor,
                                         const T* point) {
  const Eigen::Map<const Eigen::Quaternion<T>> q(q_world_anchor);
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(p_world_anchor);
  return q * PointInAnchor(point) + p;
}

template <typename T>
Eigen::Matrix<T, 3, 1> WorldToCamera(const T* q_world_cam,
                                     const T* p_world_cam,
                                     const Eigen::Matrix<T, 3, 1>& point_world) {
  const Eigen::Map<const Eigen::Quaternion<T>> q(q_world_cam);
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(p_world_cam);
  return q.conjugate() * (point_world - p);
}

/// Eq. 5: an observation p of the point in camera c (not the anchor):
///   r = (p - pi(T_world_c^-1 P_world)) / sigma.
/// Parameter blocks: q_world_anchor (4), p_world_anchor (3), q_world_c (4), p_world_c (3),
/// point (3: x, y, rho). Serves the semantic keypoints (sigma from Table I) and GFTT points
/// (1 px) alike.
class PointReprojectionFactor {
 public:
  PointReprojectionFactor(const Eigen::Vector2d& pixel,
                          double sigma_px,
                          const PinholeRadtanCamera& camera)
      : pixel_(pixel), sqrt_info_(1.0 / sigma_px), camera_(camera) {}

  template <typename T>
  bool operator()(const T* q_world_anchor,
                  const T* p_world_anchor,
                  const T* q_world_cam,
                  const T* p_world_cam,
                  const T* point,
                  T* residual) const {
    const Eigen::Matrix<T, 3, 1> point_cam = WorldToCamera(
        q_world_cam, p_world_cam, InverseDepthPoint(q_world_anchor, p_world_anchor, point));
    return ReprojectionResidual(camera_, point_cam, pixel_, sqrt_info_, residual);
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& pixel,
                                     double sigma_px,
                                     const PinholeRadtanCamera& camera);

 private:
  Eigen::Vector2d pixel_;
  double sqrt_info_;
  PinholeRadtanCamera camera_;
};

/// Eq. 5 in the anchor camera itself: r = (p - pi((x, y, 1))) / sigma (the depth drops out).
/// Parameter block: point (3).
class AnchorReprojectionFactor {
 public:
  AnchorReprojectionFactor(const Eigen::Vector2d& pixel,
                           double sigma_px,
                           const PinholeRadtanCamera& camera)
      : pixel_(pixel), sqrt_info_(1.0 / sigma_px), camera_(camera) {}

  template <typename T>
  bool operator()(const T* point, T* residual) const {
    return ReprojectionResidual(camera_, PointInAnchor(point), pixel_, sqrt_info_, residual);
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& pixel,
                                     double sigma_px,
                                     const PinholeRadtanCamera& camera);

 private:
  Eigen::Vector2d pixel_;
  double sqrt_info_;
  PinholeRadtanCamera camera_;
};

/// Eq. 7, ground points: a point on the ground plane G_c (n, d) of camera c,
///   r = (n^T T_world_c^-1 P_world + d) / sigma,  sigma = 0.4 m.
/// Parameter blocks: G_c (4, PlaneManifold), q_world_c (4), p_world_c (3), q_world_anchor (4),
/// p_world_anchor (3), point (3). For c = a use GroundAnchorCoplanarFactor (Ceres takes a block
/// once per residual).
class GroundCoplanarFactor {
 public:
  explicit GroundCoplanarFactor(double sigma_m = 0.4) : sqrt_info_(1.0 / sigma_m) {}

  template <typename T>
  bool operator()(const T* plane,
                  const T* q_world_cam,
                  const T* p_world_cam,
                  const T* q_world_anchor,
                  const T* p_world_anchor,
                  const T* point,
                  T* residual) const {
    const Eigen::Matrix<T, 3, 1> point_cam = WorldToCamera(
        q_world_cam, p_world_cam, InverseDepthPoint(q_world_anchor, p_world_anchor, point));
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> n(plane);
    residual[0] = (n.dot(point_cam) + plane[3]) * sqrt_info_;
    return true;
  }

  static ceres::CostFunction* Create(double sigma_m = 0.4);

 private:
  double sqrt_info_;
};

/// Eq. 7 in the anchor's own ground plane: r = (n^T P_a + d) / sigma.
/// Parameter blocks: G_a (4, PlaneManifold), point (3).
class GroundAnchorCoplanarFactor {
 public:
  explicit GroundAnchorCoplanarFactor(double sigma_m = 0.4) : sqrt_info_(1.0 / sigma_m) {}

  template <typename T>
  bool operator()(const T* plane, const T* point, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> n(plane);
    residual[0] = (n.dot(PointInAnchor(point)) + plane[3]) * sqrt_info_;
    return true;
  }

  static ceres::CostFunction* Create(double sigma_m = 0.4);

 private:
  double sqrt_info_;
};

/// The car stands on the road: the road point under the camera (from the extrinsics, the body
/// frame's z = 0) lies on the camera's ground plane G_c (n, d),
///   r = (n^T p_c + d) / sigma.
/// Not in the paper. The ground points ahead place G_c where they are, 3-20 m off; this holds it
/// at the car, where the lanes beside the car take their height from it (LaneFactorOptions).
/// Parameter block: G_c (4, PlaneManifold).
class RoadContactFactor {
 public:
  RoadContactFactor(const Eigen::Vector3d& road_under_camera, double sigma_m)
      : road_(road_under_camera), sqrt_info_(1.0 / sigma_m) {}

  template <typename T>
  bool operator()(const T* plane, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> n(plane);
    residual[0] = (n.dot(road_.cast<T>()) + plane[3]) * sqrt_info_;
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& road_under_camera, double sigma_m);

 private:
  Eigen::Vector3d road_;
  double sqrt_info_;
};

/// The car stands on the road: across the drive, its ground plane G_c (n, d) is level in the
/// body frame, the normal without a component along the body's lateral axis y_c (in the camera
/// frame),
///   r = (n^T y_c) / sigma   (the roll between road and body, radians).
/// Not in the paper. The points that tilt a plane across the road lie within a lane's width of
/// the car, and a line two lanes off takes its height from that tilt (LaneFactorOptions): 0.2 deg
/// is 2 cm at 6 m, and 8 cm across the paint seen from 1.5 m up. The body's roll comes from the
/// GNSS-inertial trajectory. A real car also rolls on its springs, about 5 deg per g of lateral
/// acceleration; the simulator's body follows the road's crossfall exactly.
/// Parameter block: G_c (4, PlaneManifold).
class RoadLevelAcrossFactor {
 public:
  RoadLevelAcrossFactor(const Eigen::Vector3d& body_lateral_in_camera, double sigma_rad)
      : lateral_(body_lateral_in_camera.normalized()), sqrt_info_(1.0 / sigma_rad) {}

  template <typename T>
  bool operator()(const T* plane, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> n(plane);
    residual[0] = n.dot(lateral_.cast<T>()) * sqrt_info_;
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& body_lateral_in_camera,
                                     double sigma_rad);

 private:
  Eigen::Vector3d lateral_;
  double sqrt_info_;
};

/// Eq. 7, pole points: a point of a pole object on its vertical plane
/// V_a(phi, e) = [cos phi, sin phi, 0]^T x + e = 0 (world frame),
///   r = (cos phi X + sin phi Y + e) / sigma,  sigma = 0.4 m.
/// Parameter blocks: V_a (2: phi rad, e m), q_world_anchor (4), p_world_anchor (3), point (3).
class VerticalCoplanarFactor {
 public:
  explicit VerticalCoplanarFactor(double sigma_m = 0.4) : sqrt_info_(1.0 / sigma_m) {}

  template <typename T>
  bool operator()(const T* plane,
                  const T* q_world_anchor,
                  const T* p_world_anchor,
                  const T* point,
                  T* residual) const {
    using std::cos;
    using std::sin;
    const Eigen::Matrix<T, 3, 1> P = InverseDepthPoint(q_world_anchor, p_world_anchor, point);
    residual[0] = (cos(plane[0]) * P.x() + sin(plane[0]) * P.y() + plane[1]) * sqrt_info_;
    return true;
  }

  static ceres::CostFunction* Create(double sigma_m = 0.4);

 private:
  double sqrt_info_;
};

/// A sign's panel faces the traffic of the road it stands at: its vertical plane V_a (phi, e)
/// runs across that road, along the horizontal direction `across` (world frame),
///   r = sin(phi - phi_across) / sin(sigma)   (either normal of the plane will do).
/// Not in the paper. Seen from the front, triangulation places a panel's points worst along the
/// view, across the plane: a panel 0.6-0.9 m wide whose points are 0.1-0.2 m off that way gives
/// the line fitted through them a direction 10-20 deg off (hills, image).
/// Parameter block: V_a (2).
class PanelFacingFactor {
 public:
  PanelFacingFactor(const Eigen::Vector2d& across, double sigma_rad)
      : phi_across_(std::atan2(across.x(), -across.y())), scale_(1.0 / std::sin(sigma_rad)) {}

  template <typename T>
  bool operator()(const T* plane, T* residual) const {
    using std::sin;
    residual[0] = sin(plane[0] - T(phi_across_)) * scale_;
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& across, double sigma_rad);

 private:
  double phi_across_;  // the normal's angle of a plane along `across`
  double scale_;
};

/// Poles stand upright: a pole object's top lies above its base (keypoints 0 and 1 of every pole
/// class, sim/world/keypoints.h),
///   r = (P_top - P_base).xy / sigma   (world frame).
/// Not in the paper. The two keypoints are seen over the same frames from nearly the same
/// direction, so each alone is uncertain along the view (far poles, a forward camera); held
/// upright they share their horizontal position.
/// Parameter blocks: q_world_anchor, p_world_anchor, point of the base; the same of the top. For a
/// shared anchor use UprightPoleSameAnchorFactor (Ceres takes a block once per residual).
class UprightPoleFactor {
 public:
  explicit UprightPoleFactor(double sigma_m) : sqrt_info_(1.0 / sigma_m) {}

  template <typename T>
  bool operator()(const T* q_world_base_anchor,
                  const T* p_world_base_anchor,
                  const T* base,
                  const T* q_world_top_anchor,
                  const T* p_world_top_anchor,
                  const T* top,
                  T* residual) const {
    const Eigen::Matrix<T, 3, 1> d =
        InverseDepthPoint(q_world_top_anchor, p_world_top_anchor, top) -
        InverseDepthPoint(q_world_base_anchor, p_world_base_anchor, base);
    residual[0] = d.x() * sqrt_info_;
    residual[1] = d.y() * sqrt_info_;
    return true;
  }

  static ceres::CostFunction* Create(double sigma_m);

 private:
  double sqrt_info_;
};

/// UprightPoleFactor for a base and top with one anchor: r = (R_world_a (P_a,top - P_a,base)).xy
/// / sigma (the anchor's position drops out). Parameter blocks: q_world_anchor (4), base (3),
/// top (3).
class UprightPoleSameAnchorFactor {
 public:
  explicit UprightPoleSameAnchorFactor(double sigma_m) : sqrt_info_(1.0 / sigma_m) {}

  template <typename T>
  bool operator()(const T* q_world_anchor, const T* base, const T* top, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_world_anchor);
    const Eigen::Matrix<T, 3, 1> d = q * (PointInAnchor(top) - PointInAnchor(base));
    residual[0] = d.x() * sqrt_info_;
    residual[1] = d.y() * sqrt_info_;
    return true;
  }

  static ceres::CostFunction* Create(double sigma_m);

 private:
  double sqrt_info_;
};

}  // namespace semroad
