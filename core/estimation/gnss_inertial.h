#pragma once

// The GNSS-inertial trajectory of the keyframes, the "GNSS-VIO trajectory" the paper's
// initialization triangulates from (Sec. II-F): initial states from the GNSS fixes, refined by
// IMU preintegration and GNSS factors in one batch.

#include <ceres/problem.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/estimation/batch_solve.h"
#include "core/estimation/gnss_track.h"
#include "core/geometry/se3.h"
#include "core/io/dataset.h"

namespace semroad {

/// A keyframe's state: the camera pose (the paper's T_c) and the IMU's motion.
struct KeyframeState {
  int64_t t_ns = 0;
  Eigen::Quaterniond q_world_cam = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_world_cam = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 9, 1> motion = Eigen::Matrix<double, 9, 1>::Zero();  // v_world_imu (m/s),
  // gyro bias (rad/s), accel bias (m/s^2)
  SE3 T_world_cam() const { return MakeSE3(q_world_cam, p_world_cam); }
};

struct GnssInertialOptions {
  GnssTrackOptions gnss;
  double min_heading_speed_mps = 1.0;  // slower, the GNSS velocity gives no heading
  double fix_match_s = 0.01;           // a fix constrains the keyframe this near in time
  // The first keyframe's biases are held to the IMU's turn-on offsets (one sigma: the BMI088
  // datasheet's +-1 deg/s zero-rate and +-20 mg zero-g offsets).
  double gyro_bias_prior_rad_s = 0.0175;
  double accel_bias_prior_mps2 = 0.196;
  // RTK float fixes (fix type float): their errors wander together over an episode, so they are
  // weighed as one Gauss-Markov process with this time constant (FloatGnssFactor); 0 weighs each
  // fix alone, as a fixed one. A float solution's ambiguities converge over tens of seconds.
  double float_correlation_s = 10.0;
  bool use_float_fixes = true;  // false: float fixes are left out (the IMU and camera alone)
  int max_iterations = 50;
  int threads = 1;
  std::string Check() const;
};

struct GnssInertialSummary {
  int keyframes = 0, imu_factors = 0, gnss_factors = 0;
  int float_fixes = 0;    // of the GNSS factors, on float fixes (0 when they are left out)
  BatchSolveStats solve;  // of RefineGnssInertial
};

/// Keyframe times: frames at least `min_distance_m` apart along the GNSS track (the first
/// frame that has a GNSS fit starts), within the IMU's coverage.
std::vector<int64_t> SelectKeyframes(const Dataset& dataset,
                                     double min_distance_m,
                                     const GnssTrackOptions& gnss = {});

/// Initial states at the keyframe times: position and velocity from the GNSS fit, the body's x
/// axis along the velocity (its heading and climb; no roll), zero biases. Before the vehicle
/// first moves the heading of its first moving keyframe is used.
Result<std::vector<KeyframeState>> InitialStatesFromGnss(const Dataset& dataset,
                                                         const std::vector<int64_t>& times,
                                                         const GnssInertialOptions& options);

/// Adds the IMU factors between consecutive keyframes, the turn-on bias prior on the first,
/// and the GNSS factors of the fixes at keyframe times to `problem`, with the states' blocks
/// (quaternions on their manifold). The world frame is ENU, pinned by GNSS: no pose is held fixed.
Result<GnssInertialSummary> AddGnssInertialFactors(const Dataset& dataset,
                                                   const GnssInertialOptions& options,
                                                   std::vector<KeyframeState>* states,
                                                   ceres::Problem* problem);

/// Refines the states with IMU and GNSS factors alone.
Result<GnssInertialSummary> RefineGnssInertial(const Dataset& dataset,
                                               const GnssInertialOptions& options,
                                               std::vector<KeyframeState>* states);

}  // namespace semroad
