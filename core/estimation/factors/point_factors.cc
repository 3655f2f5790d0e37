// The factors' Create functions, out of line: each factor's autodiff is compiled once, here.

#include "core/estimation/factors/point_factors.h"

#include <ceres/autodiff_cost_function.h>

namespace semroad {

ceres::CostFunction* PointReprojectionFactor::Create(const Eigen::Vector2d& pixel,
                                                     double sigma_px,
                                                     const PinholeRadtanCamera& camera) {
  return new ceres::AutoDiffCostFunction<PointReprojectionFactor, 2, 4, 3, 4, 3, 3>(
      new PointReprojectionFactor(pixel, sigma_px, camera));
}

ceres::CostFunction* AnchorReprojectionFactor::Create(const Eigen::Vector2d& pixel,
                                                      double sigma_px,
                                                      const PinholeRadtanCamera& camera) {
  return new ceres::AutoDiffCostFunction<AnchorReprojectionFactor, 2, 3>(
      new AnchorReprojectionFactor(pixel, sigma_px, camera));
}

ceres::CostFunction* GroundCoplanarFactor::Create(double sigma_m) {
  return new ceres::AutoDiffCostFunction<GroundCoplanarFactor, 1, 4, 4, 3, 4, 3, 3>(
      new GroundCoplanarFactor(sigma_m));
}

ceres::CostFunction* GroundAnchorCoplanarFactor::Create(double sigma_m) {
  return new ceres::AutoDiffCostFunction<GroundAnchorCoplanarFactor, 1, 4, 3>(
      new GroundAnchorCoplanarFactor(sigma_m));
}

ceres::CostFunction* RoadContactFactor::Create(const Eigen::Vector3d& road_under_camera,
                                               double sigma_m) {
  return new ceres::AutoDiffCostFunction<RoadContactFactor, 1, 4>(
      new RoadContactFactor(road_under_camera, sigma_m));
}

ceres::CostFunction* RoadLevelAcrossFactor::Create(const Eigen::Vector3d& body_lateral_in_camera,
                                                   double sigma_rad) {
  return new ceres::AutoDiffCostFunction<RoadLevelAcrossFactor, 1, 4>(
      new RoadLevelAcrossFactor(body_lateral_in_camera, sigma_rad));
}

ceres::CostFunction* VerticalCoplanarFactor::Create(double sigma_m) {
  return new ceres::AutoDiffCostFunction<VerticalCoplanarFactor, 1, 2, 4, 3, 3>(
      new VerticalCoplanarFactor(sigma_m));
}

ceres::CostFunction* PanelFacingFactor::Create(const Eigen::Vector2d& across, double sigma_rad) {
  return new ceres::AutoDiffCostFunction<PanelFacingFactor, 1, 2>(
      new PanelFacingFactor(across, sigma_rad));
}

ceres::CostFunction* UprightPoleFactor::Create(double sigma_m) {
  return new ceres::AutoDiffCostFunction<UprightPoleFactor, 2, 4, 3, 3, 4, 3, 3>(
      new UprightPoleFactor(sigma_m));
}

ceres::CostFunction* UprightPoleSameAnchorFactor::Create(double sigma_m) {
  return new ceres::AutoDiffCostFunction<UprightPoleSameAnchorFactor, 2, 4, 3, 3>(
      new UprightPoleSameAnchorFactor(sigma_m));
}

}  // namespace semroad
