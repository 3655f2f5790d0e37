#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace semroad {

/// The ground plane of Eq. 1 (Sec. II-D): G = [theta, phi, d] with
///   [cos(theta) cos(phi), cos(theta) sin(phi), sin(theta)]^T x + d = 0,
/// theta the elevation and phi the azimuth of the unit normal, d the offset in metres.
/// Points are in whatever frame the plane is expressed in (a camera frame in the paper).
struct GroundPlane {
  double theta_rad = 0.0;
  double phi_rad = 0.0;
  double d_m = 0.0;

  /// Unit normal n(theta, phi).
  Eigen::Vector3d Normal() const;
  /// From any non-zero normal and an offset: n^T x + offset = 0 (normal is normalized first).
  static GroundPlane FromNormalOffset(const Eigen::Vector3d& normal, double offset_m);
  /// From a unit-length normal and a point on the plane.
  static GroundPlane FromNormalPoint(const Eigen::Vector3d& normal, const Eigen::Vector3d& point);

  /// Signed distance n^T x + d of a point to the plane, metres.
  double SignedDistance(const Eigen::Vector3d& x) const;
  /// Where the ray origin + lambda * direction meets the plane; empty when parallel or behind
  /// (lambda <= 0). Returns lambda (for a z = 1 direction in a camera frame, the depth z_p).
  std::optional<double> IntersectRay(const Eigen::Vector3d& origin,
                                     const Eigen::Vector3d& direction) const;
};

/// The least-squares plane of points: their centroid, the unit normal (the direction the points
/// spread least along; its sign is arbitrary) and the spreads, the scatter matrix's eigenvalues
/// in ascending order (m^2: the second says how far from collinear the points are).
struct PointsPlane {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d variances_m2 = Eigen::Vector3d::Zero();
};
PointsPlane FitPlaneToPoints(const std::vector<Eigen::Vector3d>& points);

}  // namespace semroad
