// The tracking front end (core/tracking) on simulated drives, against their ground truth.

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "core/eval/tracking_eval.h"
#include "core/io/dataset.h"
#include "core/mapping/ground_initialization.h"
#include "core/tracking/frame_motion.h"
#include "core/tracking/frame_tracker.h"
#include "sensors/dataset_writer.h"
#include "sim/oracle/oracle_detector.h"
#include "sim/scenario/frame_maker.h"
#include "sim/scenario/simulate_job.h"
#include "sim/scenario/world_job.h"
#include "tests/simulated_dataset.h"
#include "tests/test_support.h"

namespace semroad::sim {
namespace {

using testing::SimulatedDataset;
SimulatedDataset SimulateStreams(const std::string& drive) {
  return testing::SimulateStreams("scenarios/town_loop.yaml", drive);
}

struct MotionErrors {
  std::vector<double> rotation_deg, translation_m;
  double Max(const std::vector<double>& v) const { return *std::max_element(v.begin(), v.end()); }
};

MotionErrors FrameMotionErrors(const SimulatedDataset& s) {
  const FrameMotion motion(s.dataset);
  MotionErrors e;
  const auto& poses = s.content.camera_poses;
  for (size_t i = 0; i + 1 < poses.size(); ++i) {
    const auto T = motion.CameraMotion(poses[i].first, poses[i + 1].first);
    if (!T.ok()) continue;  // the first and last seconds lack a GNSS window
    const SE3 truth = Inverse(poses[i + 1].second) * poses[i].second;
    e.rotation_deg.push_back(RotationAngle(T.value().linear(), truth.linear()) * 180.0 / M_PI);
    e.translation_m.push_back((T.value().translation() - truth.translation()).norm());
  }
  return e;
}

TEST(FrameMotionTest, ImuAndGnssGiveTheCameraMotionBetweenFrames) {
  // map_summer carries RTK at 10 Hz, loc_turns a consumer receiver at 1 Hz.
  struct Case {
    std::string drive;
    double max_translation_m, median_translation_m;
  };
  // A ground pixel 10 m ahead moves by about 6 px per metre of translation error (23 px at
  // 5 m), against the 5 px gate of Sec. II-D. With RTK the parabola through the fixes is good
  // to a few cm/s except for a second after a change of acceleration (measured max 5.8 cm per
  // frame). The consumer receiver's 1 Hz fixes need a 5 s window (measured median 2.1 cm,
  // max 15.9 cm, which a reprojected pixel at 5 m feels as 3.7 px).
  for (const Case& c : {Case{"map_summer", 0.07, 0.01}, Case{"loc_turns", 0.2, 0.03}}) {
    const std::string& drive = c.drive;
    const SimulatedDataset s = SimulateStreams(drive);
    MotionErrors e = FrameMotionErrors(s);
    ASSERT_GT(e.rotation_deg.size(), 0.9 * s.content.camera_poses.size()) << drive;
    // Over one 0.1 s frame interval, the uncorrected gyro bias (0.5 deg/s, 1 sigma, at turn-on)
    // turns by 0.05 deg, under a pixel at 640x400 (8 px/deg); measured max 0.13 deg.
    constexpr double kMaxRotationDeg = 0.15;
    EXPECT_LT(e.Max(e.rotation_deg), kMaxRotationDeg) << drive;
    EXPECT_LT(e.Max(e.translation_m), c.max_translation_m) << drive;
    std::sort(e.translation_m.begin(), e.translation_m.end());
    EXPECT_LT(e.translation_m[e.translation_m.size() / 2], c.median_translation_m) << drive;
    printf("%s: max rotation %.4f deg, translation median %.4f max %.4f m\n", drive.c_str(),
           e.Max(e.rotation_deg), e.translation_m[e.translation_m.size() / 2],
           e.translation_m.back());
  }
}

TEST(FrameTrackerTest, OracleDetectionsKeepTheirIdentityOnARenderedDrive) {
  // Six seconds of map_summer at 10 Hz (14 s to 20 s: lamps, a sign pole, ground signs, solid
  // and dashed lines), rendered; detections from the oracle with the paper's Table I noise, so
  // association is judged on realistic pixels.
  const Scenario scenario = LoadScenario(testing::SourcePath("scenarios/town_loop.yaml")).value();
  const World world = GenerateWorld(scenario.world);
  const DriveOptions& drive = *scenario.FindDrive("map_summer");
  const SimulatedDataset s = SimulateStreams("map_summer");
  constexpr size_t kFirst = 140, kFrames = 60;
  std::vector<double> times;
  for (size_t k = kFirst; k < kFirst + kFrames; ++k)
    times.push_back(SecondsFromNs(s.dataset.frames[k].t_ns - kDriveEpochNs));
  const Trajectory trajectory = DriveTrajectory(scenario, world, drive).value();
  FrameMaker maker(scenario, world);
  maker.StartDrive(drive, trajectory, times);  // keeps a reference to the trajectory
  const OracleDetector oracle("", OracleOptions{});
  const FrameMotion motion(s.dataset);
  FrameTracker tracker(s.dataset.camera_calibration.camera,
                       GroundPlaneFromExtrinsics(s.dataset.camera_calibration.T_body_cam));
  TrackingEvaluator evaluator;
  size_t min_points = 1000;
  for (size_t k = 0; k < kFrames; ++k) {
    const int64_t t_ns = s.dataset.frames[kFirst + k].t_ns;
    const RenderedFrame frame = maker.Make(times[k], t_ns, kFirst + k);
    const SE3 T = k == 0 ? SE3::Identity()
                         : motion.CameraMotion(s.dataset.frames[kFirst + k - 1].t_ns, t_ns).value();
    const TrackedFrame tracked = tracker.Track(frame.image, oracle.FromLabels(frame.labels), T);
    evaluator.Add(frame.labels, tracked.detections, 1.0);
    if (k > 0) min_points = std::min(min_points, tracked.points.size());
  }
  // The issue asks for 99 % association precision (measured here: 100 % for objects and
  // corners, 99.1 % for lanes). Every group must have been followed at all.
  constexpr double kMinPrecision = 0.99;
  for (int g = 0; g < kPerceptionGroups; ++g) {
    const TrackingStats& stats = evaluator.table()[g];
    const char* name = PerceptionGroupName(static_cast<PerceptionGroup>(g));
    printf("%s: %lld links, precision %.4f, %lld id switches\n", name,
           static_cast<long long>(stats.links), stats.association_precision(),
           static_cast<long long>(stats.id_switches));
    EXPECT_GT(stats.links, 20) << name;
    EXPECT_GE(stats.association_precision(), kMinPrecision) << name;
  }
  // GFTT corners are topped up to the tracker's floor every frame.
  EXPECT_GE(min_points, static_cast<size_t>(TrackerOptions{}.min_points));
}

TEST(RoadCornersTest, FollowTheAsphaltIntoTheNextKeyframeAndGiveTheRoadPlane) {
  // Two rendered frames of map_summer a keyframe apart (10 Hz, about 1.1 m), the first's lanes
  // from the oracle (for the hull), the motion between them from the IMU and GNSS as the
  // mapping has it. Each match is judged against where the first frame's ray meets the scene,
  // seen from the second's true pose.
  const Scenario scenario = LoadScenario(testing::SourcePath("scenarios/town_loop.yaml")).value();
  const World world = GenerateWorld(scenario.world);
  const DriveOptions& drive = *scenario.FindDrive("map_summer");
  const SimulatedDataset s = SimulateStreams("map_summer");
  constexpr size_t kA = 300, kB = 301;
  const std::vector<double> times = {SecondsFromNs(s.dataset.frames[kA].t_ns - kDriveEpochNs),
                                     SecondsFromNs(s.dataset.frames[kB].t_ns - kDriveEpochNs)};
  const Trajectory trajectory = DriveTrajectory(scenario, world, drive).value();
  FrameMaker maker(scenario, world);
  maker.StartDrive(drive, trajectory, times);
  const RenderedFrame a = maker.Make(times[0], s.dataset.frames[kA].t_ns, kA);
  const RenderedFrame b = maker.Make(times[1], s.dataset.frames[kB].t_ns, kB);
  cv::Mat gray_a, gray_b;
  cv::cvtColor(a.image, gray_a, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b.image, gray_b, cv::COLOR_BGR2GRAY);
  const FrameMotion motion(s.dataset);
  const SE3 T_b_a =
      motion.CameraMotion(s.dataset.frames[kA].t_ns, s.dataset.frames[kB].t_ns).value();
  const CameraCalibration& calibration = s.dataset.camera_calibration;
  const OracleDetector oracle("", OracleOptions{});
  const RoadMatches matches = MatchRoadCorners(gray_a, oracle.FromLabels(a.labels), gray_b, T_b_a,
                                               calibration.camera, calibration.T_body_cam, {});

  const SE3 T_world_a = s.content.camera_poses[kA].second;
  const SE3 T_b_world = Inverse(s.content.camera_poses[kB].second);
  std::vector<double> errors_px;
  for (size_t i = 0; i < matches.pixels_a.size(); ++i) {
    const Eigen::Vector3d ray =
        T_world_a.linear() * calibration.camera.Unproject(matches.pixels_a[i]).normalized();
    const auto hit = maker.ray_scene().Intersect(T_world_a.translation(), ray, 100.0);
    ASSERT_TRUE(hit);
    const auto truth =
        calibration.camera.Project(T_b_world * (T_world_a.translation() + hit->distance_m * ray));
    ASSERT_TRUE(truth);
    errors_px.push_back((matches.pixels_b[i] - *truth).norm());
  }
  std::sort(errors_px.begin(), errors_px.end());
  ASSERT_GE(errors_px.size(), 20u);
  const double median = errors_px[errors_px.size() / 2];
  printf("%zu road corners matched, median error %.3f px, 90th percentile %.3f px\n",
         errors_px.size(), median, errors_px[errors_px.size() * 9 / 10]);
  // Lucas-Kanade on the warped image finds the corner to a fraction of a pixel (measured: 26
  // matches, median 0.25 px); unwarped it is about 2 px off after one frame
  // (MappingOptions::tracker's note).
  EXPECT_LT(median, 0.4);

  // The plane they give, the keyframes at their true poses: the road here is level.
  std::vector<KeyframeState> keyframes(2);
  for (int k = 0; k < 2; ++k) {
    const SE3& T = s.content.camera_poses[k == 0 ? kA : kB].second;
    keyframes[k].q_world_cam = Eigen::Quaterniond(T.linear());
    keyframes[k].p_world_cam = T.translation();
  }
  GroundInitOptions options;
  options.from_road_corners = true;
  const InitialGroundPlanes planes = InitializeGroundPlanes(
      keyframes, calibration.camera, calibration.T_body_cam, {}, {matches, {}}, options);
  ASSERT_EQ(planes.sources[0], GroundPlaneSource::kRoadCorners);
  const Eigen::Vector3d n_world = keyframes[0].q_world_cam * planes.planes[0].head<3>();
  const double tilt_deg = std::acos(std::min(1.0, n_world.z())) * 180.0 / M_PI;
  printf("road plane from them: %.3f deg from level\n", tilt_deg);
  // Two views a metre apart and a few dozen corners at a quarter pixel fix the tilt to about a
  // degree (measured: 0.75 deg); the ground signs, where seen, do better, and the adjustment
  // refines both.
  EXPECT_LT(tilt_deg, 1.5);
}

}  // namespace
}  // namespace semroad::sim
