#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>

#include "core/geometry/geodesy.h"

namespace semroad {

/// One IMU sample: angular rate and specific force in the IMU frame (EuRoC's w_RS_S, a_RS_S).
struct ImuMeasurement {
  int64_t t_ns = 0;
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();
};

/// GNSS fix quality as receivers report it (NMEA/u-blox: none, single point, RTK float, RTK
/// fixed). The numbers are stored in files.
enum class FixType : int { kNone = 0, kSingle = 1, kFloat = 2, kFixed = 3 };
const char* FixTypeName(FixType f);

/// One GNSS solution of the antenna: WGS84 position and the receiver's covariance of its ENU
/// error (m^2). A kNone fix carries no position (NaN).
struct GnssMeasurement {
  int64_t t_ns = 0;
  GeodeticPosition position;
  Eigen::Matrix3d covariance_enu_m2 = Eigen::Matrix3d::Zero();
  FixType fix = FixType::kNone;
};

/// One camera frame: its timestamp and image file name (relative to cam0/data/).
struct CameraFrame {
  int64_t t_ns = 0;
  std::string filename;
};

/// The true state of the IMU frame, as EuRoC's state_groundtruth_estimate0 has it.
struct GroundTruthState {
  int64_t t_ns = 0;
  Eigen::Vector3d p_world_imu = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_world_imu = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_world_imu = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
};

/// Seconds from nanoseconds.
inline double SecondsFromNs(int64_t t_ns) { return 1e-9 * static_cast<double>(t_ns); }

}  // namespace semroad
