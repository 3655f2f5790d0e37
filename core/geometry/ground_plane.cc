#include "core/geometry/ground_plane.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace semroad {

Eigen::Vector3d GroundPlane::Normal() const {
  return Eigen::Vector3d(std::cos(theta_rad) * std::cos(phi_rad),
                         std::cos(theta_rad) * std::sin(phi_rad), std::sin(theta_rad));
}

GroundPlane GroundPlane::FromNormalOffset(const Eigen::Vector3d& normal, double offset_m) {
  const double norm = normal.norm();
  SEMROAD_CHECK(norm > 1e-12) << "ground plane normal is zero";
  const Eigen::Vector3d n = normal / norm;
  GroundPlane g;
  g.theta_rad = std::asin(std::clamp(n.z(), -1.0, 1.0));
  g.phi_rad = std::atan2(n.y(), n.x());
  g.d_m = offset_m / norm;
  return g;
}

GroundPlane GroundPlane::FromNormalPoint(const Eigen::Vector3d& normal,
                                         const Eigen::Vector3d& point) {
  const Eigen::Vector3d n = normal.normalized();
  return FromNormalOffset(n, -n.dot(point));
}

double GroundPlane::SignedDistance(const Eigen::Vector3d& x) const { return Normal().dot(x) + d_m; }

std::optional<double> GroundPlane::IntersectRay(const Eigen::Vector3d& origin,
                                                const Eigen::Vector3d& direction) const {
  const Eigen::Vector3d n = Normal();
  const double denominator = n.dot(direction);
  if (std::abs(denominator) < 1e-12) return std::nullopt;
  const double lambda = -(n.dot(origin) + d_m) / denominator;
  if (!(lambda > 0.0)) return std::nullopt;
  return lambda;
}

PointsPlane FitPlaneToPoints(const std::vector<Eigen::Vector3d>& points) {
  SEMROAD_CHECK(!points.empty()) << "a plane needs points";
  PointsPlane out;
  for (const Eigen::Vector3d& p : points) out.centroid += p;
  out.centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points)
    scatter += (p - out.centroid) * (p - out.centroid).transpose();
  scatter /= static_cast<double>(points.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  out.normal = eigen.eigenvectors().col(0);
  out.variances_m2 = eigen.eigenvalues();
  return out;
}

}  // namespace semroad
