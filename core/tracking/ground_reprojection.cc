#include "core/tracking/ground_reprojection.h"

namespace semroad {

std::optional<Eigen::Vector2d> ReprojectGroundPixel(const PinholeRadtanCamera& camera,
                                                    const GroundPlane& G_cam0,
                                                    const SE3& T_cam1_cam0,
                                                    const Eigen::Vector2d& pixel0) {
  // The ray through the pixel on the z = 1 plane: its ground intersection's lambda is z_p.
  const Eigen::Vector3d ray = camera.Unproject(pixel0);
  const std::optional<double> z_p = G_cam0.IntersectRay(Eigen::Vector3d::Zero(), ray);
  if (!z_p || *z_p <= 0.0) return std::nullopt;
  return camera.Project(T_cam1_cam0 * (*z_p * ray));
}

}  // namespace semroad
