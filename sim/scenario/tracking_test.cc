// The tracking front end (core/tracking) on simulated drives, against their ground truth.

#include <gtest/gtest.h>

#include <algorithm>

#include "core/eval/tracking_eval.h"
#include "core/io/dataset.h"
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

}  // namespace
}  // namespace semroad::sim
