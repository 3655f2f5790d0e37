#include "core/tracking/ground_reprojection.h"

#include <gtest/gtest.h>

namespace semroad {
namespace {

TEST(GroundReprojectionTest, GroundPointsFollowTheCameraMotion) {
  PinholeRadtanCamera camera;
  camera.width = 640;
  camera.height = 400;
  camera.fx = camera.fy = 380;
  camera.cx = 319.5;
  camera.cy = 199.5;
  camera.k1 = -0.28;
  camera.k2 = 0.07;
  // Camera 1.5 m above flat ground (y down in the camera frame), pitched down 5 degrees.
  const Eigen::Matrix3d R_cam_level =
      Eigen::AngleAxisd(5.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const GroundPlane G = GroundPlane::FromNormalPoint(R_cam_level * Eigen::Vector3d(0, -1, 0),
                                                     R_cam_level * Eigen::Vector3d(0, 1.5, 0));
  // One metre forward with a slight turn between the frames.
  SE3 T_cam0_cam1 = SE3::Identity();
  T_cam0_cam1.linear() = Eigen::AngleAxisd(0.02, G.Normal()).toRotationMatrix();
  T_cam0_cam1.translation() = R_cam_level * Eigen::Vector3d(0.05, 0, 1.0);
  const SE3 T_cam1_cam0 = Inverse(T_cam0_cam1);
  int compared = 0;
  for (double x : {-4.0, -1.0, 0.5, 3.0}) {
    for (double z : {5.0, 10.0, 25.0}) {
      const Eigen::Vector3d p_cam0 = R_cam_level * Eigen::Vector3d(x, 1.5, z);  // on the ground
      const auto pixel0 = camera.Project(p_cam0);
      const auto pixel1 = camera.Project(T_cam1_cam0 * p_cam0);
      ASSERT_TRUE(pixel0 && pixel1);
      const auto reprojected = ReprojectGroundPixel(camera, G, T_cam1_cam0, *pixel0);
      ASSERT_TRUE(reprojected);
      EXPECT_LT((*reprojected - *pixel1).norm(), 1e-6);  // exact up to the undistortion's 1e-12
      ++compared;
    }
  }
  EXPECT_EQ(compared, 12);
  // Sky pixels have no ground depth (z_p <= 0).
  EXPECT_FALSE(ReprojectGroundPixel(camera, G, T_cam1_cam0, Eigen::Vector2d(320, 20)));
}

}  // namespace
}  // namespace semroad
