#pragma once

// A plain strapdown integrator for tests: rotation by the midpoint rate, velocity and position by
// the trapezoid rule on the world acceleration. Exact for constant rates and accelerations.

#include <Eigen/Core>
#include <vector>

#include "core/geometry/se3.h"
#include "core/io/messages.h"

namespace semroad::testing {

struct ImuState {
  Eigen::Matrix3d R_world_imu = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
};

/// Integrates `steps` sample intervals of `imu` from `s` under gravity g_world.
inline ImuState IntegrateImu(const std::vector<ImuMeasurement>& imu,
                             ImuState s,
                             size_t steps,
                             const Eigen::Vector3d& g_world) {
  for (size_t k = 0; k < steps && k + 1 < imu.size(); ++k) {
    const double dt = 1e-9 * static_cast<double>(imu[k + 1].t_ns - imu[k].t_ns);
    const Eigen::Vector3d a0 = s.R_world_imu * imu[k].accel_mps2 + g_world;
    const Eigen::Matrix3d R1 =
        s.R_world_imu * ExpSO3(0.5 * (imu[k].gyro_rad_s + imu[k + 1].gyro_rad_s) * dt);
    const Eigen::Vector3d a1 = R1 * imu[k + 1].accel_mps2 + g_world;
    s.p_world += s.v_world * dt + (2.0 * a0 + a1) / 6.0 * dt * dt;
    s.v_world += 0.5 * (a0 + a1) * dt;
    s.R_world_imu = R1;
  }
  return s;
}

}  // namespace semroad::testing
