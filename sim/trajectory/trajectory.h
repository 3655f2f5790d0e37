#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/geometry/se3.h"
#include "sensors/motion.h"
#include "sim/trajectory/bspline.h"
#include "sim/trajectory/route.h"

namespace semroad::sim {

/// How a drive moves along its route.
struct SpeedOptions {
  double cruise_speed_mps = 40.0 / 3.6;
  double max_lateral_accel_mps2 = 1.8;  // slows for curves
  double accel_mps2 = 1.2;
  double decel_mps2 = 1.8;
  double stop_duration_s = 2.0;  // at each stop line
  std::string Check() const;
};

/// A C2-continuous SE(3) trajectory of the vehicle body along a route (GTSAM's Scenario is the
/// model): the position is a cubic B-spline in route distance through the lane centre, the route
/// distance a cubic B-spline in time from a speed profile (accelerate, cruise, slow for curves,
/// stop at stop lines, stop at the end); the body's x axis follows the tangent and its z axis
/// the road surface's normal, so it pitches with grades and rolls with crossfall.
class Trajectory : public sensors::BodyMotion {
 public:
  Trajectory(const RoutePath& path, const SpeedOptions& speed);

  double duration_s() const override { return duration_s_; }
  double length_m() const { return length_m_; }

  /// T_world_body at time t in [0, duration] (clamped).
  SE3 Pose(double t) const override;
  /// Angular velocity of the body in the body frame, rad/s.
  Eigen::Vector3d AngularVelocityBody(double t) const override;
  /// Velocity and acceleration of the body origin in the world frame.
  Eigen::Vector3d VelocityWorld(double t) const override;
  Eigen::Vector3d AccelerationWorld(double t) const override;
  /// Route distance travelled at time t.
  double Distance(double t) const { return distance_.Evaluate(t)(0); }

 private:
  struct Frame {
    Eigen::Matrix3d R;      // R_world_body
    Eigen::Matrix3d dR_ds;  // derivative along route distance
  };
  Frame FrameAt(double sigma) const;

  UniformCubicBSpline<3> position_;  // over route distance
  UniformCubicBSpline<3> up_;        // surface normal over route distance
  UniformCubicBSpline<1> distance_;  // route distance over time
  double duration_s_ = 0.0;
  double length_m_ = 0.0;
};

/// Writes poses at `rate_hz` in the TUM format (t x y z qx qy qz qw), atomically.
Status WriteTumTrajectory(const Trajectory& trajectory, double rate_hz, const std::string& path);

}  // namespace semroad::sim
