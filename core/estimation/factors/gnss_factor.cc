// The factors' Create functions, out of line: each factor's autodiff is compiled once, here.

#include "core/estimation/factors/gnss_factor.h"

#include <ceres/autodiff_cost_function.h>

namespace semroad {

ceres::CostFunction* GnssFactor::Create(const Eigen::Vector3d& p_world_fix,
                                        const Eigen::Matrix3d& covariance_m2,
                                        const Eigen::Vector3d& p_cam_antenna) {
  return new ceres::AutoDiffCostFunction<GnssFactor, 3, 4, 3>(
      new GnssFactor(p_world_fix, covariance_m2, p_cam_antenna));
}

ceres::CostFunction* FloatGnssFactor::Create(const Eigen::Vector3d& p_world_fix_a,
                                             const Eigen::Vector3d& p_world_fix_b,
                                             const Eigen::Matrix3d& covariance_b_m2,
                                             double phi,
                                             const Eigen::Vector3d& p_cam_antenna) {
  return new ceres::AutoDiffCostFunction<FloatGnssFactor, 3, 4, 3, 4, 3>(
      new FloatGnssFactor(p_world_fix_a, p_world_fix_b, covariance_b_m2, phi, p_cam_antenna));
}

}  // namespace semroad
