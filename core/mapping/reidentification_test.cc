#include "core/mapping/reidentification.h"

#include <gtest/gtest.h>

#include "tests/test_camera.h"

namespace semroad {
namespace {

// Keypoint `index` of `track` at `p` (camera frame of keyframe 0, the world here), seen in
// `keyframe` only.
SemanticLandmark Keypoint(
    int track, int index, SemanticClass c, int keyframe, const Eigen::Vector3d& p) {
  SemanticLandmark l;
  l.track_id = track;
  l.index = index;
  l.semantic_class = c;
  l.observations = {{keyframe, Eigen::Vector2d::Zero(), 1.0}};
  l.anchor = 0;
  l.point = Eigen::Vector3d(p.x() / p.z(), p.y() / p.z(), 1.0 / p.z());
  l.triangulated = true;
  return l;
}

// A diamond's four keypoints around `centre`.
std::vector<SemanticLandmark> Diamond(int track, int keyframe, const Eigen::Vector3d& centre) {
  const Eigen::Vector3d offsets[4] = {
      {1.5, 0.0, 0.0}, {0.0, 0.0, 0.6}, {-1.5, 0.0, 0.0}, {0.0, 0.0, -0.6}};
  std::vector<SemanticLandmark> out;
  for (int i = 0; i < 4; ++i)
    out.push_back(Keypoint(track, i, SemanticClass::kDiamond, keyframe, centre + offsets[i]));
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
  const ReidentificationSummary s =
      MergeReidentified(keyframes, testing::TestCamera640x400(), {}, &landmarks);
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
  EXPECT_EQ(
      MergeReidentified(keyframes, testing::TestCamera640x400(), loose, &landmarks).entities_after,
      1);
}

// A lamp passed twice: the first track saw its top and head from afar (keypoints 1 and 2, 11 m
// up), the second only its base (keypoint 0). Their centroids lie 10.9 m apart (beyond even the
// 10 m seen radius), nearly all of it the pole's height: from above 0.4 m, one lamp.
TEST(ReidentificationTest, APolesTracksOfItsHeadAndOfItsBaseAreOne) {
  // Both at the origin, looking along the world's x (the points below are in the camera's
  // frame: x right, y down, z ahead; the world's z is up).
  Eigen::Matrix3d R_world_cam;
  R_world_cam << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  std::vector<KeyframeState> keyframes(2);
  for (KeyframeState& k : keyframes) k.q_world_cam = Eigen::Quaterniond(R_world_cam);
  const auto two_tracks = [](SemanticClass c) {
    return std::vector<SemanticLandmark>{Keypoint(1, 1, c, 0, {0.0, -9.5, 30.0}),
                                         Keypoint(1, 2, c, 0, {0.8, -9.3, 30.0}),
                                         Keypoint(2, 0, c, 1, {0.1, 1.5, 30.3})};
  };
  std::vector<SemanticLandmark> landmarks = two_tracks(SemanticClass::kStreetLamp);
  const ReidentificationSummary s =
      MergeReidentified(keyframes, testing::TestCamera640x400(), {}, &landmarks);
  EXPECT_EQ(s.entities_after, 1);
  EXPECT_EQ(s.merged_into.at(2), 1);
  // Things on the ground are not compared from above: the same points as a diamond's are two.
  landmarks = two_tracks(SemanticClass::kDiamond);
  EXPECT_EQ(
      MergeReidentified(keyframes, testing::TestCamera640x400(), {}, &landmarks).entities_after, 2);
  // Their keypoints of one index too: a second track that saw the pole's top 3.5 m too low (its
  // view of the top cut short) holds it 0.1 m from the first's from above, one lamp (hills,
  // image: the one pair of one entity the re-identification left apart).
  const auto lower_top = [](SemanticClass c) {
    return std::vector<SemanticLandmark>{Keypoint(1, 1, c, 0, {0.0, -9.5, 30.0}),
                                         Keypoint(1, 2, c, 0, {0.8, -9.3, 30.0}),
                                         Keypoint(2, 1, c, 1, {0.1, -6.0, 30.0})};
  };
  landmarks = lower_top(SemanticClass::kStreetLamp);
  EXPECT_EQ(
      MergeReidentified(keyframes, testing::TestCamera640x400(), {}, &landmarks).entities_after, 1);
  landmarks = lower_top(SemanticClass::kDiamond);
  EXPECT_EQ(
      MergeReidentified(keyframes, testing::TestCamera640x400(), {}, &landmarks).entities_after, 2);
}

// A dash end's two corners (0.15 m apart) around `centre`, each with an isotropic position
// sigma.
std::vector<SemanticLandmark> DashEnd(int track,
                                      int keyframe,
                                      const Eigen::Vector3d& centre,
                                      double sigma_m) {
  std::vector<SemanticLandmark> out;
  for (int i = 0; i < 2; ++i) {
    out.push_back(Keypoint(track, i, SemanticClass::kLaneDashed, keyframe,
                           centre + Eigen::Vector3d(i == 0 ? -0.075 : 0.075, 0.0, 0.0)));
    out.back().covariance = sigma_m * sigma_m * Eigen::Matrix3d::Identity();
  }
  return out;
}

TEST(ReidentificationTest, DashEndsBeyondTheRadiusAreOneOnlyWhenTheirUncertaintyAllowsIt) {
  const std::vector<KeyframeState> keyframes(3);
  // Track 2 found the dash end again, 0.9 m off; loose (0.4 m sigma each): one dash end.
  std::vector<SemanticLandmark> landmarks = DashEnd(1, 0, {0.0, 1.5, 20.0}, 0.05);
  for (SemanticLandmark& l : DashEnd(2, 1, {0.0, 1.5, 20.9}, 0.4)) landmarks.push_back(l);
  EXPECT_EQ(
      MergeReidentified(keyframes, testing::TestCamera640x400(), {}, &landmarks).entities_after, 1);
  // The same 0.9 m between two well-placed tracks (5 cm sigma): two dash ends.
  landmarks = DashEnd(1, 0, {0.0, 1.5, 20.0}, 0.05);
  for (SemanticLandmark& l : DashEnd(2, 1, {0.0, 1.5, 20.9}, 0.05)) landmarks.push_back(l);
  EXPECT_EQ(
      MergeReidentified(keyframes, testing::TestCamera640x400(), {}, &landmarks).entities_after, 2);
  // Beyond the wide radius (the next dash, 6 m on), however loose: two.
  landmarks = DashEnd(1, 0, {0.0, 1.5, 20.0}, 0.05);
  for (SemanticLandmark& l : DashEnd(2, 1, {0.0, 1.5, 26.0}, 3.0)) landmarks.push_back(l);
  EXPECT_EQ(
      MergeReidentified(keyframes, testing::TestCamera640x400(), {}, &landmarks).entities_after, 2);
}

// Track 2 found the dash end again with corner 0 6 cm from track 1's, but one of its views of
// corner 1 was of something else: that corner lies 1.9 m off, their centroids 0.95 m apart,
// both tracks well placed (5 cm sigma). One corner of each this close makes them one end.
TEST(ReidentificationTest, DashEndsWithOneCornerInCommonAreOne) {
  const std::vector<KeyframeState> keyframes(3);
  const auto two_tracks = [] {
    std::vector<SemanticLandmark> landmarks = DashEnd(1, 0, {0.0, 1.5, 20.0}, 0.05);
    std::vector<SemanticLandmark> found_again = DashEnd(2, 1, {0.0, 1.5, 20.0}, 0.05);
    found_again[0].point = Eigen::Vector3d(-0.015 / 20.0, 1.5 / 20.0, 1.0 / 20.0);
    found_again[1].point = Eigen::Vector3d(0.075 / 21.9, 1.5 / 21.9, 1.0 / 21.9);
    landmarks.insert(landmarks.end(), found_again.begin(), found_again.end());
    return landmarks;
  };
  std::vector<SemanticLandmark> landmarks = two_tracks();
  EXPECT_EQ(
      MergeReidentified(keyframes, testing::TestCamera640x400(), {}, &landmarks).entities_after, 1);
  ReidentificationOptions centroids_only;
  centroids_only.dash_corner_radius_m = 0.0;
  landmarks = two_tracks();
  EXPECT_EQ(MergeReidentified(keyframes, testing::TestCamera640x400(), centroids_only, &landmarks)
                .entities_after,
            2);
}

// Both tracks found the dash end; corner 1 of each was not triangulated yet (too few views
// alone). The merged track's corner 1 joins the first's, to be triangulated from the views of
// both: left behind under its own track, it would map the corner a second time.
TEST(ReidentificationTest, AMergedTracksUntriangulatedKeypointsGoWithIt) {
  const std::vector<KeyframeState> keyframes(3);
  std::vector<SemanticLandmark> landmarks = DashEnd(1, 0, {0.0, 1.5, 20.0}, 0.05);
  for (SemanticLandmark& l : DashEnd(2, 1, {0.0, 1.5, 20.05}, 0.05)) landmarks.push_back(l);
  landmarks[1].triangulated = landmarks[3].triangulated = false;
  const ReidentificationSummary s =
      MergeReidentified(keyframes, testing::TestCamera640x400(), {}, &landmarks);
  EXPECT_EQ(s.merged_into.at(2), 1);
  ASSERT_EQ(landmarks.size(), 2u);
  for (const SemanticLandmark& l : landmarks) {
    EXPECT_EQ(l.track_id, 1);
    EXPECT_EQ(l.observations.size(), 2u) << "corner " << l.index;
  }
}

TEST(ReidentificationTest, ALooseTrackDoesNotChainTwoEndsSeenTogether) {
  // Track 1 holds a dash end well; track 2, loose, found it again 0.4 m off (within the 0.5 m
  // radius). Track 3, loose too, followed the next dash's end, yet was triangulated 1.2 m from
  // track 2 (within the wide radius and their uncertainty). Tracks 1 and 3 were seen in one
  // keyframe: they are two things, and the loose track between them joins the nearer.
  const std::vector<KeyframeState> keyframes(3);
  std::vector<SemanticLandmark> landmarks = DashEnd(1, 0, {0.0, 1.5, 20.0}, 0.05);
  for (SemanticLandmark& l : DashEnd(2, 1, {0.0, 1.5, 20.4}, 0.6)) landmarks.push_back(l);
  for (SemanticLandmark& l : DashEnd(3, 2, {0.0, 1.5, 21.6}, 0.9)) {
    l.observations.push_back({0, Eigen::Vector2d::Zero(), 1.0});
    landmarks.push_back(l);
  }
  const ReidentificationSummary s =
      MergeReidentified(keyframes, testing::TestCamera640x400(), {}, &landmarks);
  EXPECT_EQ(s.entities_after, 2);
  EXPECT_EQ(s.merged_into.at(2), 1);
  EXPECT_EQ(s.merged_into.at(3), 3);
}

TEST(ReidentificationTest, AShortTrackFarOffAlongItsRaysIsTheEntityItsPixelsShow) {
  const PinholeRadtanCamera camera = testing::TestCamera640x400();
  // Driving forward along the camera's z, a keyframe a metre.
  std::vector<KeyframeState> keyframes(4);
  for (int k = 0; k < 4; ++k) keyframes[k].p_world_cam = Eigen::Vector3d(0.0, 0.0, k);
  const Eigen::Vector3d centre(0.0, 1.5, 20.0);
  // Track 2 saw the diamond of track 1 from keyframes 2 and 3, too briefly to place it: it lies
  // 6 m beyond (outside the 5 m radius), 1 m sigma. Its pixels are the diamond's, moved by
  // `offset_px` (sigma 1 px).
  const auto merge = [&](const Eigen::Vector2d& offset_px) {
    std::vector<SemanticLandmark> landmarks = Diamond(1, 0, centre);
    const std::vector<SemanticLandmark> seen = landmarks;
    for (SemanticLandmark l : Diamond(2, 2, centre + Eigen::Vector3d(0.0, 0.45, 6.0))) {
      l.covariance = Eigen::Matrix3d::Identity();
      l.observations.clear();
      const Eigen::Vector3d truth = seen[l.index].PointInWorld(keyframes);
      for (int k : {2, 3}) {
        const Eigen::Vector3d p_cam = Inverse(keyframes[k].T_world_cam()) * truth;
        l.observations.push_back({k, camera.Project(p_cam).value() + offset_px, 1.0});
      }
      landmarks.push_back(l);
    }
    return MergeReidentified(keyframes, camera, {}, &landmarks).entities_after;
  };
  EXPECT_EQ(merge({0.7, -0.7}), 1);
  // 4 px off (16 sigma^2 against the 9.21 gate): something else.
  EXPECT_EQ(merge({4.0, 0.0}), 2);
}

TEST(ReidentificationTest, ALooseDashEndJoinsTheOneEndItsPixelsShowAndNoneOfTwo) {
  const PinholeRadtanCamera camera = testing::TestCamera640x400();
  std::vector<KeyframeState> keyframes(4);
  for (int k = 0; k < 4; ++k) keyframes[k].p_world_cam = Eigen::Vector3d(0.0, 0.0, k);
  // Track 1 holds a dash end 20 m ahead. Track 2 saw it from keyframes 2 and 3 only, with its
  // pixels (0.3 px off, sigma 1 px), and was triangulated 15 m beyond, 2 m sigma: too loose for
  // the map, and far outside every radius.
  const auto loose_track = [&](const std::vector<SemanticLandmark>& of) {
    std::vector<SemanticLandmark> out = DashEnd(2, 2, {0.0, 1.5, 35.0}, 2.0);
    for (SemanticLandmark& l : out) {
      const Eigen::Vector3d truth = of[l.index].PointInWorld(keyframes);
      l.observations.clear();
      for (int k : {2, 3}) {
        const Eigen::Vector3d p_cam = Inverse(keyframes[k].T_world_cam()) * truth;
        l.observations.push_back(
            {k, camera.Project(p_cam).value() + Eigen::Vector2d(0.3, 0.0), 1.0});
      }
    }
    return out;
  };
  std::vector<SemanticLandmark> landmarks = DashEnd(1, 0, {0.0, 1.5, 20.0}, 0.05);
  for (const SemanticLandmark& l : loose_track(landmarks)) landmarks.push_back(l);
  ReidentificationSummary s = MergeReidentified(keyframes, camera, {}, &landmarks);
  EXPECT_EQ(s.entities_after, 1);
  EXPECT_EQ(s.merged_into.at(2), 1);
  // Seen as the other end of a dash (the far one), the same pixels are not this end: a dash's
  // two ends name their corners alike, and only how they were seen tells them apart.
  {
    std::vector<SemanticLandmark> other = DashEnd(1, 0, {0.0, 1.5, 20.0}, 0.05);
    for (SemanticLandmark l : loose_track(other)) {
      l.far_end = true;
      other.push_back(l);
    }
    EXPECT_EQ(MergeReidentified(keyframes, camera, {}, &other).entities_after, 2);
  }
  // Another certain end, 6 m on and 0.5 m higher, lies nearly on the same rays (0.5 px off in
  // keyframe 3): either could be what track 2 saw, and it joins neither.
  landmarks = DashEnd(1, 0, {0.0, 1.5, 20.0}, 0.05);
  const std::vector<SemanticLandmark> first = landmarks;
  for (const SemanticLandmark& l : DashEnd(3, 1, {0.0, 2.0, 26.0}, 0.05)) landmarks.push_back(l);
  for (const SemanticLandmark& l : loose_track(first)) landmarks.push_back(l);
  s = MergeReidentified(keyframes, camera, {}, &landmarks);
  EXPECT_EQ(s.entities_after, 3);
  // Followed for long, once 3.5 px off (past the single 9.21 gate): together its observations
  // still agree (sum 17 against the 99 % bound 64 for 40 dof).
  std::vector<KeyframeState> drive(12);
  for (int k = 0; k < 12; ++k) drive[k].p_world_cam = Eigen::Vector3d(0.0, 0.0, 0.5 * k);
  landmarks = DashEnd(1, 0, {0.0, 1.5, 20.0}, 0.05);
  for (SemanticLandmark l : DashEnd(2, 2, {0.0, 1.5, 35.0}, 2.0)) {
    const Eigen::Vector3d truth = landmarks[l.index].PointInWorld(drive);
    l.observations.clear();
    for (int k = 2; k < 12; ++k) {
      const Eigen::Vector3d p_cam = Inverse(drive[k].T_world_cam()) * truth;
      const double off_px = (k == 7 && l.index == 0) ? 3.5 : 0.5;
      l.observations.push_back(
          {k, camera.Project(p_cam).value() + Eigen::Vector2d(off_px, 0.0), 1.0});
    }
    landmarks.push_back(l);
  }
  EXPECT_EQ(MergeReidentified(drive, camera, {}, &landmarks).entities_after, 1);
  // Without the rule a far loose track stays apart: the loose-track test is what joins it.
  ReidentificationOptions no_rule;
  no_rule.loose_sigma_m = 0.0;
  landmarks = DashEnd(1, 0, {0.0, 1.5, 20.0}, 0.05);
  for (const SemanticLandmark& l : loose_track(landmarks)) landmarks.push_back(l);
  EXPECT_EQ(MergeReidentified(keyframes, camera, no_rule, &landmarks).entities_after, 2);
}

TEST(ReidentificationTest, ALooseDashEndOneOfWhoseViewsWasOfSomethingElseStillJoins) {
  const PinholeRadtanCamera camera = testing::TestCamera640x400();
  std::vector<KeyframeState> keyframes(6);
  for (int k = 0; k < 6; ++k) keyframes[k].p_world_cam = Eigen::Vector3d(0.0, 0.0, k);
  // Track 2 saw track 1's dash end from keyframes 2-5 (0.3 px off, sigma 1 px), triangulated
  // 15 m beyond it, 2 m sigma; `wrong` of its eight corner views were of something else, 10 px
  // off (about 45 squared sigmas, the point's own added: past the 99 % bound of 32 for all 16
  // dof alone).
  const auto entities = [&](int wrong, const ReidentificationOptions& options = {}) {
    std::vector<SemanticLandmark> landmarks = DashEnd(1, 0, {0.0, 1.5, 20.0}, 0.05);
    const std::vector<SemanticLandmark> first = landmarks;
    for (SemanticLandmark l : DashEnd(2, 2, {0.0, 1.5, 35.0}, 2.0)) {
      const Eigen::Vector3d truth = first[l.index].PointInWorld(keyframes);
      l.observations.clear();
      for (int k = 2; k < 6; ++k) {
        const Eigen::Vector3d p_cam = Inverse(keyframes[k].T_world_cam()) * truth;
        const bool off = l.index == 0 && k < 2 + wrong;
        l.observations.push_back(
            {k, camera.Project(p_cam).value() + Eigen::Vector2d(off ? 10.0 : 0.3, 0.0), 1.0});
      }
      landmarks.push_back(l);
    }
    return MergeReidentified(keyframes, camera, options, &landmarks).entities_after;
  };
  EXPECT_EQ(entities(0), 1);
  EXPECT_EQ(entities(1), 1);  // the one view farthest off is left out
  EXPECT_EQ(entities(3), 1);  // by the median: five of the eight views see that end
  EXPECT_EQ(entities(4), 2);  // half of them do not: what it saw is not that end
  ReidentificationOptions sum_alone;
  sum_alone.loose_median_chi2 = 0.0;
  EXPECT_EQ(entities(2, sum_alone), 2);  // by the sum alone a second view off is one too many
  sum_alone.loose_views_ignored = 0;
  EXPECT_EQ(entities(1, sum_alone), 2);
}

TEST(ReidentificationTest, ALooseDashEndThatStrayedToAnotherEndJoinsNeither) {
  const PinholeRadtanCamera camera = testing::TestCamera640x400();
  std::vector<KeyframeState> keyframes(6);
  for (int k = 0; k < 6; ++k) keyframes[k].p_world_cam = Eigen::Vector3d(0.0, 0.0, k);
  // Track 2, loose (2 m sigma, 15 m beyond), saw track 1's dash end from keyframes 2-5 (0.3 px
  // off, sigma 1 px) but for three of its eight corner views, which were of `stray`: track 3's
  // end, 6 m on and 0.5 m aside, or nothing (10 px off).
  const auto entities = [&](bool stray_to_track_3) {
    std::vector<SemanticLandmark> landmarks = DashEnd(1, 0, {0.0, 1.5, 20.0}, 0.05);
    for (const SemanticLandmark& l : DashEnd(3, 1, {0.5, 1.5, 26.0}, 0.05)) landmarks.push_back(l);
    const std::vector<SemanticLandmark> seen = landmarks;
    for (SemanticLandmark l : DashEnd(2, 2, {0.0, 1.5, 35.0}, 2.0)) {
      l.observations.clear();
      for (int k = 2; k < 6; ++k) {
        const bool stray = l.index == 0 && k < 5;
        const Eigen::Vector3d truth =
            seen[(stray && stray_to_track_3 ? 2 : 0) + l.index].PointInWorld(keyframes);
        const Eigen::Vector3d p_cam = Inverse(keyframes[k].T_world_cam()) * truth;
        const double off_px = stray && !stray_to_track_3 ? 10.0 : 0.3;
        l.observations.push_back(
            {k, camera.Project(p_cam).value() + Eigen::Vector2d(off_px, 0.0), 1.0});
      }
      landmarks.push_back(l);
    }
    return MergeReidentified(keyframes, camera, {}, &landmarks).entities_after;
  };
  EXPECT_EQ(entities(false), 2);  // most views see track 1's end: it joins it
  EXPECT_EQ(entities(true), 3);   // some see track 3's: either could be what it followed
}

// A classical point of `track` at `p`, seen in `keyframe`, with one descriptor.
SemanticLandmark Corner(int track,
                        int corner,
                        int keyframe,
                        const Eigen::Vector3d& p,
                        const BriskDescriptor& descriptor) {
  SemanticLandmark l = Keypoint(track, kClassicalPointIndex, SemanticClass::kSignPole, keyframe, p);
  l.corner_id = corner;
  l.descriptors = {descriptor, descriptor};
  return l;
}

TEST(ReidentificationTest, ClassicalPointsOfOneObjectMergeWhenTheirDescriptorsVote) {
  // A sign pole seen by track 1 and found again as track 2; each saw two panel corners 0.2 m
  // apart. Corner A's descriptors are alike in both passes (10 bits apart, within 60); corner
  // B's second pass came out unlike (256 bits): it stays two points.
  const std::vector<KeyframeState> keyframes(4);
  const Eigen::Vector3d pole(0.0, 1.0, 20.0);
  BriskDescriptor a{}, a_again{}, b{}, b_unlike{};
  a_again[0] = 0xff;
  a_again[1] = 0x03;
  b.fill(0x0f);
  b_unlike.fill(0xf0);
  std::vector<SemanticLandmark> landmarks;
  for (int index : {0, 1}) {
    const Eigen::Vector3d p = pole + Eigen::Vector3d(0.0, index == 0 ? 2.0 : -1.0, 0.0);
    landmarks.push_back(Keypoint(1, index, SemanticClass::kSignPole, 0, p));
    landmarks.push_back(Keypoint(2, index, SemanticClass::kSignPole, 2, p));
  }
  const Eigen::Vector3d corner_a = pole + Eigen::Vector3d(0.1, -1.2, 0.0);
  const Eigen::Vector3d corner_b = pole + Eigen::Vector3d(0.3, -1.2, 0.0);
  landmarks.push_back(Corner(1, 100, 0, corner_a, a));
  landmarks.push_back(Corner(1, 101, 1, corner_b, b));
  landmarks.push_back(Corner(2, 200, 2, corner_a + Eigen::Vector3d(0.02, 0, 0), a_again));
  landmarks.push_back(Corner(2, 201, 3, corner_b, b_unlike));
  const ReidentificationSummary s =
      MergeReidentified(keyframes, testing::TestCamera640x400(), {}, &landmarks);
  EXPECT_EQ(s.entities_after, 1);
  EXPECT_EQ(s.classical_before, 4);
  EXPECT_EQ(s.classical_after, 3);
  int merged = 0;
  for (const SemanticLandmark& l : landmarks) {
    if (!l.Classical()) continue;
    EXPECT_EQ(l.track_id, 1) << "every corner follows its object into track 1";
    if (l.observations.size() == 2) {
      ++merged;
      EXPECT_EQ(l.corner_id, 100);
      EXPECT_FALSE(l.triangulated);  // to be triangulated from both passes
      EXPECT_EQ(l.descriptors.size(), 4u);
    }
  }
  EXPECT_EQ(merged, 1);
}

}  // namespace
}  // namespace semroad
