#include "sim/oracle/oracle_detector.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace semroad::sim {
namespace {

// Synthetic labels: many fully visible objects, lanes and corners at known pixels, so that the
// oracle's statistics can be measured against what it was asked for.
FrameLabels ManyLabels(int64_t t_ns) {
  FrameLabels l;
  l.t_ns = t_ns;
  l.width = 640;
  l.height = 400;
  for (int i = 0; i < 60; ++i) {
    ObjectLabel o;
    o.instance_id = 100 + i;
    o.semantic_class = i % 3 == 0   ? SemanticClass::kStreetLamp
                       : i % 3 == 1 ? SemanticClass::kSignPole
                                    : SemanticClass::kArrowStraight;
    o.visible_px = 400;
    o.box = {100 + i, 100, 140 + i, 200};
    for (int k = 0; k < 4; ++k) o.keypoints.push_back({k, {110.0 + i + 5 * k, 150.0}, 20.0, true});
    o.keypoints.push_back({4, {300.0, 300.0}, 20.0, false});  // occluded: never reported
    l.objects.push_back(o);
  }
  LaneLabel lane;
  lane.instance_id = 7;
  lane.semantic_class = SemanticClass::kLaneDashed;
  for (int i = 0; i < 40; ++i)
    lane.samples.push_back({i, {200.0 + i, 380.0 - 4 * i}, 10.0, i != 20});
  l.lanes.push_back(lane);
  for (int d = 0; d < 10; ++d) {
    for (int c = 0; c < 4; ++c)
      l.corners.push_back({7, d, c, {c, {300.0 + 10 * c, 50.0 + 20 * d}, 10.0, true}});
  }
  return l;
}

TEST(OracleDetectorTest, ReportsWhatItIsAskedFor) {
  OracleOptions options;
  options.poles = {1.0, 0.9, 0.95};
  options.signs = {1.0, 0.9, 0.95};
  options.ground = {1.0, 0.9, 0.95};
  const OracleDetector oracle("unused", options);
  int reports = 0, true_reports = 0, truths = 0, corners = 0;
  constexpr int kFrames = 400;
  std::vector<double> errors;  // |v error|: every true keypoint lies at v = 150
  for (int f = 0; f < kFrames; ++f) {
    const FrameLabels labels = ManyLabels(1000 + f);
    const FrameDetections d = oracle.FromLabels(labels);
    truths += static_cast<int>(labels.objects.size());
    for (const ObjectDetection& o : d.objects) {
      reports += 1;
      if (o.score < 1.0) continue;  // a phantom
      true_reports += 1;
      EXPECT_EQ(o.keypoints.size(), 4u) << "an occluded keypoint was reported";
      for (const KeypointDetection& k : o.keypoints)
        errors.push_back(std::abs(k.pixel.y() - 150.0));
    }
    // The occluded lane sample splits the contour into two runs.
    EXPECT_EQ(d.lanes.size(), 2u);
    corners += static_cast<int>(d.corner_pairs.size());
  }
  // 24 000 objects: recall 0.9 and precision 0.95, each within 1 % (binomial sigma 0.2 %).
  EXPECT_NEAR(static_cast<double>(true_reports) / truths, 0.9, 0.01);
  EXPECT_NEAR(static_cast<double>(true_reports) / reports, 0.95, 0.01);
  // |v error| of a 1 px Gaussian has median 0.674 px; within 0.02 px over ~86 000 draws.
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  EXPECT_NEAR(errors[errors.size() / 2], 0.674, 0.02);
  // Two pairs per dash, every one reported (recall 1, precision 1 by default).
  EXPECT_EQ(corners, kFrames * 20);
}

TEST(OracleDetectorTest, TheSameFrameGivesTheSameDetections) {
  const OracleDetector oracle("unused", OracleOptions{});
  const FrameDetections a = oracle.FromLabels(ManyLabels(5)), b = oracle.FromLabels(ManyLabels(5));
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    ASSERT_EQ(a.objects[i].keypoints.size(), b.objects[i].keypoints.size());
    for (size_t k = 0; k < a.objects[i].keypoints.size(); ++k)
      EXPECT_EQ(a.objects[i].keypoints[k].pixel, b.objects[i].keypoints[k].pixel);
  }
  // The reported sigma is the paper's median error (Table I) for the class's group.
  EXPECT_NEAR(a.objects[0].keypoints[0].sigma_px, 1.952, 1e-3);
  EXPECT_NEAR(a.lanes[0].sigma_px, 0.524, 1e-3);
}

TEST(OracleDetectorTest, MissingLabelsAreAnError) {
  OracleDetector oracle("/nonexistent/dataset", OracleOptions{});
  const Result<FrameDetections> d = oracle.Detect(42, cv::Mat());
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().message.find("/nonexistent/dataset/mav0/cam0/labels/42.json"),
            std::string::npos)
      << d.error().message;
}

}  // namespace
}  // namespace semroad::sim
