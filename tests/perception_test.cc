// The image detector on rendered frames, judged against their ray-cast labels.

#include <gtest/gtest.h>

#include <array>
#include <functional>
#include <memory>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "core/eval/perception_eval.h"
#include "core/perception/ground_sign_detector.h"
#include "core/perception/image_detector.h"
#include "core/perception/lane_detector.h"
#include "core/perception/learned/head_decoder.h"
#include "core/perception/learned/head_layout.h"
#include "core/perception/learned/training_sample.h"
#include "core/perception/point_features.h"
#include "core/perception/pole_detector.h"
#include "sim/render/camera_sensor.h"
#include "sim/scenario/frame_maker.h"
#include "sim/scenario/simulate_job.h"
#include "sim/scenario/world_job.h"
#include "tests/test_support.h"

namespace semroad::sim {
namespace {

using DetectFn = std::function<void(const Scenario&, const cv::Mat&, FrameDetections*)>;

// Renders a scenario's drive at the given times, each frame handed to `look`.
void ForEachFrame(const std::string& scenario_file,
                  const std::string& drive_name,
                  const std::vector<double>& times,
                  const std::function<void(const Scenario&, const RenderedFrame&)>& look) {
  const Scenario scenario = LoadScenario(testing::SourcePath(scenario_file)).value();
  const World world = GenerateWorld(scenario.world);
  const DriveOptions& drive = *scenario.FindDrive(drive_name);
  const Trajectory trajectory = DriveTrajectory(scenario, world, drive).value();
  FrameMaker maker(scenario, world);
  maker.StartDrive(drive, trajectory, times);
  for (double t : times) look(scenario, maker.Make(t, kDriveEpochNs, 0));
}

// Rendered frames of a scenario's drive at the given times, rendered once and judged as each of
// `detectors` finds them.
std::vector<PerceptionEvaluator> JudgeEachOnDrive(const std::string& scenario_file,
                                                  const std::string& drive_name,
                                                  const std::vector<double>& times,
                                                  const std::vector<DetectFn>& detectors) {
  std::vector<PerceptionEvaluator> evaluators(detectors.size());
  ForEachFrame(scenario_file, drive_name, times,
               [&](const Scenario& scenario, const RenderedFrame& frame) {
                 for (size_t i = 0; i < detectors.size(); ++i) {
                   FrameDetections detections;
                   detectors[i](scenario, frame.image, &detections);
                   evaluators[i].Add(frame.labels, detections);
                 }
               });
  return evaluators;
}

PerceptionEvaluator JudgeOnDrive(const std::string& scenario_file,
                                 const std::string& drive_name,
                                 const std::vector<double>& times,
                                 const DetectFn& detect) {
  return JudgeEachOnDrive(scenario_file, drive_name, times, {detect}).front();
}

// town_loop's loc_summer drive.
PerceptionEvaluator JudgeOnSummerDrive(const std::vector<double>& times, const DetectFn& detect) {
  return JudgeOnDrive("scenarios/town_loop.yaml", "loc_summer", times, detect);
}

// A detector of type D, built with `options` from the scenario's rig on the first frame.
template <typename D, typename... Options>
DetectFn DetectWith(const Options&... options) {
  auto detector = std::make_shared<std::unique_ptr<D>>();
  return
      [detector, options...](const Scenario& scenario, const cv::Mat& image, FrameDetections* out) {
        if (!*detector)
          *detector = std::make_unique<D>(scenario.rig.camera, scenario.rig.T_body_cam, options...);
        (*detector)->Detect(image, out);
      };
}

// Labels found, and asked for, beyond the first distance bin (10 m).
int64_t FoundBeyond10m(const GroupStats& g) { return g.labels_found - g.found_by_distance[0]; }
int64_t AskedBeyond10m(const GroupStats& g) {
  return g.true_positives + g.false_negatives - g.asked_by_distance[0];
}

// One group on `times` of summer_noon (seasons.yaml), rendered once and judged by two
// detectors (a rule's and the same without it); printed.
std::array<GroupStats, 2> JudgeBothWays(const std::vector<double>& times,
                                        PerceptionGroup group,
                                        const DetectFn& with,
                                        const DetectFn& without) {
  const std::vector<PerceptionEvaluator> evaluators =
      JudgeEachOnDrive("scenarios/seasons.yaml", "summer_noon", times, {with, without});
  std::array<GroupStats, 2> stats;
  for (size_t i = 0; i < 2; ++i) {
    const GroupStats& g = stats[i] = evaluators[i].overall()[static_cast<int>(group)];
    std::printf(
        "%s %s: %ld true, %ld false; beyond 10 m %ld found of %ld, beyond 20 m %ld of %ld\n",
        PerceptionGroupName(group), i == 0 ? "with the rule" : "without",
        static_cast<long>(g.true_positives), static_cast<long>(g.false_positives),
        static_cast<long>(FoundBeyond10m(g)), static_cast<long>(AskedBeyond10m(g)),
        static_cast<long>(FoundBeyond10m(g) - g.found_by_distance[1]),
        static_cast<long>(AskedBeyond10m(g) - g.asked_by_distance[1]));
  }
  return stats;
}

TEST(ImageDetectorTest, LanesAndDashCornersOnASummerDrive) {
  std::vector<double> times;
  for (double t = 2.0; t < 60.0; t += 4.0) times.push_back(t);
  const PerceptionEvaluator evaluator =
      JudgeOnSummerDrive(times, DetectWith<LaneDetector>(LaneDetectorOptions{}, InverseResponse()));
  const GroupStats& samples = evaluator.overall()[static_cast<int>(PerceptionGroup::kLaneSamples)];
  const GroupStats& corners = evaluator.overall()[static_cast<int>(PerceptionGroup::kLaneCorners)];
  std::printf(
      "lane samples: precision %.3f recall %.3f median %.3f px; corners: precision %.3f "
      "recall %.3f median %.3f px\n",
      samples.precision(), samples.recall(), samples.median_error_px(), corners.precision(),
      corners.recall(), corners.median_error_px());
  // Floors at the detector's measured level on this drive (the 95 % / 90 % are not
  // reached yet), so that a regression shows. Errors: well within the 0.7 px (samples)
  // and 1.0 px (corners), measured 0.19 and 0.61 px (0.50 px with corners placed to 22 m only:
  // the farther are less precise).
  EXPECT_GT(samples.precision(), 0.85);
  EXPECT_GT(samples.recall(), 0.55);
  EXPECT_LT(samples.median_error_px(), 0.3);
  EXPECT_GT(corners.precision(), 0.65);
  EXPECT_GT(corners.recall(), 0.25);
  EXPECT_LT(corners.median_error_px(), 0.65);
}

// Beyond 20 m an image row covers a metre of road or more, and a line across the view (a curve's
// edge line ahead, a crossing road's) falls apart in the bird's-eye view into pieces a row long
// side by side, each with its end bare of paint straight beyond it: dashes' ends to the test of
// the same columns only. Frames of summer_noon as curves lie 20-40 m ahead, and others along
// straight roads: judged with the gap bare also 1 m to either side of the end and with the same
// columns only, 150 and 152 corners were found, 20 and 208 false (frames rendered with one
// sample per pixel, where few far dash ends show: 9 and 11 of 224 beyond 20 m). At most 40
// false are allowed, and nine tenths of the true ones must stay.
TEST(ImageDetectorTest, FarDashEndsAreBareOfPaintToTheirSides) {
  std::vector<double> times = {62.4, 64.0, 105.6, 106.4, 107.2};
  for (double t = 2.0; t < 60.0; t += 8.0) times.push_back(t);
  LaneDetectorOptions same_columns;
  same_columns.side_gap_m = 0.0;
  const std::array<GroupStats, 2> corners =
      JudgeBothWays(times, PerceptionGroup::kLaneCorners,
                    DetectWith<LaneDetector>(LaneDetectorOptions{}, InverseResponse()),
                    DetectWith<LaneDetector>(same_columns, InverseResponse()));
  EXPECT_LE(corners[0].false_positives, 40);
  EXPECT_GE(corners[0].true_positives, 0.9 * corners[1].true_positives);
}

// The camera's response compresses bright light, so that paint's blurred edges lie outside the
// paint's outline in grey values. The corner stage finds edges in linear light through the
// camera's photometric calibration; sRGB's gamma alone leaves the filmic shoulder's part.
TEST(ImageDetectorTest, DashCornersAreFoundInLinearLight) {
  std::vector<double> times;
  for (double t = 2.0; t < 60.0; t += 4.0) times.push_back(t);
  // One pass over the frames, each judged with the camera's response and with sRGB's gamma.
  const std::vector<PerceptionEvaluator> evaluators =
      JudgeEachOnDrive("scenarios/town_loop.yaml", "loc_summer", times,
                       {DetectWith<LaneDetector>(LaneDetectorOptions{}, InverseResponse()),
                        DetectWith<LaneDetector>(LaneDetectorOptions{}, std::vector<double>{})});
  const auto corner_median = [&](int k) {
    return evaluators[k]
        .overall()[static_cast<int>(PerceptionGroup::kLaneCorners)]
        .median_error_px();
  };
  const double calibrated = corner_median(0), srgb = corner_median(1);
  std::printf("corner median: %.3f px calibrated, %.3f px with sRGB's gamma\n", calibrated, srgb);
  EXPECT_LT(calibrated, srgb - 0.05);  // measured 0.61 and 0.73 px
}

// An arrow's stem is a stripe of paint as narrow as a lane's and shorter than a dash, which the
// map would hold as a dashed line in the middle of a lane. The lane detector refuses short
// stripes wider than paint that are not of a dash's length, and the image detector drops the
// lanes on the ground signs it finds.
TEST(ImageDetectorTest, AnArrowsStemIsNotALane) {
  std::vector<double> times;
  for (double t = 1.0; t < 90.0; t += 1.0) times.push_back(t);
  std::unique_ptr<LaneDetector> without_rules;
  std::unique_ptr<ImageDetector> image;
  int on_arrows[2] = {0, 0}, elsewhere[2] = {0, 0};  // lane samples without and with the rules
  ForEachFrame("scenarios/town_loop.yaml", "loc_summer", times,
               [&](const Scenario& scenario, const RenderedFrame& frame) {
                 if (!image) {
                   const CameraCalibration calibration{scenario.rig.T_body_cam, 10.0,
                                                       scenario.rig.camera, InverseResponse()};
                   LaneDetectorOptions any_width;
                   any_width.max_dash_width_m = any_width.max_double_line_width_m;
                   without_rules =
                       std::make_unique<LaneDetector>(calibration.camera, calibration.T_body_cam,
                                                      any_width, calibration.inverse_response);
                   image = std::make_unique<ImageDetector>(calibration);
                 }
                 FrameDetections alone;
                 without_rules->Detect(frame.image, &alone);
                 const FrameDetections all = image->Detect(0, frame.image).value();
                 const auto count = [&](const FrameDetections& d, int k) {
                   for (const LaneDetection& lane : d.lanes) {
                     for (const Eigen::Vector2d& p : lane.samples) {
                       const bool on_arrow = std::any_of(
                           frame.labels.objects.begin(), frame.labels.objects.end(),
                           [&](const ObjectLabel& o) {
                             const bool arrow = o.semantic_class == SemanticClass::kArrowStraight ||
                                                o.semantic_class == SemanticClass::kArrowLeft ||
                                                o.semantic_class == SemanticClass::kArrowRight;
                             return arrow && p.x() >= o.box[0] && p.x() <= o.box[2] &&
                                    p.y() >= o.box[1] && p.y() <= o.box[3];
                           });
                       ++(on_arrow ? on_arrows : elsewhere)[k];
                     }
                   }
                 };
                 count(alone, 0);
                 count(all, 1);
               });
  std::printf("lane samples on arrows %d -> %d, elsewhere %d -> %d\n", on_arrows[0], on_arrows[1],
              elsewhere[0], elsewhere[1]);
  // Measured: on arrows 206 -> 57, elsewhere 18486 -> 18153 (some of those false too).
  EXPECT_LT(on_arrows[1], 0.35 * on_arrows[0]);
  EXPECT_GT(elsewhere[1], 0.95 * elsewhere[0]);
}

// The lane samples of the lane detector with `options` on `times` of a seasons drive, printed.
GroupStats JudgeLanes(const std::string& drive,
                      const std::vector<double>& times,
                      const LaneDetectorOptions& options) {
  const PerceptionEvaluator evaluator =
      JudgeOnDrive("scenarios/seasons.yaml", drive, times, DetectWith<LaneDetector>(options));
  const GroupStats g = evaluator.overall()[static_cast<int>(PerceptionGroup::kLaneSamples)];
  std::printf("lane samples: %ld true, %ld false, recall %.3f\n",
              static_cast<long>(g.true_positives), static_cast<long>(g.false_positives),
              g.recall());
  return g;
}

// At dusk the town's facades beside the road are as grey and as dark as asphalt, and their
// window frames are bright thin stripes on them: on the ground grid a vertical edge lies along a
// ray from the camera's foot, which paint aside of the car's lane does not. Without that rule
// the window frames of these frames gave most of the false lane samples.
TEST(ImageDetectorTest, WindowFramesAtDuskAreNotLanes) {
  const std::vector<double> times = {32.0, 32.5, 33.0, 44.0, 44.5, 45.0, 46.5};
  LaneDetectorOptions without_rule;
  without_rule.ray_angle_rad = 0.0;
  const GroupStats with = JudgeLanes("autumn_dusk", times, {}),
                   without = JudgeLanes("autumn_dusk", times, without_rule);
  // Measured: false samples 508 -> 114, true ones 1377 -> 1241.
  EXPECT_LT(with.false_positives, 0.25 * without.false_positives);
  EXPECT_GT(with.true_positives, 0.85 * without.true_positives);  // most paint stays
}

// In the rain's haze the double centre line's yellow fades to the asphalt's saturation: it is
// not known as yellow, and two lines wide it is too wide for one line of white paint. Where the
// view resolves its two lines it is known as a double line by them.
TEST(ImageDetectorTest, ADoubleCentreLineInTheRainIsKnownByItsTwoLines) {
  const std::vector<double> times = {40.0, 42.0, 44.0, 46.0, 48.0, 50.0};
  LaneDetectorOptions without_rule;
  without_rule.min_two_line_rows = 1.0;  // every row two runs: never
  const GroupStats with = JudgeLanes("rain_day", times, {}),
                   without = JudgeLanes("rain_day", times, without_rule);
  // Measured: recall 0.254 -> 0.477, precision 0.836 -> 0.861.
  EXPECT_GT(with.recall(), without.recall() + 0.1);
  EXPECT_GT(with.precision(), without.precision() - 0.02);
}

// south_three_lanes is mapped in its outer lane beside dense background: walls' feet, planters
// and shadows on the verge right of the edge line pass as paint, and so does the road under the
// vehicle ahead, bright between its wheels' shadows. Nothing is a lane beyond the right edge
// line or under the car's middle (frames where each showed, rendered once, judged both ways).
TEST(ImageDetectorTest, NoLaneLiesBeyondTheEdgeLineOrUnderTheVehicleAhead) {
  std::vector<double> times;
  for (const double start : {10.0, 40.0, 84.0, 127.0, 143.0})
    for (double t = start; t < start + 6.0; t += 1.0) times.push_back(t);
  LaneDetectorOptions without_rules;
  without_rules.edge_line_min_length_m = 1e3;
  without_rules.own_lane_middle_m = 0.0;
  const std::vector<PerceptionEvaluator> evaluators =
      JudgeEachOnDrive("scenarios/south_three_lanes.yaml", "map_south", times,
                       {DetectWith<LaneDetector>(), DetectWith<LaneDetector>(without_rules)});
  std::array<GroupStats, 2> lanes;
  for (size_t i = 0; i < 2; ++i) {
    lanes[i] = evaluators[i].overall()[static_cast<int>(PerceptionGroup::kLaneSamples)];
    std::printf("lane samples %s: %ld true, %ld false\n", i == 0 ? "with the rules" : "without",
                static_cast<long>(lanes[i].true_positives),
                static_cast<long>(lanes[i].false_positives));
  }
  // Measured: false samples 866 -> 481 (the rest lie along true lines, beyond their sample
  // gate), true ones 5100 -> 5100.
  EXPECT_LT(lanes[0].false_positives, 0.65 * lanes[1].false_positives);
  EXPECT_GE(lanes[0].true_positives, 0.99 * lanes[1].true_positives);
}

TEST(ImageDetectorTest, PolesSignsAndGroundSignsOnASummerDrive) {
  std::vector<double> times;
  for (double t = 1.0; t < 80.0; t += 1.3) times.push_back(t);
  const PerceptionEvaluator evaluator = JudgeOnSummerDrive(
      times, [ground_signs = DetectWith<GroundSignDetector>(), poles = DetectWith<PoleDetector>()](
                 const Scenario& scenario, const cv::Mat& image, FrameDetections* out) {
        ground_signs(scenario, image, out);
        poles(scenario, image, out);
      });
  for (const PerceptionGroup g :
       {PerceptionGroup::kPoles, PerceptionGroup::kSigns, PerceptionGroup::kGround}) {
    const GroupStats& s = evaluator.overall()[static_cast<int>(g)];
    std::printf("%s: %ld true, %ld false, %ld missed; precision %.3f recall %.3f median %.3f px\n",
                PerceptionGroupName(g), static_cast<long>(s.true_positives),
                static_cast<long>(s.false_positives), static_cast<long>(s.false_negatives),
                s.precision(), s.recall(), s.median_error_px());
  }
  const GroupStats& pole = evaluator.overall()[static_cast<int>(PerceptionGroup::kPoles)];
  const GroupStats& sign = evaluator.overall()[static_cast<int>(PerceptionGroup::kSigns)];
  const GroupStats& ground = evaluator.overall()[static_cast<int>(PerceptionGroup::kGround)];
  // Floors a little under the detector's measured level on this drive, so that a regression
  // shows; the 95 % precision and 90 % recall are not reached (most labelled poles
  // stand 30 to 80 m away, one or two pixels wide). Keypoint errors: a few pixels at most for
  // what is found (the paper's medians are 1-2 px); poles' and signs' within 1.2 px, a sign's
  // outline placed beyond its face's blob by the blurred rim and a lamp's head at its centre
  // (measured: signs 0.99 px, 1.71 without the rim; poles 0.95 px, 1.19 with heads at their
  // far end).
  EXPECT_GT(pole.precision(), 0.55);
  EXPECT_GT(pole.recall(), 0.2);
  EXPECT_LT(pole.median_error_px(), 1.2);
  EXPECT_GT(sign.precision(), 0.7);
  EXPECT_GT(sign.recall(), 0.1);
  EXPECT_LT(sign.median_error_px(), 1.2);
  EXPECT_GT(ground.precision(), 0.65);
  EXPECT_GT(ground.recall(), 0.3);
  EXPECT_LT(ground.median_error_px(), 3.0);
}

// Far off, the next road's dashes at an angle to the drive blur over a row or so either way, as
// wide as a diamond; without the smear allowed for they pass as diamonds and arrows (summer_noon
// at 20-48 s, rendered once and judged both ways: measured 7 false detections against 13 with
// none, the same 2 found; asserted: at least 3 fewer, none lost).
TEST(ImageDetectorTest, AFarDashAtAnAngleIsNotAShape) {
  std::vector<double> times;
  for (double t = 20.0; t < 48.0; t += 0.4) times.push_back(t);
  GroundSignDetectorOptions no_smear;
  no_smear.shape_smear_rows = 0.0;
  const std::array<GroupStats, 2> ground =
      JudgeBothWays(times, PerceptionGroup::kGround, DetectWith<GroundSignDetector>(),
                    DetectWith<GroundSignDetector>(no_smear));
  EXPECT_EQ(ground[0].true_positives, ground[1].true_positives);
  EXPECT_LE(ground[0].false_positives + 3, ground[1].false_positives);
}

// Beyond 10 m an image row covers 0.2 m of road or more, and stop lines and the stripes of
// crosswalks seen across come out a row or so deeper than the standard's 0.4 and 0.45 m:
// without the smear allowed for they are no bars of either. Frames of summer_noon as stop
// lines and crosswalks 10-25 m ahead pass, rendered once and judged both ways: measured 21 of
// the 59 ground signs beyond 10 m found and 6 false detections, against 12 and 2 without; the
// price is some partial rows and stop lines with an end too short. Asserted: at least 6 more
// found beyond 10 m, at most 5 more false.
TEST(ImageDetectorTest, FarStopLinesAndCrosswalksAreFoundThroughTheirSmear) {
  const std::vector<double> times = {7.2,  7.6,  8.0,  8.4,  16.0, 16.8, 17.2, 17.6,
                                     18.4, 79.2, 79.6, 80.0, 80.4, 82.0, 86.0, 87.2};
  GroundSignDetectorOptions no_smear;
  no_smear.bar_smear_rows = 0.0;
  const std::array<GroupStats, 2> ground =
      JudgeBothWays(times, PerceptionGroup::kGround, DetectWith<GroundSignDetector>(),
                    DetectWith<GroundSignDetector>(no_smear));
  EXPECT_GE(FoundBeyond10m(ground[0]), FoundBeyond10m(ground[1]) + 6);
  EXPECT_LE(ground[0].false_positives, ground[1].false_positives + 5);
}

// One group of the pole detector on `times` of a drive, printed.
GroupStats JudgePoleDetector(const std::string& scenario_file,
                             const std::string& drive,
                             const std::vector<double>& times,
                             PerceptionGroup group,
                             const PoleDetectorOptions& options = {}) {
  const PerceptionEvaluator evaluator =
      JudgeOnDrive(scenario_file, drive, times, DetectWith<PoleDetector>(options));
  const GroupStats g = evaluator.overall()[static_cast<int>(group)];
  std::printf("%s: %ld true, %ld false, %ld missed; within 20 m %ld of %ld\n",
              PerceptionGroupName(group), static_cast<long>(g.true_positives),
              static_cast<long>(g.false_positives), static_cast<long>(g.false_negatives),
              static_cast<long>(g.found_by_distance[0] + g.found_by_distance[1]),
              static_cast<long>(g.asked_by_distance[0] + g.asked_by_distance[1]));
  return g;
}

GroupStats JudgeSigns(const std::string& drive,
                      const std::vector<double>& times,
                      const PoleDetectorOptions& options = {}) {
  return JudgePoleDetector("scenarios/seasons.yaml", drive, times, PerceptionGroup::kSigns,
                           options);
}

// Signs for the oncoming traffic show us their backs: grey panels, 20-40 m away on poles a
// pixel or two wide, which only a thin line's test finds (faces are found by their colour).
// Frames as six backs pass: without the backs' rule the detector found 5 signs (faces), with
// it 12, none false in both. Six more are required, and one false sign allowed.
TEST(ImageDetectorTest, TheGreyBacksOfFarSignsAreSigns) {
  const std::vector<double> times = {4.4,   4.8,   21.6,  51.2,  93.2,  100.8,
                                     101.2, 101.6, 102.0, 102.4, 139.2, 164.8};
  PoleDetectorOptions without_rule;
  without_rule.max_back_saturation = -1.0;  // no panel is that grey
  const GroupStats with = JudgeSigns("summer_noon", times),
                   without = JudgeSigns("summer_noon", times, without_rule);
  EXPECT_GE(with.true_positives, without.true_positives + 6);
  EXPECT_LE(with.false_positives, 1);
}

// At dusk in autumn the town's tree crowns are yellow, round blobs on trunks, above the
// horizon as sign faces are; a warning triangle is narrow at its top, a crown is not. On these
// frames the detector without that test reported 5 crowns as signs beside 3 true signs; with
// it none, and the same 3 signs (frames rendered with one sample per pixel; supersampled, one
// of them, the triangle within 20 m, is found on these frames). One false sign is allowed for
// a crown seen oddly lit; the triangle within 20 m must stay (the rule is not to cost the
// triangles themselves).
TEST(ImageDetectorTest, YellowTreeCrownsAtDuskAreNotSigns) {
  std::vector<double> times;
  for (double t = 13.0; t < 50.0; t += 1.5) times.push_back(t);
  const GroupStats sign = JudgeSigns("autumn_dusk", times);
  EXPECT_LE(sign.false_positives, 1);
  EXPECT_GE(sign.found_by_distance[0] + sign.found_by_distance[1], 1);
}

// In the rain's haze a sign's pole is grey before grey sky down to the horizon and shows only
// in saturation before the grass below it, with a few rows between where it shows in neither:
// its base is where the saturation edge ends, not the grey one (the face would read two to
// three times too far away and too wide). Frames as seven signs of four kinds pass within 20 m:
// without following the pole past that gap the detector found none of them (0 true, 0 false),
// with it 3 true and none false. Two are required (one may be lost to an unrelated change of
// the edges), and one false sign allowed.
TEST(ImageDetectorTest, SignPolesInTheRainAreFollowedDownToTheirBase) {
  const std::vector<double> times = {22.0, 22.5, 23.0, 31.0, 31.5, 32.0, 44.0, 44.5, 45.0,
                                     55.5, 56.0, 67.5, 68.0, 76.5, 77.0, 94.0, 94.5, 95.0};
  const GroupStats sign = JudgeSigns("rain_day", times);
  EXPECT_GE(sign.true_positives, 2);
  EXPECT_LE(sign.false_positives, 1);
}

// A sign's face: a thin grey pole below it shows only lower down where its background differs
// (before a bright sky it does not), and a blue face's white arrow may cut the face in two.
// Frames as eight summer signs of four kinds pass 10-30 m away (20 labels, others farther or
// facing away among them): with the pole required right under the face and the face in one
// piece, the detector found 2 (1 of the 8 within 20 m); with the pole found under the face's
// centre lower down and the halves of a blue face joined, 9 (7 of 8), none false in both. Six
// are required, and one false sign allowed.
TEST(ImageDetectorTest, SignFacesAreFoundWhereTheirPoleShowsOnlyLowerDown) {
  const std::vector<double> times = {30.2, 30.6, 31.0, 43.4, 54.2,  54.6,  55.0,  66.6,
                                     67.0, 67.4, 93.4, 93.8, 132.2, 132.6, 133.0, 141.8};
  const GroupStats sign = JudgeSigns("summer_noon", times);
  EXPECT_GE(sign.true_positives, 6);
  EXPECT_LE(sign.false_positives, 1);
}

// A lamp passed close by shows its pole from the ground up, its top, arm and head above the
// image, and before changing backgrounds (grass, a facade, a tree, the sky) in pieces: it is
// reported by its base, the pieces of one column and width joined, and its edges followed down
// past a change of background to the base. Four frames of each of eight lamps passing within
// 20 m (36 labels there): the detector found 2 of them without these rules, 10 with the cut
// top and the joined pieces, 16 with the base followed down too (7 false poles in all three).
// 13 are required; 8 false poles allowed.
TEST(ImageDetectorTest, LampsPassedCloseByAreReportedByTheirBase) {
  std::vector<double> times;
  for (const double pass : {18.1, 24.5, 30.3, 38.3, 46.3, 51.3, 57.2, 64.8}) {
    for (int k = 0; k < 4; ++k) times.push_back(pass + 0.4 * k);
  }
  const GroupStats poles =
      JudgePoleDetector("scenarios/town_loop.yaml", "map_summer", times, PerceptionGroup::kPoles);
  EXPECT_GE(poles.found_by_distance[0] + poles.found_by_distance[1], 13);
  EXPECT_LE(poles.false_positives, 8);
}

// A round pole beside the view's axis shows wider than its width over its depth, by 1 / cos of
// its bearing: lamps passed a few metres aside read 0.26-0.30 m wide, too wide for the lamp a
// pole with its top above the image must be (0.15-0.24 m). Ten summer_noon frames as lamps
// pass 4-10 m away and aside: without the bearing's correction the detector found 1 of the 8
// labels within 10 m (8 poles in all), with it 8 of 8 (17), none false in both. Six within
// 10 m are required (a lamp may be lost to an unrelated change of the edges), and one false
// pole allowed.
TEST(ImageDetectorTest, LampsPassedAsideAreAsWideAsLampPosts) {
  const GroupStats poles = JudgePoleDetector(
      "scenarios/seasons.yaml", "summer_noon",
      {4.8, 20.4, 47.6, 72.8, 79.2, 108.0, 114.0, 121.2, 168.8, 174.8}, PerceptionGroup::kPoles);
  EXPECT_GE(poles.found_by_distance[0], 6);
  EXPECT_LE(poles.false_positives, 1);
}

// The level view is black beyond the image. A lamp whose top stands at the image's top edge
// has its head above the image, where that black reads as the darkest head of all: the lamp
// came out with a head beside it and a box as wide as its arm, matching nothing. Four such
// frames of summer_noon: 4 false poles and none found before the black was kept out of the
// search; after, 1 false and 1 found. One false pole is allowed.
TEST(ImageDetectorTest, NoLampHeadIsFoundBeyondTheImage) {
  const GroupStats poles = JudgePoleDetector("scenarios/seasons.yaml", "summer_noon",
                                             {4.0, 68.8, 107.2, 131.2}, PerceptionGroup::kPoles);
  EXPECT_LE(poles.false_positives, 1);
}

TEST(PointFeaturesTest, GfttBriskAndKltFollowTheTrueMotion) {
  // Consecutive frames of a drive: corners of the first, their true positions in the second
  // from the ray-cast depth and the known poses; then KLT tracks and BRISK matches against it.
  const Scenario scenario = LoadScenario(testing::SourcePath("scenarios/town_loop.yaml")).value();
  const World world = GenerateWorld(scenario.world);
  const DriveOptions& drive = *scenario.FindDrive("loc_summer");
  const Trajectory trajectory = DriveTrajectory(scenario, world, drive).value();
  const double t0 = 30.0, t1 = 30.1;  // one frame apart at 10 Hz
  FrameMaker maker(scenario, world);
  maker.StartDrive(drive, trajectory, {t0, t1});
  const PinholeRadtanCamera& camera = scenario.rig.camera;
  const SE3 T_world_cam0 = trajectory.Pose(t0) * scenario.rig.T_body_cam;
  const SE3 T_cam1_world = Inverse(trajectory.Pose(t1) * scenario.rig.T_body_cam);
  const RenderedFrame frame0 = maker.Make(t0, kDriveEpochNs, 0);
  const PointFeatures features = DetectPointFeatures(frame0.image);
  // About 500 per keyframe (Sec. II-C), of which BRISK drops those within 32 px of the border
  // (a fifth on this frame: 398 described).
  ASSERT_GT(features.keypoints.size(), 350u);
  EXPECT_EQ(features.descriptors.rows, static_cast<int>(features.keypoints.size()));
  EXPECT_EQ(features.descriptors.cols, 64);  // BRISK: 512 bits
  // True positions in frame 1 of the corners on static surfaces (frame 0's traffic is placed).
  std::vector<std::optional<Eigen::Vector2d>> truth;
  const auto cast = [&](const Eigen::Vector2d& pixel) {
    const Eigen::Vector3d ray = T_world_cam0.linear() * camera.Unproject(pixel).normalized();
    const auto hit = maker.ray_scene().Intersect(T_world_cam0.translation(), ray, 200.0);
    return std::make_pair(hit, ray);
  };
  for (const cv::KeyPoint& k : features.keypoints) {
    const Eigen::Vector2d pixel(k.pt.x, k.pt.y);
    const auto [hit, ray] = cast(pixel);
    // Corners on silhouettes have no single true motion (foreground and background part): keep
    // those whose neighbourhood lies on the same static surface at nearly the same depth.
    bool surface = hit && hit->instance_id < kFirstTrafficInstanceId;
    for (const Eigen::Vector2d& d : {Eigen::Vector2d(2, 0), Eigen::Vector2d(-2, 0),
                                     Eigen::Vector2d(0, 2), Eigen::Vector2d(0, -2)}) {
      if (!surface) break;
      const auto near = cast(pixel + d).first;
      surface = near && near->instance_id == hit->instance_id &&
                std::abs(near->distance_m - hit->distance_m) < 0.03 * hit->distance_m;
    }
    if (!surface) {
      truth.push_back(std::nullopt);
      continue;
    }
    truth.push_back(
        camera.Project(T_cam1_world * (T_world_cam0.translation() + hit->distance_m * ray)));
  }
  const RenderedFrame frame1 = maker.Make(t1, kDriveEpochNs + 100000000, 1);

  // KLT (Sec. II-D tracks pole keypoints and GFTT this way).
  cv::Mat gray0, gray1;
  cv::cvtColor(frame0.image, gray0, cv::COLOR_BGR2GRAY);
  cv::cvtColor(frame1.image, gray1, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point2f> points0, points1;
  for (const cv::KeyPoint& k : features.keypoints) points0.push_back(k.pt);
  std::vector<uint8_t> status;
  std::vector<float> error;
  cv::calcOpticalFlowPyrLK(gray0, gray1, points0, points1, status, error, cv::Size(21, 21), 3);
  std::vector<double> klt_errors;
  int with_truth = 0;
  for (size_t i = 0; i < points0.size(); ++i) {
    if (!truth[i] || !camera.InImage(*truth[i])) continue;
    ++with_truth;
    if (status[i])
      klt_errors.push_back((Eigen::Vector2d(points1[i].x, points1[i].y) - *truth[i]).norm());
  }
  ASSERT_GT(with_truth, 80);
  std::sort(klt_errors.begin(), klt_errors.end());
  const double klt_median = klt_errors[klt_errors.size() / 2];
  const double within_1px =
      std::count_if(klt_errors.begin(), klt_errors.end(), [](double e) { return e < 1.0; }) /
      static_cast<double>(with_truth);

  // BRISK matching between the frames, checked against the same truth.
  const PointFeatures features1 = DetectPointFeatures(frame1.image);
  std::vector<cv::DMatch> matches;
  cv::BFMatcher(cv::NORM_HAMMING, true).match(features.descriptors, features1.descriptors, matches);
  int checked = 0, correct = 0;
  for (const cv::DMatch& m : matches) {
    if (!truth[m.queryIdx]) continue;
    const cv::Point2f p = features1.keypoints[m.trainIdx].pt;
    ++checked;
    correct += (Eigen::Vector2d(p.x, p.y) - *truth[m.queryIdx]).norm() < 2.0;
  }
  std::printf(
      "GFTT %zu, KLT median %.3f px, %.1f %% within 1 px; BRISK %d matches, %.1f %% correct\n",
      features.keypoints.size(), klt_median, 100.0 * within_1px, checked,
      100.0 * correct / std::max(1, checked));
  // KLT on static surfaces: half a pixel median is what Sec. II-D's tracking needs (its gate is
  // 5 px). The tail is corners on the asphalt's fine procedural grain, which aliases as the
  // vehicle moves 1.1 m per frame. BRISK between consecutive frames: a random match lands
  // within 2 px of the truth with probability ~0, so a quarter right shows the descriptors
  // work (measured: 53 % of 70 described over 20 px; 41 % of 64 over GFTT's 3 px); that they
  // are not better is the fragility of conventional points that the paper's semantic map
  // avoids.
  EXPECT_LT(klt_median, 0.5);
  EXPECT_GT(within_1px, 0.5);
  EXPECT_GT(checked, 40);
  EXPECT_GT(static_cast<double>(correct) / checked, 0.25);
}

// The learned detector's heads hold what the labels say: a frame's training targets, decoded as
// if the network had output them exactly, are the labels again. What the heads cannot hold shows
// here, not as a network that fails to learn it.
TEST(LearnedHeadsTest, DecodedTargetsAreTheLabels) {
  std::vector<double> times;
  for (double t = 3.0; t < 60.0; t += 4.0) times.push_back(t);
  PerceptionEvaluator evaluator;
  ForEachFrame("scenarios/town_loop.yaml", "loc_turns", times,
               [&](const Scenario&, const RenderedFrame& frame) {
                 const int w = frame.image.cols, h = frame.image.rows;
                 const learned::HeadMaps maps = learned::EncodeTargets(
                     frame.labels, learned::PaddedSize(w), learned::PaddedSize(h));
                 evaluator.Add(frame.labels, learned::DecodeHeads(maps, w, h));
               });
  for (int g = 0; g < kPerceptionGroups; ++g) {
    const GroupStats& s = evaluator.overall()[g];
    std::printf("%s: precision %.3f recall %.3f median %.3f px (%ld labels)\n",
                PerceptionGroupName(static_cast<PerceptionGroup>(g)), s.precision(), s.recall(),
                s.median_error_px(), static_cast<long>(s.true_positives + s.false_negatives));
  }
  // Objects: exact (measured 100 %). Lanes and corners: the ceiling of a quarter-resolution
  // layout (measured 81 % and 74 % recall on these frames, so the 90 % is out of reach
  // for them): a contour is found where it crosses rows of cells, and a far dash, or a near one
  // seen across, crosses one row or none between its ends; the same end's corners of two far
  // dashes fall a cell apart, where one peak hides the other. What is found is found exactly
  // (precision 100 %, errors 0).
  for (int g = 0; g < kPerceptionGroups; ++g) {
    const GroupStats& s = evaluator.overall()[g];
    const auto group = static_cast<PerceptionGroup>(g);
    SCOPED_TRACE(PerceptionGroupName(group));
    const bool lanes =
        group == PerceptionGroup::kLaneSamples || group == PerceptionGroup::kLaneCorners;
    EXPECT_GT(s.true_positives + s.false_negatives, 10);
    EXPECT_GT(s.precision(), 0.98);
    EXPECT_GT(s.recall(), lanes ? 0.7 : 0.98);
    EXPECT_LT(s.median_error_px(), 0.1);
  }
}

// A network's centre peak of a tall pole or a wide crosswalk lands a little off the box's centre:
// every cell near the centre regresses the whole box, so that an object whose peak moved a cell
// (here: every object's) is still found with its box. With the box regressed at the centre cell
// alone, none would be (a box of the default 4 px).
TEST(LearnedHeadsTest, APeakACellOffTheCentreStillFindsTheBox) {
  std::vector<double> times;
  for (double t = 3.0; t < 60.0; t += 8.0) times.push_back(t);
  PerceptionEvaluator evaluator;
  ForEachFrame("scenarios/town_loop.yaml", "loc_turns", times,
               [&](const Scenario&, const RenderedFrame& frame) {
                 const int w = frame.image.cols, h = frame.image.rows;
                 learned::HeadMaps maps = learned::EncodeTargets(
                     frame.labels, learned::PaddedSize(w), learned::PaddedSize(h));
                 for (int c = learned::kObjectHeat; c < learned::kKeypointHeat; ++c)
                   for (int y = maps.height - 1; y >= 0; --y)
                     for (int x = 0; x < maps.width; ++x)
                       maps.Heat(c, y, x) = y > 0 ? maps.Heat(c, y - 1, x) : 0.0f;
                 evaluator.Add(frame.labels, learned::DecodeHeads(maps, w, h));
               });
  for (PerceptionGroup group :
       {PerceptionGroup::kPoles, PerceptionGroup::kSigns, PerceptionGroup::kGround}) {
    const GroupStats& s = evaluator.overall()[static_cast<int>(group)];
    SCOPED_TRACE(PerceptionGroupName(group));
    EXPECT_GT(s.true_positives + s.false_negatives, 5);
    // Not all: an object whose centre is on the last row of cells leaves the maps, and where two
    // objects' centres are a cell apart the nearer one's regressions win.
    EXPECT_GT(s.recall(), 0.9);
    EXPECT_GT(s.precision(), 0.9);
  }
}

}  // namespace
}  // namespace semroad::sim
