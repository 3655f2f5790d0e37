#include "core/tracking/frame_tracker.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "tests/test_camera.h"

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

// A street lamp's detection: base, top and head, the arm reaching 60 px to the right.
ObjectDetection Lamp() {
  ObjectDetection lamp;
  lamp.semantic_class = SemanticClass::kStreetLamp;
  lamp.box = {95, 95, 170, 305};
  lamp.keypoints = {{0, {100, 300}, 2.0}, {1, {100, 100}, 2.0}, {2, {160, 100}, 2.0}};
  return lamp;
}

TEST(ObjectMaskTest, CoversTheLampsSkeletonNotTheSkyBelowItsArm) {
  const cv::Rect box(95, 95, 76, 211);
  const cv::Mat mask = ObjectMask(Lamp(), box);
  ASSERT_EQ(mask.size(), box.size());
  const auto at = [&](int u, int v) { return mask.at<uint8_t>(v - box.y, u - box.x) > 0; };
  EXPECT_TRUE(at(100, 200));   // on the pole
  EXPECT_TRUE(at(130, 100));   // on the arm
  EXPECT_TRUE(at(160, 104));   // at the head
  EXPECT_FALSE(at(150, 250));  // the background inside the box
  EXPECT_FALSE(at(130, 130));
}

TEST(FrameTrackerTest, FindsNewCornersOnlyOnPoleObjectsWhenAskedTo) {
  // A checkerboard everywhere: corners all over the image. With points_per_object, the tracker
  // takes at most that many, all on the lamp; without, it takes the whole image's.
  cv::Mat image(400, 640, CV_8U);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u)
      image.at<uint8_t>(v, u) = ((u / 12 + v / 12) % 2) * 200 + 20;
  }
  FrameDetections detections;
  detections.objects = {Lamp()};
  TrackerOptions options;
  options.points_per_object = 10;
  FrameTracker on_objects(
      testing::TestCamera640x400(),
      GroundPlane::FromNormalPoint(Eigen::Vector3d::UnitY(), Eigen::Vector3d(0, 1.5, 0)), options);
  const TrackedFrame tracked = on_objects.Track(image, detections, SE3::Identity());
  const cv::Rect box(95, 95, 76, 211);
  const cv::Mat mask = ObjectMask(Lamp(), box);
  EXPECT_GT(tracked.points.size(), 3u);
  EXPECT_LE(tracked.points.size(), 10u);
  for (const TrackedPoint& p : tracked.points) {
    const cv::Point q(static_cast<int>(p.pixel.x()), static_cast<int>(p.pixel.y()));
    ASSERT_TRUE(box.contains(q)) << p.pixel.transpose();
    EXPECT_GT(mask.at<uint8_t>(q - box.tl()), 0) << p.pixel.transpose();
  }
  FrameTracker everywhere(
      testing::TestCamera640x400(),
      GroundPlane::FromNormalPoint(Eigen::Vector3d::UnitY(), Eigen::Vector3d(0, 1.5, 0)));
  EXPECT_GT(everywhere.Track(image, detections, SE3::Identity()).points.size(), 400u);
}

// A dash start's corner pair (indices 0, 1) at `u`, `v`.
LaneCornerPair DashStart(double u, double v) {
  LaneCornerPair pair;
  pair.corners[0].index = 0;
  pair.corners[0].pixel = Eigen::Vector2d(u, v);
  pair.corners[1].index = 1;
  pair.corners[1].pixel = Eigen::Vector2d(u + 2.0, v);
  return pair;
}

TEST(FrameTrackerTest, DashCornersCrowdedWithinTheGateStartNoTrack) {
  // Far off, two dash starts 2 px apart (within the 5 px gate): either could be taken for the
  // other, so neither starts a track; one 40 px away does. Without the rule all three do.
  const cv::Mat image(400, 640, CV_8U, cv::Scalar(100));
  FrameDetections detections;
  detections.corner_pairs = {DashStart(300, 200), DashStart(302, 200), DashStart(340, 200)};
  const GroundPlane road =
      GroundPlane::FromNormalPoint(Eigen::Vector3d::UnitY(), Eigen::Vector3d(0, 1.5, 0));
  FrameTracker tracker(testing::TestCamera640x400(), road);
  const TrackedFrame tracked = tracker.Track(image, detections, SE3::Identity());
  ASSERT_EQ(tracked.detections.corner_pairs.size(), 3u);
  EXPECT_EQ(tracked.detections.corner_pairs[0].track_id, -1);
  EXPECT_EQ(tracked.detections.corner_pairs[1].track_id, -1);
  EXPECT_GE(tracked.detections.corner_pairs[2].track_id, 0);
  TrackerOptions options;
  options.skip_crowded_corners = false;
  FrameTracker every(testing::TestCamera640x400(), road, options);
  for (const LaneCornerPair& c :
       every.Track(image, detections, SE3::Identity()).detections.corner_pairs)
    EXPECT_GE(c.track_id, 0);
}

}  // namespace
}  // namespace semroad
