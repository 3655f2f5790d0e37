#pragma once

// An analytic IMU motion for estimation tests: constant body rate, a position with non-zero
// acceleration and jerk. The IMU readings are its exact rate and specific force, so the truth
// does not come from any integrator.

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "core/geometry/se3.h"
#include "core/io/messages.h"

namespace semroad::testing {

struct AnalyticMotion {
  Eigen::Vector3d omega_imu{0.05, -0.08, 0.3};  // rad/s in the IMU frame
  Eigen::Vector3d g_world{0.0, 0.0, -9.81};

  Eigen::Matrix3d R(double t) const {
    return ExpSO3(Eigen::Vector3d(0.1, 0.0, 0.5)) * ExpSO3(omega_imu * t);
  }
  Eigen::Vector3d P(double t) const {
    return {10.0 * t + std::sin(t), 2.0 * std::cos(0.7 * t), 0.3 * t * t};
  }
  Eigen::Vector3d V(double t) const {
    return {10.0 + std::cos(t), -1.4 * std::sin(0.7 * t), 0.6 * t};
  }
  Eigen::Vector3d A(double t) const { return {-std::sin(t), -0.98 * std::cos(0.7 * t), 0.6}; }

  /// Exact samples at `rate_hz` from t = 0 to t_end_s.
  std::vector<ImuMeasurement> Samples(double t_end_s, double rate_hz) const {
    std::vector<ImuMeasurement> imu;
    for (int k = 0; k <= static_cast<int>(t_end_s * rate_hz); ++k) {
      const double t = k / rate_hz;
      ImuMeasurement m;
      m.t_ns = static_cast<int64_t>(std::llround(t * 1e9));
      m.gyro_rad_s = omega_imu;
      m.accel_mps2 = R(t).transpose() * (A(t) - g_world);
      imu.push_back(m);
    }
    return imu;
  }
};

}  // namespace semroad::testing
