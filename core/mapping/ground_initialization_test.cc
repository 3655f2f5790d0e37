// The initial ground planes of Sec. II-F on a road tilted against the car: from ground-sign
// points where they spread across the road, else from road corners matched into the next
// keyframe, else the extrinsics' plane.

#include "core/mapping/ground_initialization.h"

#include <gtest/gtest.h>

#include "core/estimation/manifolds.h"
#include "core/geometry/random.h"
#include "tests/test_camera.h"

namespace semroad {
namespace {

// The car on level ground (the body frame is the world's), camera 1.5 m up looking along x;
// two keyframes a metre apart. The road ahead rises by `pitch_deg` from the point under the
// camera (x = 0): the extrinsics' plane (z = 0) is off by that tilt.
struct TiltedRoad {
  PinholeRadtanCamera camera = testing::TestCamera640x400();
  SE3 T_body_cam;
  std::vector<KeyframeState> keyframes;
  Eigen::Vector3d normal_world;  // of the true road, up

  explicit TiltedRoad(double pitch_deg) {
    Eigen::Matrix3d R;
    R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    T_body_cam = MakeSE3(Eigen::Quaterniond(R), Eigen::Vector3d(0.0, 0.0, 1.5));
    for (int k = 0; k < 2; ++k) {
      KeyframeState s;
      s.q_world_cam = Eigen::Quaterniond(R);
      s.p_world_cam = Eigen::Vector3d(k, 0.0, 1.5);
      keyframes.push_back(s);
    }
    const double pitch = pitch_deg * M_PI / 180.0;
    normal_world = Eigen::Vector3d(-std::sin(pitch), 0.0, std::cos(pitch));
  }
  // The road point at (x, y), on the tilted plane through the origin.
  Eigen::Vector3d RoadPoint(double x, double y) const {
    return {x, y, -(normal_world.x() * x) / normal_world.z()};
  }
  // A ground-sign landmark at a world point, anchored and seen in keyframe 0.
  SemanticLandmark Sign(const Eigen::Vector3d& p_world) const {
    SemanticLandmark l;
    l.semantic_class = SemanticClass::kArrowStraight;
    l.anchor = 0;
    l.triangulated = true;
    const Eigen::Vector3d p = Inverse(keyframes[0].T_world_cam()) * p_world;
    l.point << p.x() / p.z(), p.y() / p.z(), 1.0 / p.z();
    l.observations.push_back({0, *camera.Project(p), 1.0});
    return l;
  }
  // Keyframe k's plane's tilt from the true road, degrees.
  double TiltErrorDeg(const InitialGroundPlanes& planes, size_t k) const {
    const Eigen::Vector3d n = keyframes[k].q_world_cam * planes.planes[k].head<3>();
    return std::acos(std::min(1.0, n.dot(normal_world))) * 180.0 / M_PI;
  }
  InitialGroundPlanes Initialize(const std::vector<SemanticLandmark>& landmarks,
                                 const RoadMatches& matches = {}) const {
    GroundInitOptions options;
    options.from_ground_signs = options.from_road_corners = true;
    return InitializeGroundPlanes(keyframes, camera, T_body_cam, landmarks, {matches, {}}, options);
  }
};

TEST(GroundInitializationTest, GroundSignsSpreadAcrossTheRoadGiveItsTilt) {
  const TiltedRoad road(2.0);
  std::vector<SemanticLandmark> signs;
  for (double x : {5.0, 7.0, 9.0, 11.0})
    for (double y : {-2.0, 0.0, 2.0}) signs.push_back(road.Sign(road.RoadPoint(x, y)));
  const InitialGroundPlanes planes = road.Initialize(signs);
  ASSERT_EQ(planes.sources[0], GroundPlaneSource::kGroundSigns);
  // Exact points fit their plane exactly: rounding only.
  EXPECT_LT(road.TiltErrorDeg(planes, 0), 1e-6);
  // The second keyframe saw no sign and has no later keyframe to match into.
  EXPECT_EQ(planes.sources[1], GroundPlaneSource::kExtrinsics);
  EXPECT_NEAR(road.TiltErrorDeg(planes, 1), 2.0, 1e-9);
}

TEST(GroundInitializationTest, WithoutSourcesEveryPlaneIsTheExtrinsics) {
  const TiltedRoad road(2.0);
  std::vector<SemanticLandmark> signs;
  for (double x : {5.0, 8.0, 11.0})
    for (double y : {-2.0, 2.0}) signs.push_back(road.Sign(road.RoadPoint(x, y)));
  const InitialGroundPlanes planes = InitializeGroundPlanes(
      road.keyframes, road.camera, road.T_body_cam, signs, {{}, {}}, GroundInitOptions{});
  EXPECT_EQ(planes.CountBySource(), (std::map<std::string, int>{{"extrinsics", 2}}));
  EXPECT_NEAR(road.TiltErrorDeg(planes, 0), 2.0, 1e-9);
}

TEST(GroundInitializationTest, SignsAlongOneLineOrTooSteepAreNotBelieved) {
  // Points along one line leave the road's roll open (their spread across is 0 < 1 m).
  const TiltedRoad road(2.0);
  std::vector<SemanticLandmark> line;
  for (double x : {5.0, 6.0, 7.0, 8.0, 9.0}) line.push_back(road.Sign(road.RoadPoint(x, 0.0)));
  EXPECT_EQ(road.Initialize(line).sources[0], GroundPlaneSource::kExtrinsics);
  // A road 12 degrees steeper than the car's is more likely wrong points (max_tilt_deg 8).
  const TiltedRoad steep(12.0);
  std::vector<SemanticLandmark> signs;
  for (double x : {5.0, 8.0, 11.0})
    for (double y : {-2.0, 2.0}) signs.push_back(steep.Sign(steep.RoadPoint(x, y)));
  EXPECT_EQ(steep.Initialize(signs).sources[0], GroundPlaneSource::kExtrinsics);
}

TEST(GroundInitializationTest, RoadCornersMatchedIntoTheNextKeyframeGiveItsTiltDespiteOutliers) {
  const TiltedRoad road(2.0);
  Random random(7);
  RoadMatches matches;
  const SE3 T_cam0_world = Inverse(road.keyframes[0].T_world_cam());
  const SE3 T_cam1_world = Inverse(road.keyframes[1].T_world_cam());
  for (int i = 0; i < 60; ++i) {
    const Eigen::Vector3d p = road.RoadPoint(random.Uniform(4.0, 18.0), random.Uniform(-4.0, 4.0));
    const auto a = road.camera.Project(T_cam0_world * p);
    auto b = road.camera.Project(T_cam1_world * p);
    ASSERT_TRUE(a && b);
    // One match in four is wrong by 5 to 20 px: RANSAC must leave it out.
    if (i % 4 == 3) *b += Eigen::Vector2d(random.Uniform(5.0, 20.0), random.Uniform(-20.0, 20.0));
    matches.pixels_a.push_back(*a);
    matches.pixels_b.push_back(*b);
  }
  const InitialGroundPlanes planes = road.Initialize({}, matches);
  ASSERT_EQ(planes.sources[0], GroundPlaneSource::kRoadCorners);
  // Exact inliers: the least-squares plane is the true one to rounding (float pixels in RANSAC
  // only pick the inliers).
  EXPECT_LT(road.TiltErrorDeg(planes, 0), 1e-6);
  const GroundPlane fitted =
      GroundPlane::FromNormalOffset(planes.planes[0].head<3>(), planes.planes[0][3]);
  EXPECT_NEAR(fitted.d_m, 1.5 * road.normal_world.z(), 1e-9);  // the camera 1.5 m above x = 0
  EXPECT_EQ(planes.CountBySource().at("road_corners"), 1);
}

}  // namespace
}  // namespace semroad
