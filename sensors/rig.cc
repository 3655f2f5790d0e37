#include "sensors/rig.h"

#include <cmath>

namespace semroad::sensors {

std::string Rig::Check() const {
  if (std::string c = camera.Check(); !c.empty()) return "camera: " + c;
  if (!(camera_rate_hz > 0.0 && camera_rate_hz <= 100.0)) {
    return "camera rate must be in (0, 100] Hz, got " + std::to_string(camera_rate_hz);
  }
  return "";
}

PinholeRadtanCamera Ar0144Camera() {
  PinholeRadtanCamera c;
  c.width = 1280;
  c.height = 800;
  c.fx = 760.0;
  c.fy = 760.0;
  c.cx = 639.5;
  c.cy = 399.5;
  c.k1 = -0.28;
  c.k2 = 0.07;
  c.p1 = 2.0e-4;
  c.p2 = -1.5e-4;
  return c;
}

SE3 ForwardCameraExtrinsics(double forward_m, double height_m, double pitch_down_rad) {
  // Columns: the camera's x (right), y (down), z (forward) axes in the body frame.
  const double c = std::cos(pitch_down_rad), s = std::sin(pitch_down_rad);
  Eigen::Matrix3d R_body_cam;
  R_body_cam.col(0) = Eigen::Vector3d(0, -1, 0);
  R_body_cam.col(1) = Eigen::Vector3d(-s, 0, -c);
  R_body_cam.col(2) = Eigen::Vector3d(c, 0, -s);
  SE3 T = SE3::Identity();
  T.linear() = R_body_cam;
  T.translation() = Eigen::Vector3d(forward_m, 0, height_m);
  return T;
}

Rig DefaultRig() {
  Rig rig;
  rig.camera = Ar0144Camera();
  rig.T_body_cam = ForwardCameraExtrinsics(1.8, 1.5, 5.0 * M_PI / 180.0);
  rig.T_body_imu.translation() = Eigen::Vector3d(0, 0, 0.5);
  rig.p_body_antenna = Eigen::Vector3d(0, 0, 1.7);
  return rig;
}

}  // namespace semroad::sensors
