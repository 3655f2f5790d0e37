#include "core/mapping/reidentification.h"

#include <gtest/gtest.h>

namespace semroad {
namespace {

// A diamond's four keypoints around `centre` (camera frame of keyframe 0, the world here), seen
// by `track` in `keyframe` only.
std::vector<SemanticLandmark> Diamond(int track, int keyframe, const Eigen::Vector3d& centre) {
  const Eigen::Vector3d offsets[4] = {
      {1.5, 0.0, 0.0}, {0.0, 0.0, 0.6}, {-1.5, 0.0, 0.0}, {0.0, 0.0, -0.6}};
  std::vector<SemanticLandmark> out;
  for (int i = 0; i < 4; ++i) {
    SemanticLandmark l;
    l.track_id = track;
    l.index = i;
    l.semantic_class = SemanticClass::kDiamond;
    l.observations = {{keyframe, Eigen::Vector2d::Zero(), 1.0}};
    l.anchor = 0;
    const Eigen::Vector3d p = centre + offsets[i];
    l.point = Eigen::Vector3d(p.x() / p.z(), p.y() / p.z(), 1.0 / p.z());
    l.triangulated = true;
    out.push_back(l);
  }
  return out;
}

TEST(ReidentificationTest, MergesOneObjectFoundAgainButNotItsNeighbourInTheNextLane) {
  const std::vector<KeyframeState> keyframes(3);  // all at the origin: points are in the world
  std::vector<SemanticLandmark> landmarks = Diamond(1, 0, {0.0, 1.5, 20.0});
  // Track 2: the same diamond, lost and found again, triangulated 0.3 m off.
  for (SemanticLandmark& l : Diamond(2, 1, {0.3, 1.5, 20.0})) landmarks.push_back(l);
  // Track 3: the diamond of the next lane, 3.5 m to the side: its centroid is within the 5 m
  // object radius, its keypoints are not.
  for (SemanticLandmark& l : Diamond(3, 2, {3.5, 1.5, 20.0})) landmarks.push_back(l);
  const ReidentificationSummary s = MergeReidentified(keyframes, {}, &landmarks);
  EXPECT_EQ(s.entities_before, 3);
  EXPECT_EQ(s.entities_after, 2);
  EXPECT_EQ(s.merged_into.at(2), 1);
  EXPECT_EQ(s.merged_into.at(3), 3);
  EXPECT_EQ(landmarks.size(), 8u);  // track 2's keypoints joined track 1's

  // With the keypoint check as loose as the radius, the neighbour is merged too (the paper's
  // centroid rule alone).
  landmarks = Diamond(1, 0, {0.0, 1.5, 20.0});
  for (SemanticLandmark& l : Diamond(3, 2, {3.5, 1.5, 20.0})) landmarks.push_back(l);
  ReidentificationOptions loose;
  loose.object_keypoint_radius_m = loose.object_radius_m;
  EXPECT_EQ(MergeReidentified(keyframes, loose, &landmarks).entities_after, 1);
}

}  // namespace
}  // namespace semroad
