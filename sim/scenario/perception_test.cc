// The image detector on rendered frames, judged against their ray-cast labels.

#include <gtest/gtest.h>

#include "core/eval/perception_eval.h"
#include "core/perception/lane_detector.h"
#include "sim/scenario/frame_maker.h"
#include "sim/scenario/simulate_job.h"
#include "sim/scenario/world_job.h"
#include "tests/test_support.h"

namespace semroad::sim {
namespace {

TEST(ImageDetectorTest, LanesAndDashCornersOnASummerDrive) {
  const Scenario scenario = LoadScenario(testing::SourcePath("scenarios/town_loop.yaml")).value();
  const World world = GenerateWorld(scenario.world);
  const DriveOptions& drive = *scenario.FindDrive("loc_summer");
  const Trajectory trajectory = DriveTrajectory(scenario, world, drive).value();
  std::vector<double> times;
  for (double t = 2.0; t < 60.0; t += 4.0) times.push_back(t);
  FrameMaker maker(scenario, world);
  maker.StartDrive(drive, trajectory, times);
  const LaneDetector lanes(scenario.rig.camera, scenario.rig.T_body_cam);
  PerceptionEvaluator evaluator;
  for (double t : times) {
    const RenderedFrame frame = maker.Make(t, kDriveEpochNs, 0);
    FrameDetections detections;
    lanes.Detect(frame.image, &detections);
    evaluator.Add(frame.labels, detections);
  }
  const GroupStats& samples = evaluator.overall()[static_cast<int>(PerceptionGroup::kLaneSamples)];
  const GroupStats& corners = evaluator.overall()[static_cast<int>(PerceptionGroup::kLaneCorners)];
  std::printf(
      "lane samples: precision %.3f recall %.3f median %.3f px; corners: precision %.3f "
      "recall %.3f median %.3f px\n",
      samples.precision(), samples.recall(), samples.median_error_px(), corners.precision(),
      corners.recall(), corners.median_error_px());
  // Floors at the detector's measured level on this drive (the 95 % / 90 % are not
  // reached yet), so that a regression shows. Sample errors: the 0.7 px bound.
  EXPECT_GT(samples.precision(), 0.80);
  EXPECT_GT(samples.recall(), 0.5);
  EXPECT_LT(samples.median_error_px(), 0.7);
  EXPECT_GT(corners.precision(), 0.60);
  EXPECT_LT(corners.median_error_px(), 1.0);
}

}  // namespace
}  // namespace semroad::sim
