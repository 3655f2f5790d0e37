#include "sensors/rig.h"

#include <gtest/gtest.h>

#include <cmath>

namespace semroad::sensors {
namespace {

TEST(Rig, DefaultCameraSeesTheRoadAheadBelowTheHorizon) {
  const Rig rig = DefaultRig();
  ASSERT_EQ(rig.Check(), "");
  EXPECT_NEAR(rig.T_body_cam.linear().determinant(), 1.0, 1e-12);
  // A point on the road 10 m ahead of the camera (8.5 deg below its height, more than the 5 deg
  // pitch) projects below the image centre, in the middle column up to the tangential distortion
  // (1e-3 px); a point 1 km ahead at camera height projects above the centre.
  const SE3 T_cam_body = Inverse(rig.T_body_cam);
  const auto road = rig.camera.Project(T_cam_body * Eigen::Vector3d(11.8, 0, 0));
  ASSERT_TRUE(road.has_value());
  EXPECT_GT(road->y(), rig.camera.cy);
  EXPECT_NEAR(road->x(), rig.camera.cx, 1e-3);
  const auto far = rig.camera.Project(T_cam_body * Eigen::Vector3d(1000, 0, 1.5));
  ASSERT_TRUE(far.has_value());
  // tan(5 deg) * fx = 66.5 px above the centre (distortion changes it by under a pixel there).
  EXPECT_NEAR(rig.camera.cy - far->y(), std::tan(5.0 * M_PI / 180.0) * rig.camera.fy, 1.0);
  // A point to the body's left appears left in the image.
  const auto left = rig.camera.Project(T_cam_body * Eigen::Vector3d(20, 3, 0));
  EXPECT_LT(left->x(), rig.camera.cx);
}

}  // namespace
}  // namespace semroad::sensors
