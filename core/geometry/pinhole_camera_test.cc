#include "core/geometry/pinhole_camera.h"

#include <gtest/gtest.h>

#include "core/geometry/random.h"
#include "tests/test_camera.h"

namespace semroad {
namespace {

PinholeRadtanCamera TestCamera() { return testing::TestCamera640x400().Scaled(2.0); }  // 1280x800

TEST(PinholeRadtanCamera, ProjectUnprojectRoundTrip) {
  const PinholeRadtanCamera camera = TestCamera();
  ASSERT_EQ(camera.Check(), "");
  Random random(11);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d pixel(random.Uniform(0, camera.width - 1),
                                random.Uniform(0, camera.height - 1));
    const Eigen::Vector3d ray = camera.Unproject(pixel);
    const auto back = camera.Project(ray * random.Uniform(1, 80));
    ASSERT_TRUE(back.has_value());
    EXPECT_LT((*back - pixel).norm(), 1e-8);  // px: the undistortion iterates to 1e-14
  }
}

TEST(PinholeRadtanCamera, JacobianMatchesFiniteDifferences) {
  const PinholeRadtanCamera camera = TestCamera();
  Random random(12);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d p(random.Uniform(-3, 3), random.Uniform(-2, 2), random.Uniform(2, 30));
    Eigen::Matrix<double, 2, 3> J;
    const Eigen::Vector2d pixel = *camera.Project(p, &J);
    for (int k = 0; k < 3; ++k) {
      constexpr double kStep = 1e-6;
      Eigen::Vector3d dp = Eigen::Vector3d::Zero();
      dp[k] = kStep;
      const Eigen::Vector2d numeric =
          (*camera.Project(p + dp) - *camera.Project(p - dp)) / (2 * kStep);
      // Central differences are accurate to ~1e-6 relative here.
      EXPECT_LT((numeric - J.col(k)).norm(), 1e-5 * (1.0 + J.col(k).norm())) << pixel.transpose();
    }
  }
}

TEST(PinholeRadtanCamera, BehindCameraIsRejected) {
  EXPECT_FALSE(TestCamera().Project(Eigen::Vector3d(0, 0, -1)).has_value());
  EXPECT_FALSE(TestCamera().Project(Eigen::Vector3d(1, 0, 0)).has_value());
}

TEST(PinholeRadtanCamera, ScaledKeepsRaysOfPixelCentres) {
  const PinholeRadtanCamera full = TestCamera();
  const PinholeRadtanCamera half = full.Scaled(0.5);
  EXPECT_EQ(half.width, 640);
  EXPECT_EQ(half.height, 400);
  // The corner of the image maps to the same ray at both resolutions.
  const Eigen::Vector3d ray_full = full.Unproject(Eigen::Vector2d(-0.5, -0.5));
  const Eigen::Vector3d ray_half = half.Unproject(Eigen::Vector2d(-0.5, -0.5));
  EXPECT_LT((ray_full - ray_half).norm(), 1e-12);
}

TEST(PinholeRadtanCamera, CheckNamesTheProblem) {
  PinholeRadtanCamera c = TestCamera();
  c.fx = -1;
  EXPECT_NE(c.Check().find("focal"), std::string::npos);
}

}  // namespace
}  // namespace semroad
