#include "core/geometry/curve_projection.h"

#include <gtest/gtest.h>

#include "tests/test_camera.h"

namespace semroad {
namespace {

TEST(CurveProjection, ProjectedPointsLieOnThePolylinesAndOffsetsMeasureInPixels) {
  const PinholeRadtanCamera camera = testing::TestCamera640x400();
  // A straight lane edge 1.5 m below and 2 m right of the camera, from 2 m to 60 m ahead
  // (camera frame: x right, y down, z forward; world = camera here).
  const CatmullRomSpline lane(
      {{2, 1.5, -5}, {2, 1.5, 2}, {2, 1.5, 20}, {2, 1.5, 40}, {2, 1.5, 60}, {2, 1.5, 80}});
  const auto polylines = ProjectCurve(lane, SE3::Identity(), camera);
  ASSERT_FALSE(polylines.empty());
  for (double z : {5.0, 12.5, 33.0}) {
    const Eigen::Vector2d pixel = *camera.Project(Eigen::Vector3d(2, 1.5, z));
    // Sampling every 0.25 m keeps chords within 0.05 px of the distorted curve here.
    EXPECT_LT(PixelDistanceToCurve(pixel, polylines), 0.05) << "z=" << z;
    // 7 px off the curve, perpendicular to its local image direction, is 7 px away.
    const Eigen::Vector2d along =
        (*camera.Project(Eigen::Vector3d(2, 1.5, z + 0.1)) - pixel).normalized();
    const Eigen::Vector2d normal(-along.y(), along.x());
    EXPECT_NEAR(PixelDistanceToCurve(pixel + 7.0 * normal, polylines), 7.0, 0.1) << "z=" << z;
  }
  // Behind the camera nothing projects.
  EXPECT_TRUE(
      ProjectCurve(lane, MakeSE3(Eigen::Quaterniond(0, 0, 1, 0), Eigen::Vector3d::Zero()), camera)
          .empty());
}

TEST(CurveProjection, TemplatedProjectionMatchesTheCamera) {
  PinholeRadtanCamera camera = testing::TestCamera640x400();
  camera.fx = 381;  // unequal focal lengths and an off-centre principal point
  camera.fy = 379;
  camera.cx = 320.1;
  const Eigen::Vector3d p(1.2, -0.7, 6.5);
  Eigen::Vector2d templated;
  ASSERT_TRUE(ProjectRadtan(camera, p, &templated));
  EXPECT_LT((templated - *camera.Project(p)).norm(), 1e-12);
}

}  // namespace
}  // namespace semroad
