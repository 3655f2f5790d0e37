// A stretch of hills mapped driving each way (rendered frames, the image detector, the mapping
// job as `semroad map` runs it): a dash corner's index must mean the same corner whichever way
// the car drove, or a map made one way cannot be merged with or localized on from the other.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "core/common/file_io.h"
#include "core/eval/map_eval.h"
#include "core/io/frame_labels.h"
#include "core/mapping/mapping_pipeline.h"
#include "core/perception/image_detector.h"
#include "sim/oracle/oracle_detector.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/simulate_job.h"
#include "sim/world/ground_truth_io.h"
#include "tests/test_support.h"

namespace semroad {
namespace {

constexpr double kWindowS = 16.0;

struct DirectionMaps {
  SemanticMap forward, backward;
  MapErrors forward_errors, backward_errors;
  std::vector<FrameDetections> oracle_backward;  // the oracle on the backward drive's frames
  std::vector<FrameLabels> labels_backward;
  WorldTruth truth;
};

// Both drives over s = 30-130 m of the loop, each in the lane beside the centre line, so each
// sees the other's dashed line across it (the first seconds of each drive, from rest).
DirectionMaps MapBothWays() {
  sim::Scenario scenario = sim::LoadScenario(testing::SourcePath("scenarios/hills.yaml")).value();
  for (sim::RouteOptions& r : scenario.routes) {
    if (r.name == "loop_inner") r.start_s_m = 30.0;
    if (r.name == "loop_reverse") {
      r.start_s_m = 130.0;
      r.lane = 0;
    }
  }
  const sim::World world = sim::GenerateWorld(scenario.world);
  const std::string dir = ::testing::TempDir() + "/semroad_direction_" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  sim::SimulateOptions simulate;
  simulate.max_duration_s = kWindowS;
  simulate.drives = {"map_hills", "map_reverse"};
  std::ostringstream quiet;
  SEMROAD_CHECK(sim::RunSimulateJob(scenario, world, dir + "/datasets", simulate, quiet).ok());
  SEMROAD_CHECK(sim::WriteWorldGroundTruth(world, dir + "/ground_truth").ok());
  const WorldTruth truth = ReadWorldTruth(dir + "/ground_truth").value();
  DirectionMaps out;
  out.truth = truth;
  for (const bool forward : {true, false}) {
    const Dataset dataset =
        ReadDataset(dir + "/datasets/" + (forward ? "map_hills" : "map_reverse")).value();
    ImageDetector detector(dataset.camera_calibration);
    const MappingResult result = RunMapping(dataset, &detector, MappingOptions{}, quiet).value();
    const SemanticMap map =
        DecodeSemanticMap(EncodeSemanticMap(BuildSemanticMap(dataset, result, 5.0)),
                          "direction.smap")
            .value();
    (forward ? out.forward : out.backward) = map;
    (forward ? out.forward_errors : out.backward_errors) = EvaluateMap(map, truth);
    if (forward) continue;
    const sim::OracleDetector oracle(dataset.dir, sim::OracleOptions{});
    for (const CameraFrame& f : dataset.frames) {
      const std::string path =
          dataset.dir + "/mav0/cam0/labels/" + std::to_string(f.t_ns) + ".json";
      out.labels_backward.push_back(ParseLabels(ReadFile(path).value(), path).value());
      out.oracle_backward.push_back(oracle.FromLabels(out.labels_backward.back()));
    }
  }
  std::filesystem::remove_all(dir);
  return out;
}

std::vector<const MapLandmark*> DashCorners(const SemanticMap& map) {
  std::vector<const MapLandmark*> out;
  for (const MapLandmark& l : map.landmarks)
    if (l.semantic_class == SemanticClass::kLaneDashed) out.push_back(&l);
  return out;
}

void ExpectDashCornersOnTheirTrueCorners(const DirectionMaps& m) {
  for (const MapErrors* e : {&m.forward_errors, &m.backward_errors}) {
    const MapErrors::Stats& dash = e->landmarks_by_class.at("lane_dashed");
    printf("dash corners: %d, median %.3f m, RMS %.3f m\n", dash.count, dash.median_m, dash.rms_m);
    ASSERT_GT(dash.count, 20);
    // Against the true corner of their index: indexed by the direction of travel, the backward
    // drive's lay a dash's length off (6 m). Measured 9.9 cm forward, 6.5 cm backward (16 s from
    // rest: the far line's corners, 10-15 cm off along the view, are half of them); held to a
    // dash's width.
    constexpr double kDashMedianTolM = 0.15;
    EXPECT_LT(dash.median_m, kDashMedianTolM);
  }
}

// A dash end: its corner of index 0 and its corner of index 1.
struct DashEnd {
  Eigen::Vector3d p0, p1;
  Eigen::Vector3d Middle() const { return 0.5 * (p0 + p1); }
};

// Each corner of index 0 with the nearest of index 1 within 0.3 m (a dash is 0.15 m wide; the
// next end lies 2 m or more along the line).
std::vector<DashEnd> Ends(const std::vector<std::pair<int, Eigen::Vector3d>>& corners) {
  constexpr double kAcrossM = 0.3;
  std::vector<DashEnd> out;
  for (const auto& [index, p] : corners) {
    if (index != 0) continue;
    const Eigen::Vector3d* partner = nullptr;
    double best = kAcrossM;
    for (const auto& [other_index, q] : corners) {
      if (other_index == 1 && (q - p).norm() < best) {
        best = (q - p).norm();
        partner = &q;
      }
    }
    if (partner != nullptr) out.push_back({p, *partner});
  }
  return out;
}

std::vector<DashEnd> Ends(const SemanticMap& map) {
  std::vector<std::pair<int, Eigen::Vector3d>> corners;
  for (const MapLandmark* l : DashCorners(map)) corners.emplace_back(l->index, l->p_world);
  return Ends(corners);
}

// The end of `ends` whose middle lies nearest `end`'s, within `radius_m`; null if none.
const DashEnd* NearestEnd(const std::vector<DashEnd>& ends, const DashEnd& end, double radius_m) {
  const DashEnd* nearest = nullptr;
  for (const DashEnd& e : ends) {
    const double d = (e.Middle() - end.Middle()).norm();
    if (d < radius_m) {
      radius_m = d;
      nearest = &e;
    }
  }
  return nearest;
}

// Whether two ends name their corners alike (index 0 on the same side: +1), the other way
// round (-1), or cannot tell (0): an end whose corners do not lie across its dash, within
// 45 deg, was placed too poorly to say (a far line's last view, one corner 0.15 m along).
int SameOrder(const DashEnd& a, const DashEnd& b) {
  const double cos = (a.p1 - a.p0).normalized().dot((b.p1 - b.p0).normalized());
  return cos > M_SQRT1_2 ? 1 : cos < -M_SQRT1_2 ? -1 : 0;
}

// Judged by ends, not corners: the far line is placed up to a dash's width (0.15 m) across, so
// a corner may lie on the true corner of the other index beside its own; its end's corners
// still lie in their order across the dash.
void ExpectEndsNamedAsTheTruthAndAlike(const DirectionMaps& m) {
  std::vector<std::pair<int, Eigen::Vector3d>> true_corners;
  for (const WorldTruth::Keypoint& k : m.truth.keypoints)
    if (k.semantic_class == SemanticClass::kLaneDashed)
      true_corners.emplace_back(k.index, k.p_world);
  const std::vector<DashEnd> truth = Ends(true_corners);
  const std::vector<DashEnd> forward = Ends(m.forward), backward = Ends(m.backward);
  // An end mapped 0.5 m off at most (along the line, the far one's).
  constexpr double kSameEndM = 0.5;
  for (const std::vector<DashEnd>* ends : {&forward, &backward}) {
    int right = 0, wrong = 0;
    for (const DashEnd& e : *ends) {
      const DashEnd* t = NearestEnd(truth, e, kSameEndM);
      if (t == nullptr) continue;
      const int order = SameOrder(e, *t);
      right += order > 0;
      wrong += order < 0;
    }
    printf("%s: %zu ends, %d named as the true end, %d the other way round\n",
           ends == &forward ? "forward" : "backward", ends->size(), right, wrong);
    EXPECT_GT(right, 10);
    EXPECT_EQ(wrong, 0);
  }
  int agree = 0, disagree = 0;
  for (const DashEnd& f : forward) {
    const DashEnd* b = NearestEnd(backward, f, kSameEndM);
    if (b == nullptr) continue;
    const int order = SameOrder(f, *b);
    agree += order > 0;
    disagree += order < 0;
  }
  printf("ends mapped both ways: %d named alike, %d the other way round\n", agree, disagree);
  EXPECT_GT(agree, 10);
  EXPECT_EQ(disagree, 0);
}

// The oracle indexes as the image detector does: of a pair, the end nearer the camera than its
// dash's other end has its index 0 on the image's left, the far end its index 1.
void ExpectOracleIndexingAsTheImageDetector(const DirectionMaps& m) {
  // Within 30 m a dash's ends lie apart by more than the oracle's noise (1.5 px sigma).
  constexpr double kNearM = 30.0, kMatchPx = 6.0;
  int judged = 0, right = 0;
  for (size_t f = 0; f < m.labels_backward.size(); ++f) {
    const std::vector<CornerLabel>& corners = m.labels_backward[f].corners;
    const auto find = [&](int lane, int dash, int around) -> const CornerLabel* {
      for (const CornerLabel& c : corners)
        if (c.lane_id == lane && c.dash == dash && c.corner == around) return &c;
      return nullptr;
    };
    for (const LaneCornerPair& pair : m.oracle_backward[f].corner_pairs) {
      ASSERT_LE(pair.corners[0].pixel.x(), pair.corners[1].pixel.x() + 3.0);  // noise: 1-2 px
      // The labelled dash end whose corners of the pair's indices lie at the pair's corners.
      double best = kMatchPx;
      const CornerLabel *end = nullptr, *other_end = nullptr;
      for (const CornerLabel& c : corners) {
        if (DashCornerIndex(c.corner) != pair.corners[0].index) continue;
        const int partner = c.corner < 2 ? 1 - c.corner : 5 - c.corner;  // 0-1, 2-3
        const CornerLabel* p = find(c.lane_id, c.dash, partner);
        const CornerLabel* o = find(c.lane_id, c.dash, (c.corner + 2) % 4);
        if (p == nullptr || o == nullptr) continue;
        const double cost = std::max((c.point.pixel - pair.corners[0].pixel).norm(),
                                     (p->point.pixel - pair.corners[1].pixel).norm());
        if (cost < best) {
          best = cost;
          end = &c;
          other_end = o;
        }
      }
      if (end == nullptr || end->point.depth_m > kNearM) continue;
      ++judged;
      right += pair.NearEnd() == (end->point.depth_m < other_end->point.depth_m);
    }
  }
  printf("oracle pairs judged against their dash's other end: %d, %d right\n", judged, right);
  ASSERT_GT(judged, 50);
  EXPECT_EQ(right, judged);
}

// One test: each ctest process renders and maps both drives anew.
TEST(MappingDirectionTest, MappedEachWayADashCornersIndexNamesOneCorner) {
  const DirectionMaps m = MapBothWays();
  ExpectDashCornersOnTheirTrueCorners(m);
  ExpectEndsNamedAsTheTruthAndAlike(m);
  ExpectOracleIndexingAsTheImageDetector(m);
}

}  // namespace
}  // namespace semroad
