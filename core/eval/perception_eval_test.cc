#include "core/eval/perception_eval.h"

#include <gtest/gtest.h>

#include <cmath>

namespace semroad {
namespace {

// One frame: a lamp, a sign pole, an arrow (all detectable), a tiny far lamp (not detectable),
// a dashed lane contour of 10 samples and one pair of dash corners.
FrameLabels Labels() {
  FrameLabels l;
  l.t_ns = 7;
  l.appearance = "winter";
  l.width = 640;
  l.height = 400;
  const auto object = [&](int id, SemanticClass c, std::array<int, 4> box, int px) {
    ObjectLabel o;
    o.instance_id = id;
    o.semantic_class = c;
    o.box = box;
    o.visible_px = px;
    for (int k = 0; k < 3; ++k) {
      o.keypoints.push_back({k, Eigen::Vector2d(box[0] + 2.0 * k, box[1] + 3.0 * k), 10.0, true});
    }
    l.objects.push_back(o);
  };
  object(1, SemanticClass::kStreetLamp, {100, 50, 120, 250}, 900);
  object(2, SemanticClass::kSignPole, {300, 80, 330, 200}, 800);
  object(3, SemanticClass::kArrowStraight, {200, 300, 260, 330}, 1200);
  object(4, SemanticClass::kStreetLamp, {500, 150, 501, 160}, 12);  // too small to ask for
  LaneLabel lane;
  lane.instance_id = 9;
  lane.semantic_class = SemanticClass::kLaneDashed;
  for (int i = 0; i < 10; ++i)
    lane.samples.push_back({i, Eigen::Vector2d(400.0 + 5 * i, 390.0 - 10 * i), 5.0, true});
  l.lanes.push_back(lane);
  l.corners.push_back({9, 0, 0, {0, Eigen::Vector2d(410, 370), 5.0, true}});
  l.corners.push_back({9, 0, 1, {1, Eigen::Vector2d(420, 370), 5.0, true}});
  return l;
}

// Detections that match the labels exactly, as a perfect detector would report them.
FrameDetections Perfect(const FrameLabels& l) {
  FrameDetections d;
  d.t_ns = l.t_ns;
  for (const ObjectLabel& o : l.objects) {
    if (o.visible_px < 30) continue;
    ObjectDetection det;
    det.semantic_class = o.semantic_class;
    det.box = {1.0 * o.box[0], 1.0 * o.box[1], 1.0 * o.box[2], 1.0 * o.box[3]};
    for (const KeypointLabel& k : o.keypoints) det.keypoints.push_back({k.index, k.pixel, 1.0});
    d.objects.push_back(det);
  }
  LaneDetection lane;
  for (const KeypointLabel& s : l.lanes[0].samples) lane.samples.push_back(s.pixel);
  d.lanes.push_back(lane);
  LaneCornerPair pair;
  pair.corners = {KeypointDetection{0, l.corners[0].point.pixel, 1.0},
                  KeypointDetection{1, l.corners[1].point.pixel, 1.0}};
  d.corner_pairs.push_back(pair);
  return d;
}

TEST(PerceptionEvalTest, APerfectDetectorScoresOneAndZeroError) {
  PerceptionEvaluator e;
  const FrameLabels l = Labels();
  e.Add(l, Perfect(l));
  for (int g = 0; g < kPerceptionGroups; ++g) {
    EXPECT_EQ(e.overall()[g].precision(), 1.0)
        << PerceptionGroupName(static_cast<PerceptionGroup>(g));
    EXPECT_EQ(e.overall()[g].recall(), 1.0) << PerceptionGroupName(static_cast<PerceptionGroup>(g));
    EXPECT_EQ(e.overall()[g].median_error_px(), 0.0);
  }
  EXPECT_EQ(e.overall()[static_cast<int>(PerceptionGroup::kPoles)].true_positives,
            1);  // not the tiny lamp
  ASSERT_EQ(e.by_appearance().count("winter"), 1u);
}

TEST(PerceptionEvalTest, MissesPhantomsWrongClassesAndOffsetsAreCounted) {
  PerceptionEvaluator e;
  const FrameLabels l = Labels();
  FrameDetections d = Perfect(l);
  d.objects[1].semantic_class = SemanticClass::kTrafficLight;  // the sign reported as a pole
  d.objects.erase(d.objects.begin() + 2);                      // the arrow missed
  ObjectDetection phantom = d.objects[0];
  phantom.box = {10, 10, 30, 30};
  d.objects.push_back(phantom);                                // a lamp where there is none
  for (Eigen::Vector2d& p : d.lanes[0].samples) p.x() += 1.0;  // samples 1 px off (0.89 px normal)
  d.lanes[0].samples.push_back(Eigen::Vector2d(100, 100));     // a stray sample
  e.Add(l, d);
  const GroupTable& t = e.overall();
  const GroupStats& poles = t[static_cast<int>(PerceptionGroup::kPoles)];
  EXPECT_EQ(poles.true_positives, 1);
  EXPECT_EQ(poles.false_positives, 2);  // the phantom and the sign taken for a traffic light
  const GroupStats& signs = t[static_cast<int>(PerceptionGroup::kSigns)];
  EXPECT_EQ(signs.false_negatives, 1);
  EXPECT_EQ(t[static_cast<int>(PerceptionGroup::kGround)].recall(), 0.0);
  const GroupStats& lanes = t[static_cast<int>(PerceptionGroup::kLaneSamples)];
  EXPECT_EQ(lanes.true_positives, 10);
  EXPECT_EQ(lanes.false_positives, 1);
  EXPECT_EQ(lanes.false_negatives, 0);
  // Distance to the labelled polyline (slope 2:1 down-right): 1 px across is 2 / sqrt(5) px off.
  EXPECT_NEAR(lanes.median_error_px(), 2.0 / std::sqrt(5.0), 1e-9);
  const std::string json = PerceptionResultsJson(e, nullptr, "test");
  EXPECT_NE(json.find("\"median_px_error\""), std::string::npos);
  EXPECT_NE(PerceptionTableMarkdown(e, "t").find("| precision %"), std::string::npos);
}

TEST(PerceptionEvalTest, LaneRecallCountsLabelledSamplesNotDetectedOnes) {
  // A contour detected densely (four samples per labelled one) along half of the labelled
  // line: recall is the half of the labels covered, however many samples the detector reports.
  PerceptionEvaluator e;
  const FrameLabels l = Labels();
  FrameDetections d = Perfect(l);
  d.objects.clear();
  d.lanes[0].samples.clear();
  for (double i = 0.0; i <= 4.0; i += 0.25)
    d.lanes[0].samples.push_back(Eigen::Vector2d(400.0 + 5 * i, 390.0 - 10 * i));
  e.Add(l, d);
  const GroupStats& lanes = e.overall()[static_cast<int>(PerceptionGroup::kLaneSamples)];
  EXPECT_EQ(lanes.true_positives, 17);  // every detected sample lies on the line
  EXPECT_EQ(lanes.labels_found + lanes.false_negatives, 10);
  EXPECT_EQ(lanes.false_negatives, 5);  // labelled samples 5 to 9 lie beyond 3 px of it
  EXPECT_DOUBLE_EQ(lanes.recall(), 0.5);
  EXPECT_DOUBLE_EQ(lanes.precision(), 1.0);
}

TEST(PerceptionEvalTest, RecallIsSplitByTheLabelsDistance) {
  // Two lamps, 15 m and 45 m away; only the near one is detected. Lane samples 5 m deep.
  PerceptionEvaluator e;
  FrameLabels l = Labels();
  l.objects[0].distance_m = 15.0;
  ObjectLabel far = l.objects[0];
  far.instance_id = 5;
  far.distance_m = 45.0;
  far.box = {560, 100, 565, 200};
  l.objects.push_back(far);
  FrameDetections d = Perfect(l);
  d.objects.pop_back();  // the far lamp missed
  e.Add(l, d);
  const GroupStats& poles = e.overall()[static_cast<int>(PerceptionGroup::kPoles)];
  EXPECT_EQ(RecallBinOf(15.0), 1);
  EXPECT_EQ(RecallBinOf(45.0), 4);
  EXPECT_EQ(RecallBinOf(500.0), kRecallBins - 1);
  EXPECT_EQ(poles.asked_by_distance[1], 1);
  EXPECT_DOUBLE_EQ(poles.recall_in_bin(1), 1.0);
  EXPECT_EQ(poles.asked_by_distance[4], 1);
  EXPECT_DOUBLE_EQ(poles.recall_in_bin(4), 0.0);
  EXPECT_TRUE(std::isnan(poles.recall_in_bin(0)));  // nothing asked there
  const GroupStats& lanes = e.overall()[static_cast<int>(PerceptionGroup::kLaneSamples)];
  EXPECT_EQ(lanes.asked_by_distance[0], 10);
  EXPECT_DOUBLE_EQ(lanes.recall_in_bin(0), 1.0);
  EXPECT_NE(PerceptionTableMarkdown(e, "t").find("| recall % at 40-60 m (labels) | 0.0 (1)"),
            std::string::npos);
}

TEST(PerceptionEvalTest, ALaneIsNamedOnlyWhereItsLineCanBeToldFromTheNext) {
  // The two lines of a double line, upright in the image, 6 px apart in rows 391-300, 2 px in
  // rows 290-200 and 0.5 px in rows 190-100 (far, where a detector's error is as large). A
  // detection 0.2 px off the first line names it where the second lies 5.8 or 1.8 px from its
  // samples (within match_px, 3 px, of both, but clearly nearer one); where the second lies
  // 0.3 px away it names nothing; nor does a detection of fewer samples than a label needs (4).
  FrameLabels l;
  l.width = 640;
  l.height = 400;
  constexpr double kApartPx[3] = {6.0, 2.0, 0.5};
  for (const int id : {7, 9}) {
    LaneLabel line;
    line.instance_id = id;
    for (int i = 0; i < 30; ++i) {
      const double u = 300.0 + (id == 9 ? kApartPx[i / 10] : 0.0);
      line.samples.push_back({i, Eigen::Vector2d(u, 390.0 - 10 * i), 5.0 + i, true});
    }
    l.lanes.push_back(line);
  }
  FrameDetections d;
  const auto detection = [&](int first_sample, int n) {
    LaneDetection lane;
    for (int i = first_sample; i < first_sample + n; ++i)
      lane.samples.emplace_back(300.2, 390.0 - 10 * i);
    d.lanes.push_back(lane);
  };
  detection(0, 10);
  detection(11, 8);  // the joins between the parts left out
  detection(21, 9);
  detection(0, 3);
  const DetectionTruthIds ids = TruthIdsOf(l, d, PerceptionEvalOptions{});
  ASSERT_EQ(ids.lanes.size(), 4u);
  EXPECT_EQ(ids.lanes[0], 7);
  EXPECT_EQ(ids.lanes[1], 7);
  EXPECT_EQ(ids.lanes[2], -1);
  EXPECT_EQ(ids.lanes[3], -1);
}

// A dash far ahead, 2 px long: each end's corner of index 0 lies within the match radius of the
// other end's, diagonally across the dash. The end a pair is (near: index 0 on the image's left)
// picks the labelled end whose corners lie in that order.
TEST(TruthIdsOf, AFarDashsPairIsOfItsOwnEnd) {
  FrameLabels l;
  const auto corner = [&](int around, double u, double v) {
    l.corners.push_back({9, 4, around, {around, Eigen::Vector2d(u, v), 30.0, true}});
  };
  corner(0, 300.0, 200.0);  // start-left: the near end's left
  corner(1, 302.0, 200.0);
  corner(2, 301.6, 198.0);  // end-right: the far end's right in the image
  corner(3, 300.4, 198.0);
  FrameDetections d;
  LaneCornerPair near, far;
  near.corners = {KeypointDetection{0, {300.0, 200.0}, 1.0},
                  KeypointDetection{1, {302.0, 200.0}, 1.0}};
  far.corners = {KeypointDetection{1, {300.4, 198.0}, 1.0},
                 KeypointDetection{0, {301.6, 198.0}, 1.0}};
  d.corner_pairs = {near, far};
  ASSERT_TRUE(near.NearEnd());
  ASSERT_FALSE(far.NearEnd());
  const DetectionTruthIds ids = TruthIdsOf(l, d, PerceptionEvalOptions{});
  ASSERT_EQ(ids.corner_pairs.size(), 2u);
  const int64_t dash_end = 2 * (9 * 100000 + 4);  // + 0 the start, + 1 the end
  EXPECT_EQ(ids.corner_pairs[0], dash_end);
  EXPECT_EQ(ids.corner_pairs[1], dash_end + 1);
}

}  // namespace
}  // namespace semroad
