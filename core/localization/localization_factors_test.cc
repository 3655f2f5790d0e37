#include "core/localization/localization_factors.h"

#include <gtest/gtest.h>

#include <memory>

namespace semroad {
namespace {

// The camera of the rigs: x right, y down, z forward, on a body with x forward, z up.
Eigen::Matrix3d RCamBody() {
  Eigen::Matrix3d R_body_cam;
  R_body_cam << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return R_body_cam.transpose();
}

Eigen::Vector2d Residual(const Eigen::Quaterniond& q_map_cam, const Eigen::Vector3d& v_map) {
  const std::unique_ptr<ceres::CostFunction> cost(NonholonomicFactor::Create(RCamBody(), 0.1));
  double motion[9] = {v_map.x(), v_map.y(), v_map.z(), 0, 0, 0, 0, 0, 0};
  const double* blocks[2] = {q_map_cam.coeffs().data(), motion};
  Eigen::Vector2d r;
  EXPECT_TRUE(cost->Evaluate(blocks, r.data(), nullptr));
  return r;
}

// A car heading north-east at 12 m/s: moving along its nose costs nothing whatever its heading;
// a sideways or vertical velocity costs its size in sigmas (0.1 m/s).
TEST(NonholonomicFactorTest, WeighsOnlyTheSidewaysAndVerticalVelocity) {
  const Eigen::Quaterniond R_map_body(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond q_map_cam(R_map_body.toRotationMatrix() * RCamBody().transpose());
  const Eigen::Vector3d forward = R_map_body * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d left = R_map_body * Eigen::Vector3d::UnitY();
  EXPECT_LT(Residual(q_map_cam, 12.0 * forward).norm(), 1e-12);
  EXPECT_LT(Residual(q_map_cam, -3.0 * forward).norm(), 1e-12);  // reversing is allowed
  const Eigen::Vector2d slide = Residual(q_map_cam, 12.0 * forward + 0.3 * left);
  EXPECT_NEAR(slide.x(), 3.0, 1e-9);
  EXPECT_NEAR(slide.y(), 0.0, 1e-9);
  const Eigen::Vector2d lift = Residual(q_map_cam, 12.0 * forward + Eigen::Vector3d(0, 0, 0.2));
  EXPECT_NEAR(lift.x(), 0.0, 1e-9);
  EXPECT_NEAR(lift.y(), 2.0, 1e-9);
}

}  // namespace
}  // namespace semroad
