// Triangulation keeps a point only where the keyframes fix it: a camera driving along x sees a
// near point beside the road sweep across the image, a far point ahead barely move.

#include "core/mapping/semantic_landmarks.h"

#include <gtest/gtest.h>

#include "tests/test_camera.h"

namespace semroad {
namespace {

struct Drive {
  PinholeRadtanCamera camera = testing::TestCamera640x400();
  std::vector<KeyframeState> keyframes;
  Drive() {
    // Nine keyframes a metre apart along x, the camera looking along x (its z), 1.5 m up.
    Eigen::Matrix3d R;
    R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    for (int k = 0; k < 9; ++k) {
      KeyframeState s;
      s.q_world_cam = Eigen::Quaterniond(R);
      s.p_world_cam = Eigen::Vector3d(k, 0.0, 1.5);
      keyframes.push_back(s);
    }
  }
  // The point seen, without noise, from every keyframe, with Table I's 1.5 px sigma.
  SemanticLandmark Seen(const Eigen::Vector3d& p_world) const {
    SemanticLandmark l;
    l.semantic_class = SemanticClass::kStreetLamp;
    for (int k = 0; k < static_cast<int>(keyframes.size()); ++k) {
      const auto pixel = camera.Project(Inverse(keyframes[k].T_world_cam()) * p_world);
      if (pixel) l.observations.push_back({k, *pixel, 1.5});
    }
    return l;
  }
};

TEST(TriangulationTest, KeepsPointsTheKeyframesFixAndDropsTheUncertain) {
  const Drive drive;
  // Beside the road 12 m on: 23 deg of parallax over the 8 m, its position good to centimetres.
  const Eigen::Vector3d near(12.0, 3.0, 0.5);
  // Ahead 30 m on and 2 m aside: 1.4 deg of parallax (above the 1 deg floor), but a pixel moves
  // it by metres along the line of sight.
  const Eigen::Vector3d far(30.0, 2.0, 0.5);
  std::vector<SemanticLandmark> landmarks = {drive.Seen(near), drive.Seen(far)};
  ASSERT_EQ(landmarks[0].observations.size(), 9u);
  ASSERT_EQ(landmarks[1].observations.size(), 9u);
  const TriangulationOptions options;  // max_sigma_m 0.25
  EXPECT_EQ(TriangulateLandmarks(drive.keyframes, drive.camera, options, &landmarks), 1);
  ASSERT_TRUE(landmarks[0].triangulated);
  // Exact pixels: the point comes back to well under a millimetre.
  EXPECT_LT((landmarks[0].PointInWorld(drive.keyframes) - near).norm(), 1e-4);
  EXPECT_FALSE(landmarks[1].triangulated);

  // With a loose bound the far point is kept (its parallax passes): the bound is what dropped it.
  TriangulationOptions loose = options;
  loose.max_sigma_m = 10.0;
  EXPECT_EQ(TriangulateLandmarks(drive.keyframes, drive.camera, loose, &landmarks), 2);
  EXPECT_LT((landmarks[1].PointInWorld(drive.keyframes) - far).norm(), 1e-3);
}

// Paint seen in two keyframes only is not mapped (a detector's false paint is often tracked
// over two), a pole's point is; from three keyframes on both are.
TEST(TriangulationTest, PaintNeedsMoreKeyframesThanAPole) {
  const Drive drive;
  const Eigen::Vector3d beside(12.0, 3.0, 0.0);
  const auto seen_in = [&](SemanticClass c, int keyframes) {
    SemanticLandmark l = drive.Seen(beside);  // from all nine keyframes, 0 to 8
    l.semantic_class = c;
    l.observations = keyframes == 2
                         ? std::vector<KeypointObservation>{l.observations[0], l.observations[8]}
                         : std::vector<KeypointObservation>{l.observations[0], l.observations[4],
                                                            l.observations[8]};
    return l;
  };
  std::vector<SemanticLandmark> landmarks = {
      seen_in(SemanticClass::kStreetLamp, 2), seen_in(SemanticClass::kArrowStraight, 2),
      seen_in(SemanticClass::kLaneDashed, 2), seen_in(SemanticClass::kArrowStraight, 3),
      seen_in(SemanticClass::kLaneDashed, 3)};
  // The first and last keyframes (and the middle one): 23 deg of parallax.
  TriangulationOptions options;
  ASSERT_EQ(options.min_ground_observations, 3);
  EXPECT_EQ(TriangulateLandmarks(drive.keyframes, drive.camera, options, &landmarks), 3);
  EXPECT_TRUE(landmarks[0].triangulated);
  EXPECT_FALSE(landmarks[1].triangulated);
  EXPECT_FALSE(landmarks[2].triangulated);
  EXPECT_TRUE(landmarks[3].triangulated);
  EXPECT_TRUE(landmarks[4].triangulated);
}

TEST(ClassicalLandmarksTest, ACornerBelongsToTheObjectWhoseBoxHeldItMost) {
  // Corner 7 lies in lamp 1's box in keyframes 0-2 and in sign 2's (nearer, in front) in
  // keyframe 3; corner 8 only in sign 2's, described in 7 keyframes of 8.
  std::vector<std::vector<ObjectCorner>> keyframes(8);
  BriskDescriptor d{};
  for (int k = 0; k < 3; ++k)
    keyframes[k].push_back({7, 1, SemanticClass::kStreetLamp, {100.0 + k, 50.0}, d});
  keyframes[3].push_back({7, 2, SemanticClass::kSignPole, {103.0, 50.0}, d});
  for (int k = 0; k < 8; ++k) {
    d[0] = static_cast<uint8_t>(k);
    keyframes[k].push_back(
        {8, 2, SemanticClass::kSignPole, {200.0, 80.0}, k == 4 ? std::nullopt : std::optional(d)});
  }
  const std::vector<SemanticLandmark> landmarks = CollectClassicalLandmarks(keyframes);
  ASSERT_EQ(landmarks.size(), 2u);
  const SemanticLandmark& a = landmarks[0];
  EXPECT_TRUE(a.Classical());
  EXPECT_EQ(a.corner_id, 7);
  EXPECT_EQ(a.track_id, 1);
  EXPECT_EQ(a.semantic_class, SemanticClass::kStreetLamp);
  ASSERT_EQ(a.observations.size(), 3u);  // keyframe 3 saw it in another object's box
  EXPECT_EQ(a.observations.back().keyframe, 2);
  EXPECT_EQ(a.observations.front().sigma_px, 1.0);  // GFTT sigma (Sec. II-F)
  const SemanticLandmark& b = landmarks[1];
  EXPECT_EQ(b.track_id, 2);
  EXPECT_EQ(b.observations.size(), 8u);
  // Five descriptors of the seven, spread from the first to the last described keyframe.
  ASSERT_EQ(b.descriptors.size(), 5u);
  EXPECT_EQ(b.descriptors.front()[0], 0);
  EXPECT_EQ(b.descriptors.back()[0], 7);
}

TEST(ClassicalLandmarksTest, CornersOffTheObjectAreTheBackgroundAndDropped) {
  // A lamp's base and top (deep keypoints) 20 m ahead, 4 m to the left. One above the other,
  // they give its vertical plane no direction: it takes the anchor camera's x axis and faces
  // the camera, x = 20 m.
  const Drive drive;
  const auto point = [&](int track, int index, const Eigen::Vector3d& p_world) {
    SemanticLandmark l;
    l.track_id = track;
    l.index = index;
    l.semantic_class = SemanticClass::kStreetLamp;
    l.anchor = 0;
    const Eigen::Vector3d p = Inverse(drive.keyframes[0].T_world_cam()) * p_world;
    l.point = Eigen::Vector3d(p.x() / p.z(), p.y() / p.z(), 1.0 / p.z());
    l.triangulated = true;
    return l;
  };
  std::vector<SemanticLandmark> landmarks = {point(1, 0, {20.0, 4.0, 0.0}),
                                             point(1, 1, {20.0, 4.0, 6.0})};
  const auto corner = [&](int id, const Eigen::Vector3d& p, bool triangulated) {
    SemanticLandmark l = point(1, kClassicalPointIndex, p);
    l.corner_id = id;
    l.triangulated = triangulated;
    landmarks.push_back(l);
  };
  corner(10, {20.1, 4.1, 5.5}, true);   // on the pole, 0.1 m off its plane: kept
  corner(11, {22.0, 4.0, 3.0}, true);   // a tree 2 m behind the pole: off the 0.3 m plane
  corner(12, {20.0, 5.0, 3.0}, true);   // on the plane, 1 m beside: beyond the 0.5 m margin
  corner(13, {20.0, 4.0, 7.0}, true);   // 1 m above the top: beyond the margin
  corner(14, {20.0, 4.0, 3.0}, false);  // not triangulated
  corner(15, {20.0, 4.0, 6.4}, true);   // 0.4 m above the top: within the margin, kept
  landmarks.push_back(point(2, kClassicalPointIndex, {40.0, 4.0, 3.0}));  // object without
  EXPECT_EQ(DropClassicalOffObjects(drive.keyframes, 0.3, 0.5, &landmarks), 5);
  std::vector<int> kept;
  for (const SemanticLandmark& l : landmarks) {
    if (l.Classical()) kept.push_back(l.corner_id);
  }
  EXPECT_EQ(kept, (std::vector<int>{10, 15}));
  EXPECT_EQ(landmarks.size(), 4u);  // the deep points stay
}

}  // namespace
}  // namespace semroad
