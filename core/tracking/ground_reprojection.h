#pragma once

#include <Eigen/Core>
#include <optional>

#include "core/geometry/ground_plane.h"
#include "core/geometry/pinhole_camera.h"
#include "core/geometry/se3.h"

namespace semroad {

/// Sec. II-D: where a ground pixel of one frame appears in the next,
///   p' = pi(T' * pi^-1(p, z_p)),
/// the depth z_p from the ground plane G of the first frame (Eq. 1, in its camera frame) and T'
/// = T_cam1_cam0 the relative transform between the frames. Empty when the pixel's ray does not
/// meet the ground in front of the camera (z_p <= 0: at or above the horizon) or the point is
/// not in front of the second camera.
std::optional<Eigen::Vector2d> ReprojectGroundPixel(const PinholeRadtanCamera& camera,
                                                    const GroundPlane& G_cam0,
                                                    const SE3& T_cam1_cam0,
                                                    const Eigen::Vector2d& pixel0);

}  // namespace semroad
