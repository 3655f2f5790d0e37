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

}  // namespace
}  // namespace semroad
