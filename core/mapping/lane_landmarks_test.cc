#include "core/mapping/lane_landmarks.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/test_camera.h"

namespace semroad {
namespace {

// Keyframes 1 m apart along the world x axis, the camera 1.5 m over a flat road looking along x.
std::vector<KeyframeState> KeyframesAlongX(int n) {
  Eigen::Matrix3d R_world_cam;
  R_world_cam << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  std::vector<KeyframeState> keyframes(n);
  for (int k = 0; k < n; ++k) {
    keyframes[k].q_world_cam = Eigen::Quaterniond(R_world_cam);
    keyframes[k].p_world_cam = Eigen::Vector3d(k, 0.0, 1.5);
  }
  return keyframes;
}

// A straight 70 m line on the ground along x (knots 10 m apart, segments 2 .. 8), each sample
// seen from its own keyframe `behind_m` before it at its exact pixel, or `off_px` beside it in
// the segments listed in `off_segments`.
LaneLandmark SampledLine(const std::vector<double>& ts,
                         const std::vector<int>& off_segments,
                         double off_px,
                         const PinholeRadtanCamera& camera,
                         std::vector<KeyframeState>* keyframes,
                         double behind_m = 8.0) {
  std::vector<Eigen::Vector3d> control;
  for (int i = -1; i <= 8; ++i) control.emplace_back(10.0 * i, 0.0, 0.0);
  LaneLandmark lane;
  lane.semantic_class = SemanticClass::kLaneDashed;
  lane.paint_left = true;
  lane.track_ids = {4, 9};
  lane.spline = CatmullRomSpline(control);
  *keyframes = KeyframesAlongX(static_cast<int>(ts.size()));
  for (size_t j = 0; j < ts.size(); ++j) {
    const Eigen::Vector3d p = lane.spline.Position(ts[j]);
    (*keyframes)[j].p_world_cam.x() = p.x() - behind_m;
    const bool off =
        std::count(off_segments.begin(), off_segments.end(), lane.spline.Segment(ts[j])) > 0;
    const Eigen::Vector2d pixel =
        camera.Project(Inverse((*keyframes)[j].T_world_cam()) * p).value() +
        Eigen::Vector2d(off ? off_px : 0.0, 0.0);
    lane.samples.push_back({static_cast<int>(j), pixel, 0.5});
    lane.t.push_back(ts[j]);
  }
  return lane;
}

// Two samples in each of segments 2, 3, 6 and 7, and a lone one in 8: with two asked for,
// segments 4, 5 and 8 go, and each of the two pieces runs exactly from its first sample to its
// last.
TEST(CutToObserved, SplitsAtEmptySegmentsAndEndsAtTheSamples) {
  const PinholeRadtanCamera camera = testing::TestCamera640x400();
  const std::vector<double> ts = {2.3, 2.9, 3.5, 3.8, 6.1, 6.6, 7.2, 7.7, 8.5};
  std::vector<KeyframeState> keyframes;
  const LaneLandmark lane = SampledLine(ts, {}, 0.0, camera, &keyframes);
  ASSERT_EQ(lane.spline.num_segments(), 7);
  LaneOptions options;
  options.min_samples_per_segment = 2;
  int cut = 0;
  const std::vector<LaneLandmark> pieces = CutToObserved({lane}, keyframes, camera, options, &cut);
  EXPECT_EQ(cut, 3);
  ASSERT_EQ(pieces.size(), 2u);
  // x = 10 (t - 2) on this line; the first piece covers t 2.3 .. 3.8, the second 6.1 .. 7.7.
  const std::vector<std::pair<double, double>> spans = {{3.0, 18.0}, {41.0, 57.0}};
  for (size_t p = 0; p < 2; ++p) {
    const LaneLandmark& piece = pieces[p];
    EXPECT_EQ(piece.semantic_class, SemanticClass::kLaneDashed);
    EXPECT_TRUE(piece.paint_left);
    EXPECT_EQ(piece.track_ids, lane.track_ids);
    EXPECT_NEAR(piece.spline.Position(piece.spline.t_min()).x(), spans[p].first, 1e-9);
    EXPECT_NEAR(piece.spline.Position(piece.spline.t_max()).x(), spans[p].second, 1e-9);
    ASSERT_EQ(piece.samples.size(), piece.t.size());
    for (size_t j = 0; j < piece.t.size(); ++j) {
      // Each sample keeps its place on the line (1 mm: the closest point's own accuracy).
      const double x = 10.0 * (ts[piece.samples[j].keyframe] - 2.0);
      EXPECT_NEAR(piece.spline.Position(piece.t[j]).x(), x, 1e-3);
    }
  }
  EXPECT_EQ(pieces[0].samples.size() + pieces[1].samples.size(), ts.size() - 1);
}

// Samples the curve passes 6 px from (beyond max_held_residual_px, 4 px) do not hold their
// segments: the curve went where their paint is not. At 3 px they still do.
TEST(CutToObserved, SamplesTheCurveDoesNotExplainHoldNothing) {
  const PinholeRadtanCamera camera = testing::TestCamera640x400();
  const std::vector<double> ts = {2.3, 2.9, 3.5, 3.8, 6.1, 6.6, 7.2, 7.7};
  LaneOptions options;
  options.min_samples_per_segment = 2;
  std::vector<KeyframeState> keyframes;
  int cut = 0;
  const std::vector<LaneLandmark> pieces = CutToObserved(
      {SampledLine(ts, {6, 7}, 6.0, camera, &keyframes)}, keyframes, camera, options, &cut);
  EXPECT_EQ(cut, 5);  // segments 4 and 5 held nothing, 6 and 7 nothing explained, 8 nothing
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_NEAR(pieces[0].spline.Position(pieces[0].spline.t_max()).x(), 18.0, 1e-9);
  EXPECT_EQ(
      CutToObserved({SampledLine(ts, {6, 7}, 3.0, camera, &keyframes)}, keyframes, camera, options)
          .size(),
      2u);
}

// Samples seen only from farther than max_held_range_m (12 m) hold nothing: such a contour is
// mostly a copy of one mapped from nearer, or paint the detector mistook.
TEST(CutToObserved, SamplesSeenOnlyFromAfarHoldNothing) {
  const PinholeRadtanCamera camera = testing::TestCamera640x400();
  const std::vector<double> ts = {2.3, 2.9, 3.5, 3.8};
  LaneOptions options;
  options.min_samples_per_segment = 2;
  std::vector<KeyframeState> keyframes;
  for (const double behind_m : {11.5, 12.5}) {
    const LaneLandmark lane = SampledLine(ts, {}, 0.0, camera, &keyframes, behind_m);
    EXPECT_EQ(CutToObserved({lane}, keyframes, camera, options).size(), behind_m < 12.0 ? 1u : 0u)
        << behind_m;
  }
}

TEST(CutToObserved, DropsALaneWithoutSamples) {
  LaneLandmark lane;
  lane.spline = CatmullRomSpline({{-10, 0, 0}, {0, 0, 0}, {10, 0, 0}, {20, 0, 0}, {30, 0, 0}});
  const LaneOptions options;
  int cut = 0;
  EXPECT_TRUE(CutToObserved({lane}, {}, testing::TestCamera640x400(), options, &cut).empty());
  EXPECT_EQ(cut, 2);
}

// A track of a straight contour at world y = `y` (the left edge of its paint as the camera sees
// it), seen from keyframes [first, last) 5-15 m ahead, a sample every 2 m.
LaneTrack ContourTrack(int id,
                       double y,
                       int first,
                       int last,
                       const std::vector<KeyframeState>& keyframes,
                       const PinholeRadtanCamera& camera) {
  LaneTrack track;
  track.track_id = id;
  for (int k = first; k < last; ++k) {
    for (double ahead = 5.0; ahead <= 15.0; ahead += 2.0) {
      const Eigen::Vector3d p(k + ahead, y, 0.0);
      track.samples.push_back(
          {k, camera.Project(Inverse(keyframes[k].T_world_cam()) * p).value(), 0.5});
    }
  }
  return track;
}

// 60 keyframes along x over a flat road (its plane y = 1.5 in every camera).
class BuildLanesOnAStraightRoad : public ::testing::Test {
 protected:
  const PinholeRadtanCamera camera = testing::TestCamera640x400();
  const std::vector<KeyframeState> keyframes = KeyframesAlongX(60);
  const std::vector<Eigen::Vector4d> planes =
      std::vector<Eigen::Vector4d>(keyframes.size(), Eigen::Vector4d(0, 1, 0, -1.5));
};

// The same edges of a double line's two lines, 0.25 m apart and seen side by side, are two
// contours; a track that finds one of them again later joins it.
TEST_F(BuildLanesOnAStraightRoad, KeepsTheSameEdgesOfADoubleLineApart) {
  const std::vector<LaneTrack> tracks = {ContourTrack(1, 2.0, 0, 20, keyframes, camera),
                                         ContourTrack(2, 2.25, 0, 40, keyframes, camera),
                                         ContourTrack(3, 2.0, 22, 40, keyframes, camera)};
  LaneOptions options;
  const std::vector<LaneLandmark> lanes = BuildLanes(tracks, keyframes, planes, camera, options);
  ASSERT_EQ(lanes.size(), 2u);
  for (const LaneLandmark& lane : lanes) {
    const double y = lane.spline.Position(0.5 * (lane.spline.t_min() + lane.spline.t_max())).y();
    const bool inner = lane.track_ids == std::vector<int>{1, 3};
    EXPECT_TRUE(inner || lane.track_ids == std::vector<int>{2});
    EXPECT_NEAR(y, inner ? 2.0 : 2.25, 0.02);  // exact pixels: only the spline fit's error
  }
  // Without the side-by-side test the merge distance (0.5 m) joins all three.
  options.max_contour_offset_m = 1.0;
  EXPECT_EQ(BuildLanes(tracks, keyframes, planes, camera, options).size(), 1u);
}

// A short track between the two (here within the offset of each) joins one of them, never both:
// the two long tracks were judged apart.
TEST_F(BuildLanesOnAStraightRoad, ATrackBetweenTwoContoursDoesNotJoinThem) {
  const std::vector<LaneTrack> tracks = {ContourTrack(1, 2.125, 0, 15, keyframes, camera),
                                         ContourTrack(2, 2.0, 0, 40, keyframes, camera),
                                         ContourTrack(3, 2.25, 0, 40, keyframes, camera)};
  LaneOptions options;
  options.max_contour_offset_m = 0.15;  // 0.125 between the short track and each long one
  const std::vector<LaneLandmark> lanes = BuildLanes(tracks, keyframes, planes, camera, options);
  ASSERT_EQ(lanes.size(), 2u);
  EXPECT_EQ(lanes[0].track_ids, (std::vector<int>{1, 2}));
  EXPECT_EQ(lanes[1].track_ids, (std::vector<int>{3}));
}

// Every keyframe's plane pitched up 0.5 deg about the road under its camera, as on a vertical
// curve: a sample seen 5-15 m ahead and lifted through its own keyframe's plane lands 4-13 cm
// high, moving a line 4 m to the side by 4 / 1.5 of that across (0.1-0.35 m; the fitted spline
// 0.56 m at worst); lifted on through the plane of the keyframe beside where it landed (0-1 m
// ahead of it: under 0.9 cm high), 2.3 cm across at most (measured 2.3 cm).
TEST_F(BuildLanesOnAStraightRoad, SamplesAreLiftedThroughThePlaneBesideThem) {
  const std::vector<LaneTrack> tracks = {ContourTrack(1, 4.0, 0, 40, keyframes, camera)};
  const double pitch = 0.5 * M_PI / 180.0;
  const Eigen::Vector3d n(0.0, std::cos(pitch), std::sin(pitch));  // rises ahead (camera z)
  const std::vector<Eigen::Vector4d> tilted(
      keyframes.size(),
      Eigen::Vector4d(n.x(), n.y(), n.z(), -n.dot(Eigen::Vector3d(0.0, 1.5, 0.0))));
  const auto worst_across = [&](int passes) {
    LaneOptions options;
    options.near_plane_passes = passes;
    const std::vector<LaneLandmark> lanes = BuildLanes(tracks, keyframes, tilted, camera, options);
    EXPECT_EQ(lanes.size(), 1u);
    double worst = 0.0;
    for (const LaneLandmark& lane : lanes)
      for (double t = lane.spline.t_min(); t <= lane.spline.t_max(); t += 0.1)
        worst = std::max(worst, std::abs(lane.spline.Position(t).y() - 4.0));
    return worst;
  };
  const double own_plane = worst_across(0), beside = worst_across(2);
  printf("worst across: lifted through its own keyframe's plane %.3f m, the plane beside %.3f m\n",
         own_plane, beside);
  EXPECT_GT(own_plane, 0.1);
  constexpr double kBesideTolM = 0.03;  // 2.3 cm from the plane beside, and the fit's own error
  EXPECT_LT(beside, kBesideTolM) << own_plane;
}

// A line along the drive, 4 m to the side, is seen from one plane of rays: only its coplanar
// priors place it, and a height error dh moves it dh * 4 / 1.5 across. Every keyframe's plane is
// pitched up 0.5 deg about the road under its camera (right there, wrong ahead, as on a
// vertical curve): Eq. 7 in the keyframes that saw each sample 5-15 m ahead lifts the line by
// the planes' error there; the plane of the keyframe that passes nearest, by its error 3-4 m
// ahead.
TEST_F(BuildLanesOnAStraightRoad, ALineAlongTheDriveFollowsThePlaneNearestIt) {
  const std::vector<LaneTrack> tracks = {ContourTrack(1, 4.0, 0, 40, keyframes, camera)};
  const double pitch = 0.5 * M_PI / 180.0;
  const Eigen::Vector3d n(0.0, std::cos(pitch), std::sin(pitch));  // rises ahead (camera z)
  const Eigen::Vector4d tilted(n.x(), n.y(), n.z(), -n.dot(Eigen::Vector3d(0.0, 1.5, 0.0)));
  const auto across_error = [&](double near_plane_sigma_m) {
    std::vector<KeyframeState> states = keyframes;
    std::vector<LaneLandmark> lanes = BuildLanes(tracks, states, planes, camera, LaneOptions{});
    std::vector<Eigen::Vector4d> G(states.size(), tilted);
    ceres::Problem::Options problem_options;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    for (KeyframeState& k : states) {
      problem.AddParameterBlock(k.q_world_cam.coeffs().data(), 4,
                                new ceres::EigenQuaternionManifold);
      problem.SetParameterBlockConstant(k.q_world_cam.coeffs().data());
      problem.AddParameterBlock(k.p_world_cam.data(), 3);
      problem.SetParameterBlockConstant(k.p_world_cam.data());
    }
    const auto use_plane = [&](int k) {
      problem.AddParameterBlock(G[k].data(), 4);
      problem.SetParameterBlockConstant(G[k].data());
      return G[k].data();
    };
    LaneFactorOptions options;
    options.near_plane_sigma_m = near_plane_sigma_m;
    ceres::CauchyLoss loss(1.0);
    AddLaneFactors(camera, options, &loss, use_plane, &states, &lanes, &problem);
    ceres::Solver::Options solver;
    solver.max_num_iterations = 100;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    EXPECT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
    const CatmullRomSpline& spline = lanes.at(0).spline;
    return std::abs(spline.Position(0.5 * (spline.t_min() + spline.t_max())).y() - 4.0);
  };
  const double eq7_alone = across_error(0.0), near = across_error(0.1);
  EXPECT_GT(eq7_alone, 0.15);
  // The nearest keyframe has each sample 0-1 m ahead (keyframes 1 m apart), where its plane is
  // up to 0.9 cm high: up to 2.3 cm across.
  EXPECT_LT(near, 0.025) << near;
}

}  // namespace
}  // namespace semroad
