#include "core/geometry/pinhole_camera.h"

#include <Eigen/LU>
#include <cmath>
#include <sstream>

namespace semroad {

std::string PinholeRadtanCamera::Check() const {
  std::ostringstream s;
  if (width <= 0 || height <= 0)
    s << "resolution must be positive, got " << width << "x" << height;
  else if (!(fx > 0 && fy > 0))
    s << "focal lengths must be positive, got " << fx << ", " << fy;
  else if (!(cx > 0 && cx < width && cy > 0 && cy < height))
    s << "principal point (" << cx << ", " << cy << ") must lie inside the image";
  return s.str();
}

Eigen::Vector2d PinholeRadtanCamera::Distort(const Eigen::Vector2d& xy, Eigen::Matrix2d* J) const {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
  const Eigen::Vector2d out(x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
                            y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y);
  if (J) {
    const double dradial_dr2 = k1 + 2.0 * k2 * r2;
    // d(r2)/dx = 2x, d(r2)/dy = 2y.
    (*J)(0, 0) = radial + x * dradial_dr2 * 2.0 * x + 2.0 * p1 * y + p2 * 6.0 * x;
    (*J)(0, 1) = x * dradial_dr2 * 2.0 * y + 2.0 * p1 * x + p2 * 2.0 * y;
    (*J)(1, 0) = y * dradial_dr2 * 2.0 * x + p1 * 2.0 * x + 2.0 * p2 * y;
    (*J)(1, 1) = radial + y * dradial_dr2 * 2.0 * y + p1 * 6.0 * y + 2.0 * p2 * x;
  }
  return out;
}

Eigen::Vector2d PinholeRadtanCamera::Undistort(const Eigen::Vector2d& xy_distorted) const {
  Eigen::Vector2d xy = xy_distorted;
  for (int iteration = 0; iteration < 20; ++iteration) {
    Eigen::Matrix2d J;
    const Eigen::Vector2d residual = Distort(xy, &J) - xy_distorted;
    const Eigen::Vector2d step = J.lu().solve(residual);
    xy -= step;
    if (step.squaredNorm() < 1e-28) break;
  }
  return xy;
}

std::optional<Eigen::Vector2d> PinholeRadtanCamera::Project(
    const Eigen::Vector3d& p_cam,
    Eigen::Matrix<double, 2, 3>* J_pixel_point,
    double min_depth_m) const {
  if (!(p_cam.z() > min_depth_m)) return std::nullopt;
  const double inv_z = 1.0 / p_cam.z();
  const Eigen::Vector2d xy(p_cam.x() * inv_z, p_cam.y() * inv_z);
  Eigen::Matrix2d J_distort;
  const Eigen::Vector2d d = Distort(xy, J_pixel_point ? &J_distort : nullptr);
  if (J_pixel_point) {
    Eigen::Matrix<double, 2, 3> J_xy_point;
    J_xy_point << inv_z, 0, -xy.x() * inv_z, 0, inv_z, -xy.y() * inv_z;
    const Eigen::Matrix2d K = Eigen::Vector2d(fx, fy).asDiagonal();
    *J_pixel_point = K * J_distort * J_xy_point;
  }
  return Eigen::Vector2d(fx * d.x() + cx, fy * d.y() + cy);
}

Eigen::Vector3d PinholeRadtanCamera::Unproject(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d xy =
      Undistort(Eigen::Vector2d((pixel.x() - cx) / fx, (pixel.y() - cy) / fy));
  return Eigen::Vector3d(xy.x(), xy.y(), 1.0);
}

bool PinholeRadtanCamera::InImage(const Eigen::Vector2d& pixel, double margin_px) const {
  return pixel.x() >= -0.5 + margin_px && pixel.y() >= -0.5 + margin_px &&
         pixel.x() < width - 0.5 - margin_px && pixel.y() < height - 0.5 - margin_px;
}

PinholeRadtanCamera PinholeRadtanCamera::Scaled(double factor) const {
  PinholeRadtanCamera out = *this;
  out.width = static_cast<int>(std::lround(width * factor));
  out.height = static_cast<int>(std::lround(height * factor));
  out.fx = fx * factor;
  out.fy = fy * factor;
  // Pixel centres: the continuous image coordinate of a pixel centre is index + 0.5.
  out.cx = (cx + 0.5) * factor - 0.5;
  out.cy = (cy + 0.5) * factor - 0.5;
  return out;
}

}  // namespace semroad
