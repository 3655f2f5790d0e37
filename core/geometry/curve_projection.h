#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/geometry/catmull_rom.h"
#include "core/geometry/pinhole_camera.h"
#include "core/geometry/se3.h"

namespace semroad {

/// The part of a spline a camera sees, as image polylines: the curve sampled every step_m,
/// projected, split where it leaves the image or passes behind the camera (closer than
/// min_depth_m).
std::vector<std::vector<Eigen::Vector2d>> ProjectCurve(const CatmullRomSpline& spline,
                                                       const SE3& T_cam_world,
                                                       const PinholeRadtanCamera& camera,
                                                       double step_m = 0.25,
                                                       double min_depth_m = 0.5);

/// Distance in pixels from a pixel to the nearest of the projected polylines; infinity when there
/// are none.
double PixelDistanceToCurve(const Eigen::Vector2d& pixel,
                            const std::vector<std::vector<Eigen::Vector2d>>& polylines);

}  // namespace semroad
