#include "core/localization/map_matcher.h"

#include <gtest/gtest.h>

namespace semroad {
namespace {

// A straight road along the map's x axis, the camera looking down it: camera z = map x,
// camera x = map -y, camera y = map -z.
SE3 CameraAt(double x, double y = 0.0, double yaw_rad = 0.0) {
  Eigen::Matrix3d R_map_cam;
  R_map_cam << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return MakeSE3(Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                                    Eigen::Quaterniond(R_map_cam)),
                 Eigen::Vector3d(x, y, 1.5));
}

PinholeRadtanCamera Camera() {
  PinholeRadtanCamera c;
  c.fx = c.fy = 320.0;
  c.cx = 320.0;
  c.cy = 200.0;
  return c;
}

struct Scene {
  SemanticMap map;
  std::vector<std::vector<int>> landmarks_of_entity;
};

// Lamps (two keypoints) and signs (four corners) alternating along the right side, five
// entities, 14 landmarks, all seen by one observer; and optionally a dashed line's corners.
Scene MakeScene(bool with_dashes) {
  Scene s;
  s.map.observers.push_back({});
  s.map.observers[0].p_world_cam = Eigen::Vector3d(0, 0, 1.5);
  const auto add = [&](SemanticClass c, int index, const Eigen::Vector3d& p, int entity) {
    MapLandmark l;
    l.semantic_class = c;
    l.index = index;
    l.p_world = p;
    l.observers = {0};
    l.entity = entity;
    s.map.landmarks.push_back(l);
    if (static_cast<int>(s.landmarks_of_entity.size()) <= entity)
      s.landmarks_of_entity.resize(entity + 1);
    s.landmarks_of_entity[entity].push_back(static_cast<int>(s.map.landmarks.size()) - 1);
  };
  for (int e = 0; e < 5; ++e) {
    const double x = 25.0 + 9.0 * e;
    if (e % 2 == 0) {
      add(SemanticClass::kStreetLamp, 0, {x, -6.0, 0.0}, e);
      add(SemanticClass::kStreetLamp, 1, {x, -6.0, 8.0}, e);
    } else {
      for (int c = 0; c < 4; ++c)
        add(SemanticClass::kSignPole, c, {x, -5.0 - 0.8 * (c == 1 || c == 2), 2.5 + 0.8 * (c >= 2)},
            e);
    }
  }
  if (with_dashes)
    for (int d = 0; d < 12; ++d)
      for (int c = 0; c < 2; ++c)
        add(SemanticClass::kLaneDashed, c, {10.0 + 6.0 * d, -1.75 - 0.1 * c, 0.0}, 5 + d);
  return s;
}

// What a frame detects: the keypoints of the given landmarks, projected exactly.
FrameDetections Detect(const Scene& s, const SE3& T_map_cam, const std::vector<int>& landmarks) {
  FrameDetections d;
  const PinholeRadtanCamera camera = Camera();
  const SE3 T_cam_map = Inverse(T_map_cam);
  for (int l : landmarks) {
    const MapLandmark& m = s.map.landmarks[l];
    const std::optional<Eigen::Vector2d> px = camera.Project(T_cam_map * m.p_world);
    if (!px || !camera.InImage(*px)) continue;
    if (m.semantic_class == SemanticClass::kLaneDashed) {
      // A dash end: corners 0 and 1, the landmarks of its entity in order.
      if (d.corner_pairs.empty() || d.corner_pairs.back().corners[1].index >= 0) {
        d.corner_pairs.emplace_back();
        d.corner_pairs.back().corners[1].index = -1;
      }
      d.corner_pairs.back().corners[m.index] = {m.index, *px, 1.0};
      continue;
    }
    ObjectDetection o;
    o.semantic_class = m.semantic_class;
    o.keypoints.push_back({m.index, *px, 1.0});
    d.objects.push_back(o);
  }
  return d;
}

// The prior a consumer fix gives, the same error for every frame of the window (its poses are
// off together, in the map's frame): 2 degrees of heading about the newest camera, which moves
// 1.5 m ahead and 2 m to the side.
SE3 PriorError(const SE3& T_map_newest) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.035, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d c = T_map_newest.translation();
  return MakeSE3(Eigen::Quaterniond(R), c + Eigen::Vector3d(1.5, 2.0, 0.0) - R * c);
}

// Five frames `spacing_m` apart along the road, frame k seeing only entity k.
std::vector<FrameDetections> FramesEachSeeingOneEntity(const Scene& s, double spacing_m) {
  std::vector<FrameDetections> detections;
  for (int k = 0; k < 5; ++k)
    detections.push_back(Detect(s, CameraAt(spacing_m * k), s.landmarks_of_entity[k]));
  return detections;
}

// Five frames a metre apart, each seeing one entity (the image detector's recall): no frame
// alone has 12 landmarks from 5 entities; pooled, with the poses the window holds (exact relative
// to each other, all off alike by the GPS's error), they give the pose of the newest.
TEST(MapMatcherTest, PooledFramesFindThePoseNoSingleFrameHolds) {
  const Scene s = MakeScene(/*with_dashes=*/false);
  const MapMatcher matcher(s.map, Camera(), MatcherOptions{});
  const std::vector<FrameDetections> detections = FramesEachSeeingOneEntity(s, 1.0);
  std::vector<SearchView> views;
  for (int k = 0; k < 5; ++k)
    views.push_back({&detections[k], PriorError(CameraAt(4)) * CameraAt(k)});

  const LocalSearchResult alone = matcher.LocalSearch({views.back()}, {0});
  EXPECT_FALSE(alone.found);

  const LocalSearchResult pooled = matcher.LocalSearch(views, {0});
  ASSERT_TRUE(pooled.found) << pooled.reason;
  EXPECT_EQ(pooled.inliers, 14);
  EXPECT_EQ(pooled.entities, 5);
  // Exact pixels and exact relative poses: the pose to a millimetre (the solver's own precision
  // is far below; the tolerance only allows the refinement's stopping rule).
  const SE3 truth = CameraAt(4);
  EXPECT_LT((pooled.T_map_cam.translation() - truth.translation()).norm(), 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(pooled.T_map_cam.linear().transpose() * truth.linear()).angle(),
            1e-4);
  // The matches are the newest frame's own: its one lamp's two keypoints.
  EXPECT_EQ(pooled.matches.landmarks.size(), 2u);
}

// Pooled frames hold together through their relative poses: given all the newest's pose (as if
// the car stood still), the views contradict each other and no pose has the inliers.
TEST(MapMatcherTest, PooledFramesNeedTheirOwnPoses) {
  const Scene s = MakeScene(/*with_dashes=*/false);
  const MapMatcher matcher(s.map, Camera(), MatcherOptions{});
  const std::vector<FrameDetections> detections = FramesEachSeeingOneEntity(s, 3.0);
  std::vector<SearchView> views;
  for (int k = 0; k < 5; ++k)
    views.push_back({&detections[k], PriorError(CameraAt(12.0)) * CameraAt(12.0)});
  const LocalSearchResult r = matcher.LocalSearch(views, {0});
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.reason.find("too few inliers"), std::string::npos) << r.reason;
}

// Dash corners alone repeat along the road: a pose is never sampled from them, however many.
TEST(MapMatcherTest, DashCornersAloneGiveNoPose) {
  Scene s = MakeScene(/*with_dashes=*/true);
  std::vector<int> dashes;
  for (size_t l = 0; l < s.map.landmarks.size(); ++l)
    if (s.map.landmarks[l].semantic_class == SemanticClass::kLaneDashed)
      dashes.push_back(static_cast<int>(l));
  const MapMatcher matcher(s.map, Camera(), MatcherOptions{});
  const FrameDetections d = Detect(s, CameraAt(0.0), dashes);
  ASSERT_GE(d.corner_pairs.size(), 12u);
  const LocalSearchResult r =
      matcher.LocalSearch({{&d, PriorError(CameraAt(0.0)) * CameraAt(0.0)}}, {0});
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.reason.find("besides dash ends"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace semroad
