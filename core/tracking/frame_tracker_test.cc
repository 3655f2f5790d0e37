#include "core/tracking/frame_tracker.h"

#include <gtest/gtest.h>

namespace semroad {
namespace {

TEST(PolylineIouTest, ParallelBandsOverlapByWhatTheyShare) {
  // Two horizontal 100 px lines d apart, bands 5 px wide: they share (5 - d) across, so the IoU
  // is (5 - d) / (5 + d) (exact up to the ends' sampling).
  const double w = 5.0;
  for (double d : {0.0, 1.0, 2.5, 4.0, 6.0}) {
    const std::vector<Eigen::Vector2d> a = {{0, 0}, {50, 0}, {100, 0}};
    const std::vector<Eigen::Vector2d> b = {{0, d}, {100, d}};
    const double expected = d < w ? (w - d) / (w + d) : 0.0;
    EXPECT_NEAR(PolylineIou(a, b, w), expected, 1e-9) << "offset " << d;
    EXPECT_NEAR(PolylineIou(b, a, w), expected, 1e-9) << "offset " << d;
  }
  // Half the length in common: the union holds both whole bands. Distances to a polyline's end
  // are to its end point, so the overlap reaches a few pixels past each end (measured 0.355).
  EXPECT_NEAR(PolylineIou({{0, 0}, {100, 0}}, {{50, 0}, {150, 0}}, w), 50.0 / 150.0, 0.03);
  EXPECT_EQ(PolylineIou({{0, 0}, {100, 0}}, {{0, 50}, {100, 50}}, w), 0.0);
}

TEST(ConvexIouTest, ShiftedSquares) {
  const std::vector<Eigen::Vector2d> a = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  const std::vector<Eigen::Vector2d> b = {{5, 0}, {15, 0}, {15, 10}, {5, 10}};
  EXPECT_NEAR(ConvexIou(a, b), 50.0 / 150.0, 1e-6);
  EXPECT_NEAR(ConvexIou(a, a), 1.0, 1e-6);
  EXPECT_EQ(ConvexIou(a, {{20, 20}, {30, 20}, {30, 30}}), 0.0);
}

TEST(GroundPlaneFromExtrinsicsTest, TheRoadLiesBelowTheCamera) {
  // A camera 1.5 m up, level, looking along the body's x axis (camera z forward, y down).
  SE3 T_body_cam = SE3::Identity();
  T_body_cam.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T_body_cam.translation() = Eigen::Vector3d(1.8, 0, 1.5);
  const GroundPlane G = GroundPlaneFromExtrinsics(T_body_cam);
  // A point 10 m ahead on the road is 1.5 m below the camera: y = +1.5 in the camera frame.
  EXPECT_NEAR(G.SignedDistance(Eigen::Vector3d(0.3, 1.5, 10.0)), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(G.SignedDistance(Eigen::Vector3d::Zero())), 1.5, 1e-12);
}

}  // namespace
}  // namespace semroad
