#pragma once

// The manifolds of the estimation state (Sec. II-F), all from Ceres:
//   orientation q_world_cam   Eigen quaternion (x, y, z, w)          EigenQuaternionManifold
//   ground plane G per frame  (n, d), |n| = 1, n^T x + d = 0          PlaneManifold
// The normal's two degrees of freedom move on the sphere (the role of g2o's Plane3D
// parameterization), the offset on the line. A pole's vertical plane V_a(phi, e) and the
// positions, velocities, biases and inverse depths are Euclidean.

#include <ceres/manifold.h>
#include <ceres/product_manifold.h>
#include <ceres/sphere_manifold.h>

#include <Eigen/Core>

#include "core/geometry/ground_plane.h"

namespace semroad {

using PlaneManifold = ceres::ProductManifold<ceres::SphereManifold<3>, ceres::EuclideanManifold<1>>;

/// The 4-vector (n, d) of a plane block, and back. Eq. 1's (theta, phi, d) is the same plane
/// with n = (cos theta cos phi, cos theta sin phi, sin theta).
inline Eigen::Vector4d PlaneBlock(const GroundPlane& G) {
  Eigen::Vector4d block;
  block << G.Normal(), G.d_m;
  return block;
}
inline GroundPlane PlaneFromBlock(const double* block) {
  return GroundPlane::FromNormalOffset(Eigen::Vector3d(block[0], block[1], block[2]), block[3]);
}

}  // namespace semroad
