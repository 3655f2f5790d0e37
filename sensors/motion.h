#pragma once

#include <Eigen/Core>

#include "core/geometry/se3.h"

namespace semroad::sensors {

/// The true motion of a vehicle body that sensors sample (GTSAM's Scenario): the simulator's
/// trajectories implement it, and tests use simple ones (static, constant turn).
class BodyMotion {
 public:
  virtual ~BodyMotion() = default;
  virtual double duration_s() const = 0;
  /// T_world_body at time t.
  virtual SE3 Pose(double t) const = 0;
  /// Angular velocity of the body, in the body frame (rad/s).
  virtual Eigen::Vector3d AngularVelocityBody(double t) const = 0;
  /// Velocity and acceleration of the body origin, in the world frame.
  virtual Eigen::Vector3d VelocityWorld(double t) const = 0;
  virtual Eigen::Vector3d AccelerationWorld(double t) const = 0;
};

/// A body at rest at one pose, for static sensor tests (Allan deviation).
class StaticMotion : public BodyMotion {
 public:
  StaticMotion(const SE3& T_world_body, double duration_s)
      : T_(T_world_body), duration_s_(duration_s) {}
  double duration_s() const override { return duration_s_; }
  SE3 Pose(double) const override { return T_; }
  Eigen::Vector3d AngularVelocityBody(double) const override { return Eigen::Vector3d::Zero(); }
  Eigen::Vector3d VelocityWorld(double) const override { return Eigen::Vector3d::Zero(); }
  Eigen::Vector3d AccelerationWorld(double) const override { return Eigen::Vector3d::Zero(); }

 private:
  SE3 T_;
  double duration_s_;
};

}  // namespace semroad::sensors
