#pragma once

#include <Eigen/Core>
#include <string>

#include "core/geometry/pinhole_camera.h"
#include "core/geometry/se3.h"

namespace semroad::sensors {

/// The sensors a vehicle carries and where. Body frame: origin on the road surface below the
/// vehicle's reference point, x forward, y left, z up.
struct Rig {
  PinholeRadtanCamera camera;
  double camera_rate_hz = 10.0;
  SE3 T_body_cam = SE3::Identity();
  SE3 T_body_imu = SE3::Identity();
  Eigen::Vector3d p_body_antenna = Eigen::Vector3d::Zero();

  /// Empty when valid, else what is wrong.
  std::string Check() const;
};

/// An ON Semi AR0144-like global-shutter camera at full resolution (1280x800), with a lens of
/// about 80 deg horizontal field of view and mild barrel distortion.
PinholeRadtanCamera Ar0144Camera();

/// The camera's extrinsics: `height_m` above the road, `forward_m` ahead of the body origin,
/// looking forward and pitched down by `pitch_down_rad`.
SE3 ForwardCameraExtrinsics(double forward_m, double height_m, double pitch_down_rad);

/// The default rig: the camera at 1.5 m pitched down 5 deg, 1.8 m ahead of the body origin; the
/// IMU 0.5 m above the origin, aligned with the body; the GNSS antenna on the roof at 1.7 m.
Rig DefaultRig();

}  // namespace semroad::sensors
