#include "core/mapping/lane_landmarks.h"

#include <gtest/gtest.h>

namespace semroad {
namespace {

// A straight 70 m line with knots 10 m apart (segments 2 .. 8), two samples in each of segments
// 2, 3, 6 and 7, and a lone one in 8: with two asked for, segments 4, 5 and 8 go, and each of the
// two pieces runs exactly from its first sample to its last.
TEST(CutToObserved, SplitsAtEmptySegmentsAndEndsAtTheSamples) {
  std::vector<Eigen::Vector3d> control;
  for (int i = -1; i <= 8; ++i) control.emplace_back(10.0 * i, 0.0, 0.0);
  LaneLandmark lane;
  lane.semantic_class = SemanticClass::kLaneDashed;
  lane.paint_left = true;
  lane.track_ids = {4, 9};
  lane.spline = CatmullRomSpline(control);
  ASSERT_EQ(lane.spline.num_segments(), 7);
  const std::vector<double> ts = {2.3, 2.9, 3.5, 3.8, 6.1, 6.6, 7.2, 7.7, 8.5};
  for (size_t j = 0; j < ts.size(); ++j) {
    lane.samples.push_back({static_cast<int>(j), Eigen::Vector2d(100.0 + j, 200.0), 0.5});
    lane.t.push_back(ts[j]);
  }
  LaneOptions options;
  options.min_samples_per_segment = 2;
  int cut = 0;
  const std::vector<LaneLandmark> pieces = CutToObserved({lane}, options, &cut);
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

TEST(CutToObserved, DropsALaneWithoutSamples) {
  LaneLandmark lane;
  lane.spline = CatmullRomSpline({{-10, 0, 0}, {0, 0, 0}, {10, 0, 0}, {20, 0, 0}, {30, 0, 0}});
  const LaneOptions options;
  int cut = 0;
  EXPECT_TRUE(CutToObserved({lane}, options, &cut).empty());
  EXPECT_EQ(cut, 2);
}

}  // namespace
}  // namespace semroad
