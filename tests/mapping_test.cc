// Semantic mapping (core/mapping) on a rendered drive with oracle detections, against the
// world's exact keypoints.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "core/estimation/gnss_inertial.h"
#include "core/estimation/manifolds.h"
#include "core/eval/map_eval.h"
#include "core/mapping/mapping_pipeline.h"
#include "core/mapping/reidentification.h"
#include "core/mapping/reidentification_eval.h"
#include "core/mapping/semantic_landmarks.h"
#include "core/tracking/frame_motion.h"
#include "core/tracking/frame_tracker.h"
#include "sim/oracle/oracle_detector.h"
#include "sim/scenario/frame_maker.h"
#include "sim/world/ground_truth_io.h"
#include "tests/rendered_window.h"
#include "tests/simulated_dataset.h"

namespace semroad::sim {
namespace {

// Eight seconds of map_summer (RTK) rendered once: lamps, traffic lights, a sign pole, ground
// signs and dashes.
struct RenderedWindow {
  Scenario scenario;
  World world;
  testing::SimulatedDataset streams;
  std::vector<int64_t> times_ns;
  std::vector<RenderedFrame> frames;
};

const RenderedWindow& Window() {
  static const RenderedWindow* window = [] {
    auto* w = new RenderedWindow;
    w->scenario = LoadScenario(testing::SourcePath("scenarios/town_loop.yaml")).value();
    w->world = GenerateWorld(w->scenario.world);
    w->streams = testing::SimulateStreams("scenarios/town_loop.yaml", "map_summer");
    testing::RenderedFrames rendered =
        testing::RenderFrames(w->scenario, w->world, "map_summer", w->streams.dataset, 140, 80);
    w->times_ns = std::move(rendered.times_ns);
    w->frames = std::move(rendered.frames);
    return w;
  }();
  return *window;
}

struct LandmarkErrors {
  int triangulated = 0;
  ReidentificationErrors merges;  // against the truth instance each track followed most
  MapErrors map;  // the map's landmarks and lanes against the world's ground truth files
  std::vector<double> all;
  std::map<std::string, std::vector<double>> by_class;
  double Median() const {
    std::vector<double> v = all;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  }
};

// Detects the window with the oracle, tracks, estimates the drive's trajectory, triangulates
// and adjusts the landmarks, and measures each against the world keypoint of the instance its
// track matched most often.
LandmarkErrors MapWindow(const OracleOptions& oracle_options) {
  const RenderedWindow& w = Window();
  const Dataset& dataset = w.streams.dataset;
  const OracleDetector oracle("", oracle_options);
  const FrameMotion motion(dataset);
  const CameraCalibration& calibration = dataset.camera_calibration;
  FrameTracker tracker(calibration.camera, GroundPlaneFromExtrinsics(calibration.T_body_cam));
  // The trajectory of the whole drive, as mapping estimates it: a short window alone leaves the
  // tilt and the accelerometer bias apart only to a degree or so.
  const std::vector<int64_t> all_frames = SelectKeyframes(dataset, 0.0);
  std::vector<KeyframeState> keyframes =
      InitialStatesFromGnss(dataset, all_frames, GnssInertialOptions{}).value();
  SEMROAD_CHECK(RefineGnssInertial(dataset, GnssInertialOptions{}, &keyframes).ok());
  // The window's keyframes alone are then adjusted, from the drive's solution: the whole drive's
  // IMU chain in every adjustment would take most of the test's time (under the sanitizers above
  // all).
  const auto first = std::lower_bound(all_frames.begin(), all_frames.end(), w.times_ns.front());
  SEMROAD_CHECK(first + w.frames.size() <= all_frames.end() && *first == w.times_ns.front());
  const std::vector<int64_t> window_frames(first, first + w.frames.size());
  keyframes = std::vector<KeyframeState>(
      keyframes.begin() + (first - all_frames.begin()),
      keyframes.begin() + (first - all_frames.begin()) + static_cast<long>(w.frames.size()));
  std::vector<FrameDetections> by_keyframe(keyframes.size());
  TrackTruthVotes truth_votes;
  for (size_t k = 0; k < w.frames.size(); ++k) {
    const SE3 T =
        k == 0 ? SE3::Identity() : motion.CameraMotion(w.times_ns[k - 1], w.times_ns[k]).value();
    const FrameDetections tracked =
        tracker.Track(w.frames[k].image, oracle.FromLabels(w.frames[k].labels), T).detections;
    AddTruthVotes(w.frames[k].labels, tracked, &truth_votes);
    SEMROAD_CHECK(window_frames[k] == w.times_ns[k]);
    by_keyframe[k] = tracked;
  }
  std::vector<SemanticLandmark> landmarks = CollectLandmarks(by_keyframe);
  LandmarkErrors errors;
  const MappingOptions mapping;  // the job's triangulation: loose before merging, strict after
  TriangulationOptions candidates = mapping.triangulation;
  candidates.max_sigma_m = mapping.candidate_max_sigma_m;
  errors.triangulated = TriangulateLandmarks(keyframes, calibration.camera, candidates, &landmarks);
  std::vector<Eigen::Vector4d> planes(
      keyframes.size(), PlaneBlock(GroundPlaneFromExtrinsics(calibration.T_body_cam)));
  std::vector<VerticalPlane> poles;
  const std::vector<LaneTrack> lane_tracks = CollectLaneTracks(by_keyframe);
  std::vector<LaneLandmark> lanes =
      BuildLanes(lane_tracks, keyframes, planes, calibration.camera, LaneOptions{});
  SemanticBundleOptions first_bundle = mapping.bundle;
  first_bundle.max_iterations = mapping.first_adjustment_iterations;
  const auto summary =
      AdjustSemanticBundle(dataset, first_bundle, &keyframes, &landmarks, &lanes, &planes, &poles);
  SEMROAD_CHECK(summary.ok()) << summary.error().message;
  // Sec. II-G: tracks of one entity merged, triangulated again, lanes rebuilt, adjusted again.
  const ReidentificationSummary reid =
      MergeReidentified(keyframes, calibration.camera, mapping.reidentification, &landmarks);
  TriangulateLandmarks(keyframes, calibration.camera, mapping.triangulation, &landmarks);
  lanes = BuildLanes(lane_tracks, keyframes, planes, calibration.camera, LaneOptions{});
  SemanticBundleOptions second_bundle = mapping.bundle;
  second_bundle.max_iterations = mapping.second_adjustment_iterations;
  const auto merged =
      AdjustSemanticBundle(dataset, second_bundle, &keyframes, &landmarks, &lanes, &planes, &poles);
  SEMROAD_CHECK(merged.ok()) << merged.error().message;
  printf("re-identification: %d entities into %d; %zu lanes of %d samples from %zu tracks\n",
         reid.entities_before, reid.entities_after, lanes.size(), merged->lane_samples,
         lane_tracks.size());
  const ReidentificationErrors merges = JudgeMerges(truth_votes, reid.merged_into);
  errors.merges = merges;
  printf("re-identification: precision %d/%d, recall %d/%d pairs of tracks\n", merges.merged_right,
         merges.merged_pairs, merges.same_merged, merges.same_pairs);

  // The map as `semroad map` writes it, judged by the same code as `semroad map --truth`.
  MappingResult result;
  result.keyframes = keyframes;
  for (const SemanticLandmark& l : landmarks) {
    if (l.triangulated) result.landmarks.push_back(l);
  }
  result.lanes = lanes;
  const std::string truth_dir =
      ::testing::TempDir() + "/semroad_mapping_truth_" + std::to_string(getpid());
  SEMROAD_CHECK(WriteWorldGroundTruth(w.world, truth_dir).ok());
  const Result<SemanticMap> stored =
      DecodeSemanticMap(EncodeSemanticMap(BuildSemanticMap(dataset, result, 5.0)), "window.smap");
  errors.map = EvaluateMap(stored.value(), ReadWorldTruth(truth_dir).value());
  std::filesystem::remove_all(truth_dir);
  printf(
      "map: landmarks median %.3f m, %d true keypoints mapped twice; lanes %.0f m, RMS %.3f m, "
      "median %.3f m, %.1f %% within 0.2 m\n",
      errors.map.landmarks.median_m, errors.map.duplicated_keypoints, errors.map.lane_length_m,
      errors.map.lanes.rms_m, errors.map.lanes.median_m, 100.0 * errors.map.lanes_within_20cm);

  std::map<std::pair<int, int>, Eigen::Vector3d> truth_points;
  for (const Entity& e : w.world.entities) {
    for (const Keypoint& k : e.keypoints) truth_points[{e.instance_id, k.index}] = k.p_world;
  }
  for (const SemanticLandmark& l : landmarks) {
    TruthEntity best;
    if (!l.triangulated || !TruthOfTrack(truth_votes, l.track_id, &best)) continue;
    Eigen::Vector3d truth;
    if (l.semantic_class == SemanticClass::kLaneDashed) {
      // TruthIdsOf's dash end code: 2 (lane * 100000 + dash) + end.
      const int lane = static_cast<int>(best.second / 2 / 100000);
      const int dash = static_cast<int>(best.second / 2 % 100000);
      const auto marking =
          std::find_if(w.world.lanes.begin(), w.world.lanes.end(),
                       [&](const LaneMarking& m) { return m.instance_id == lane; });
      SEMROAD_CHECK(marking != w.world.lanes.end());
      // The corner of that end (0, 1 the start; 2, 3 the end) of the landmark's index.
      const int end = static_cast<int>(best.second % 2);
      int around = 2 * end;
      while (DashCornerIndex(around) != l.index) ++around;
      truth = marking->dash_corners.at(dash).at(around);
    } else {
      truth = truth_points.at({static_cast<int>(best.second), l.index});
    }
    const double e = (l.PointInWorld(keyframes) - truth).norm();
    errors.all.push_back(e);
    errors.by_class[SemanticClassName(l.semantic_class)].push_back(e);
  }
  printf("%d of %zu landmarks triangulated, %zu judged: median error %.3f m (%s)\n",
         errors.triangulated, landmarks.size(), errors.all.size(), errors.Median(),
         merged->solve.report.c_str());
  for (const auto& [name, v] : errors.by_class) {
    std::vector<double> s = v;
    std::sort(s.begin(), s.end());
    printf("  %s: %zu, median %.3f m, max %.3f m\n", name.c_str(), s.size(), s[s.size() / 2],
           s.back());
  }
  return errors;
}

// Re-identification in the window (tracks lost and found again): every merge must be right;
// recall is held to 60 % (the issue asks 99 % of both on a revisiting route, measured apart).
void ExpectMergesRight(const LandmarkErrors& e) {
  EXPECT_GT(e.merges.merged_pairs, 4);
  EXPECT_EQ(e.merges.merged_right, e.merges.merged_pairs);
  EXPECT_GE(e.merges.same_merged, 0.6 * e.merges.same_pairs);
  // And the map holds no true keypoint twice (two landmarks within 0.5 m of it): measured none.
  EXPECT_EQ(e.map.duplicated_keypoints, 0);
}

// The two noise levels are two tests, so ctest runs them side by side (each renders the window).
TEST(SemanticMappingTest, NearlyExactKeypointsLandOnTheWorldsKeypoints) {
  // Oracle keypoints with a twentieth of a pixel of noise (and that sigma in the factors): what
  // is left comes from the trajectory (2 cm RTK, 0.1 deg). Measured 0.7 cm median after
  // re-identification; the issue asks for 5 cm, the bound holds the measured level with margin.
  const LandmarkErrors errors = MapWindow(NearlyExactOracleOptions());
  ASSERT_GT(errors.all.size(), 100u);
  constexpr double kExactMedianTolM = 0.02;
  EXPECT_LT(errors.Median(), kExactMedianTolM);
  // Lane splines against the world's contours (sampled every 0.5 m, the nearest contour with its
  // paint on the same side). Measured: median 1.7 cm, RMS 2.9 cm, 99.8 % within 0.2 m (2.3 cm,
  // 7.0 cm and 97.4 % when samples were lifted through their own keyframe's plane alone). The
  // bounds hold the median to about twice the measured level and the share within 0.2 m just
  // under it.
  ASSERT_GT(errors.map.lanes.count, 200);
  EXPECT_LT(errors.map.lanes.median_m, 0.04);
  EXPECT_GT(errors.map.lanes_within_20cm, 0.98);
  // Measured precision 10/10, recall 10/10 pairs of tracks.
  ExpectMergesRight(errors);
}

TEST(SemanticMappingTest, TableINoiseKeypointsLandNearTheWorldsKeypoints) {
  // The paper's Table I noise (1.2 to 1.7 px on poles, signs and ground signs): measured
  // 0.038 m median after re-identification, held to the 5 cm. The map keeps the points
  // certain to 0.25 m: 81 of the window's 131 (the far poles seen along the direction of travel,
  // 0.9 m median before, stay out), so the count is held to 60.
  const LandmarkErrors errors = MapWindow(OracleOptions{});
  ASSERT_GT(errors.all.size(), 60u);
  constexpr double kMedianTolM = 0.05;
  EXPECT_LT(errors.Median(), kMedianTolM);
  // Lanes with Table I's 0.5 px sample noise: measured median 2.0 cm, 99.5 % within 0.2 m.
  ASSERT_GT(errors.map.lanes.count, 200);
  EXPECT_LT(errors.map.lanes.median_m, 0.06);
  EXPECT_GT(errors.map.lanes_within_20cm, 0.97);
  // Measured precision 6/6, recall 6/6 pairs of tracks.
  ExpectMergesRight(errors);
}

}  // namespace
}  // namespace semroad::sim
