#include "core/geometry/ground_plane.h"

#include <gtest/gtest.h>

#include <cmath>

namespace semroad {
namespace {

TEST(GroundPlane, NormalOffsetRoundTrip) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.1, -0.95, -0.2).normalized();
  const GroundPlane g = GroundPlane::FromNormalOffset(n * 3.0, 4.5);  // scaled: n^T x + 1.5 = 0
  EXPECT_LT((g.Normal() - n).norm(), 1e-12);
  EXPECT_NEAR(g.d_m, 1.5, 1e-12);
}

TEST(GroundPlane, CameraLookingAtFlatRoad) {
  // Camera frame: y down. A camera 1.5 m above the road has the road at y = +1.5.
  const GroundPlane road =
      GroundPlane::FromNormalPoint(Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 1.5, 0));
  EXPECT_NEAR(road.SignedDistance(Eigen::Vector3d(3, 1.5, 20)), 0.0, 1e-12);
  EXPECT_NEAR(road.SignedDistance(Eigen::Vector3d::Zero()), 1.5, 1e-12);  // camera above
  // A ray 0.1 down per unit forward meets the road at depth 15 m.
  const auto depth = road.IntersectRay(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0.1, 1.0));
  ASSERT_TRUE(depth.has_value());
  EXPECT_NEAR(*depth, 15.0, 1e-12);
  // A ray above the horizon never meets it (z_p > 0 only, Sec. II-D).
  EXPECT_FALSE(road.IntersectRay(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, -0.1, 1)).has_value());
}

}  // namespace
}  // namespace semroad
