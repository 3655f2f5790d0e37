#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

namespace semroad {

/// A pinhole camera with radial-tangential ("radtan", OpenCV's plumb-bob with k1 k2 p1 p2)
/// distortion, the model EuRoC and Kalibr write. Camera frame: x right, y down, z forward;
/// pixel (0, 0) is the centre of the top-left pixel.
struct PinholeRadtanCamera {
  int width = 640;
  int height = 400;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // px
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0;  // radial and tangential coefficients

  /// Empty when valid, else what is wrong.
  std::string Check() const;

  /// Distorts a normalized image point (x/z, y/z); optionally returns d(distorted)/d(point).
  Eigen::Vector2d Distort(const Eigen::Vector2d& xy, Eigen::Matrix2d* J = nullptr) const;
  /// Inverse of Distort by Gauss-Newton; exact to 1e-12 inside the image.
  Eigen::Vector2d Undistort(const Eigen::Vector2d& xy_distorted) const;

  /// Projects a point in the camera frame to a pixel; empty when the point is not in front
  /// (z <= min_depth_m). J_pixel_point, if given, receives d(pixel)/d(p_cam).
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_cam,
                                         Eigen::Matrix<double, 2, 3>* J_pixel_point = nullptr,
                                         double min_depth_m = 1e-6) const;
  /// The ray through a pixel, as a point on the z = 1 plane of the camera frame.
  Eigen::Vector3d Unproject(const Eigen::Vector2d& pixel) const;

  /// True when the pixel lies inside the image, margin_px from its border.
  bool InImage(const Eigen::Vector2d& pixel, double margin_px = 0.0) const;

  /// The same camera at another resolution (intrinsics scaled, distortion unchanged).
  PinholeRadtanCamera Scaled(double factor) const;
};

/// Projection of a point in the camera frame through the pinhole-radtan model, templated for
/// Ceres (the same model as PinholeRadtanCamera::Project). Returns false behind the camera.
template <typename T>
bool ProjectRadtan(const PinholeRadtanCamera& c,
                   const Eigen::Matrix<T, 3, 1>& p_cam,
                   Eigen::Matrix<T, 2, 1>* pixel) {
  if (!(p_cam.z() > T(1e-6))) return false;
  const T x = p_cam.x() / p_cam.z(), y = p_cam.y() / p_cam.z();
  const T r2 = x * x + y * y;
  const T radial = T(1.0) + c.k1 * r2 + c.k2 * r2 * r2;
  const T xd = x * radial + 2.0 * c.p1 * x * y + c.p2 * (r2 + 2.0 * x * x);
  const T yd = y * radial + c.p1 * (r2 + 2.0 * y * y) + 2.0 * c.p2 * x * y;
  (*pixel) << c.fx * xd + c.cx, c.fy * yd + c.cy;
  return true;
}

/// The reprojection residual of Eq. 5 and 6, (observed - pi(p_cam)) * sqrt_info, into
/// residual[0..1]; false behind the camera.
template <typename T>
bool ReprojectionResidual(const PinholeRadtanCamera& c,
                          const Eigen::Matrix<T, 3, 1>& p_cam,
                          const Eigen::Vector2d& observed,
                          double sqrt_info,
                          T* residual) {
  Eigen::Matrix<T, 2, 1> projected;
  if (!ProjectRadtan(c, p_cam, &projected)) return false;
  residual[0] = (T(observed.x()) - projected.x()) * sqrt_info;
  residual[1] = (T(observed.y()) - projected.y()) * sqrt_info;
  return true;
}

}  // namespace semroad
