// The factors' Create functions, out of line: each factor's autodiff is compiled once, here.

#include "core/estimation/factors/imu_factor.h"

#include <ceres/autodiff_cost_function.h>

namespace semroad {

ceres::CostFunction* ImuFactor::Create(const ImuPreintegration& pre,
                                       const Eigen::Vector3d& g_world,
                                       const SE3& T_cam_imu,
                                       double gyro_random_walk,
                                       double accel_random_walk) {
  return new ceres::AutoDiffCostFunction<ImuFactor, 15, 4, 3, 9, 4, 3, 9>(
      new ImuFactor(pre, g_world, T_cam_imu, gyro_random_walk, accel_random_walk));
}

ceres::CostFunction* TurnOnBiasPrior::Create(double gyro_sigma, double accel_sigma) {
  return new ceres::AutoDiffCostFunction<TurnOnBiasPrior, 6, 9>(
      new TurnOnBiasPrior(gyro_sigma, accel_sigma));
}

}  // namespace semroad
