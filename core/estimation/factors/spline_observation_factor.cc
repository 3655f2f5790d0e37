// The factors' Create functions, out of line: each factor's autodiff is compiled once, here.

#include "core/estimation/factors/spline_observation_factor.h"

#include <ceres/autodiff_cost_function.h>

namespace semroad {

ceres::CostFunction* SplineObservationFactor::Create(const Eigen::Vector2d& pixel,
                                                     double sigma_px,
                                                     int segment,
                                                     double tension,
                                                     const PinholeRadtanCamera& camera) {
  return new ceres::AutoDiffCostFunction<SplineObservationFactor, 2, 4, 3, 3, 3, 3, 3, 1>(
      new SplineObservationFactor(pixel, sigma_px, segment, tension, camera));
}

ceres::CostFunction* SplineCoplanarFactor::Create(int segment, double tension, double sigma_m) {
  return new ceres::AutoDiffCostFunction<SplineCoplanarFactor, 1, 4, 4, 3, 3, 3, 3, 3, 1>(
      new SplineCoplanarFactor(segment, tension, sigma_m));
}

}  // namespace semroad
