#pragma once

// The relative transform T' between two camera frames (Sec. II-D) from IMU integration.
// Preintegration gives the rotation and the specific-force part of the motion; the rest needs
// the velocity and gravity in the IMU frame at the first frame, which the estimator provides once
// it runs, and which until then come from GNSS speed and the vehicle's kinematics.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/common/result.h"
#include "core/estimation/gnss_track.h"
#include "core/estimation/imu_preintegration.h"
#include "core/io/dataset.h"

namespace semroad {

/// The vehicle's velocity and gravity, both in the IMU frame, at one time.
struct ImuKinematics {
  Eigen::Vector3d v_imu = Eigen::Vector3d::Zero();  // m/s
  Eigen::Vector3d g_imu = Eigen::Vector3d::Zero();  // m/s^2
};

/// T_imu0_imu1 from a preintegration over [t0, t1] and the kinematics at t0:
///   R = dR,  p = v dt + g dt^2 / 2 + dp   (Forster Eq. 33 seen from the IMU frame at t0).
SE3 RelativeImuMotion(const ImuPreintegration& pre, const ImuKinematics& at_t0);

/// Camera motion between frames of one dataset.
class FrameMotion {
 public:
  FrameMotion(const Dataset& dataset, const GnssTrackOptions& gnss = {});

  /// The kinematics at t_ns without an estimator: speed and acceleration along the path from a
  /// least-squares parabola through the GNSS positions around t, the velocity directed along
  /// the body's x axis (a car does not slip sideways); gravity from the accelerometer,
  /// g = dv/dt + w x v - f, with the rate and force averaged over [t_ns, t_next_ns]. Fails
  /// without enough GNSS fixes or IMU samples around t.
  Result<ImuKinematics> KinematicsFromGnss(int64_t t_ns, int64_t t_next_ns) const;

  /// T_cam1_cam0 (maps points of the camera at t0 into the camera at t1), the transform Eq. 1
  /// reprojects ground pixels with.
  Result<SE3> CameraMotion(int64_t t0_ns, int64_t t1_ns, const ImuKinematics& at_t0) const;
  /// The same with KinematicsFromGnss(t0, t1).
  Result<SE3> CameraMotion(int64_t t0_ns, int64_t t1_ns) const;

 private:
  GnssTrack gnss_;
  std::vector<ImuMeasurement> imu_;
  ImuNoise noise_;
  SE3 T_body_imu_, T_body_cam_;
};

}  // namespace semroad
