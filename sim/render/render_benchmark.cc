// Rendering plus labelling on town_loop's loc_summer drive (traffic 0.5, shadows on), whole
// frames and by stage; and the lane detector, and detection plus tracking, on those frames. Arg:
// the camera's resolution scale in percent (50: 640x400, 100: 1280x800). Pin to two cores to
// measure what CI has:
//   taskset -c 0,1 build/bin/semroad_sim_benchmark --benchmark_filter=Render

#include <benchmark/benchmark.h>

#include <memory>

#include "core/mapping/mapping_pipeline.h"
#include "core/perception/ground_sign_detector.h"
#include "core/perception/image_detector.h"
#include "core/perception/lane_detector.h"
#include "core/perception/pole_detector.h"
#include "core/tracking/frame_tracker.h"
#include "sensors/rig.h"
#include "sim/scenario/frame_maker.h"
#include "sim/scenario/simulate_job.h"
#include "sim/scenario/world_job.h"

namespace semroad::sim {
namespace {

// The drive and a frame maker for one resolution, built once per benchmark run.
struct Setup {
  explicit Setup(int percent)
      : scenario(
            LoadScenario(std::string(SEMROAD_SOURCE_DIR) + "/scenarios/town_loop.yaml").value()) {
    scenario.rig.camera = sensors::Ar0144Camera().Scaled(percent / 100.0);
    world = GenerateWorld(scenario.world);
    const DriveOptions& drive = *scenario.FindDrive("loc_summer");
    trajectory = std::make_unique<Trajectory>(DriveTrajectory(scenario, world, drive).value());
    for (double t = 0.0; t < trajectory->duration_s(); t += 0.1) times.push_back(t);
    maker = std::make_unique<FrameMaker>(scenario, world);
    maker->StartDrive(drive, *trajectory, times);
    maker->Make(times[10], 0, 0);  // compiles the shaders
  }
  double Time(size_t k) const { return times[(100 + k) % times.size()]; }
  SE3 Camera(size_t k) const { return trajectory->Pose(Time(k)) * scenario.rig.T_body_cam; }

  Scenario scenario;
  World world;
  std::unique_ptr<Trajectory> trajectory;
  std::vector<double> times;
  std::unique_ptr<FrameMaker> maker;
};

void Finish(benchmark::State& state, const Setup& s, size_t frames) {
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.SetLabel(std::to_string(s.scenario.rig.camera.width) + "x" +
                 std::to_string(s.scenario.rig.camera.height));
}

void BM_RenderAndLabel(benchmark::State& state) {
  Setup s(static_cast<int>(state.range(0)));
  size_t k = 0;
  for (auto _ : state) {
    RenderedFrame frame = s.maker->Make(s.Time(k), kDriveEpochNs, k);
    benchmark::DoNotOptimize(frame.image.data);
    ++k;
  }
  Finish(state, s, k);
}

// Stages: rasterizing the pinhole radiance, the lens and sensor, the Embree instance image.
void BM_RenderStageScene(benchmark::State& state) {
  Setup s(static_cast<int>(state.range(0)));
  size_t k = 0;
  for (auto _ : state) {
    const cv::Mat radiance = s.maker->renderer().RenderPinhole(s.Camera(k), s.maker->appearance(),
                                                               s.maker->TrafficAt(s.Time(k)));
    benchmark::DoNotOptimize(radiance.data);
    ++k;
  }
  Finish(state, s, k);
}

void BM_RenderStageSensor(benchmark::State& state) {
  Setup s(static_cast<int>(state.range(0)));
  const cv::Mat radiance =
      s.maker->renderer().RenderPinhole(s.Camera(0), s.maker->appearance(), {});
  size_t k = 0;
  for (auto _ : state) {
    cv::Mat image = s.maker->renderer().sensor().Expose(radiance, k);
    benchmark::DoNotOptimize(image.data);
    ++k;
  }
  Finish(state, s, k);
}

void BM_RenderStageInstances(benchmark::State& state) {
  Setup s(static_cast<int>(state.range(0)));
  size_t k = 0;
  for (auto _ : state) {
    cv::Mat ids = s.maker->ray_scene().InstanceImage(s.scenario.rig.camera, s.Camera(k), 80.0,
                                                     s.scenario.labels.threads);
    benchmark::DoNotOptimize(ids.data);
    ++k;
  }
  Finish(state, s, k);
}

// One detector stage on rendered frames, one thread (what each part of perception costs per
// frame).
template <typename StageDetector>
void BM_DetectorStage(benchmark::State& state) {
  Setup s(static_cast<int>(state.range(0)));
  std::vector<cv::Mat> frames;
  for (size_t k = 0; k < 8; ++k)
    frames.push_back(s.maker->Make(s.Time(20 * k), kDriveEpochNs, k).image);
  const StageDetector detector(s.scenario.rig.camera, s.scenario.rig.T_body_cam);
  cv::setNumThreads(1);
  size_t k = 0;
  for (auto _ : state) {
    FrameDetections out;
    detector.Detect(frames[k % frames.size()], &out);
    benchmark::DoNotOptimize(out.lanes.data());
    benchmark::DoNotOptimize(out.objects.data());
    ++k;
  }
  cv::setNumThreads(-1);
  Finish(state, s, k);
}
#define SEMROAD_STAGE_BENCHMARK(name, stage)  \
  BENCHMARK_TEMPLATE(BM_DetectorStage, stage) \
      ->Name(name)                            \
      ->Arg(50)                               \
      ->Arg(100)                              \
      ->Unit(benchmark::kMillisecond)         \
      ->UseRealTime()                         \
      ->MinTime(2.0)
SEMROAD_STAGE_BENCHMARK("BM_LaneDetector", LaneDetector);
SEMROAD_STAGE_BENCHMARK("BM_GroundSignDetector", GroundSignDetector);
SEMROAD_STAGE_BENCHMARK("BM_PoleDetector", PoleDetector);

// Detection and tracking of consecutive frames on one thread: what the front end of Sec.
// II-C/D costs per frame (the paper: 42 ms on a GPU). The camera motion comes from the true
// trajectory; its own cost (an IMU preintegration) is negligible beside these. Two trackers:
// the mapping pipeline's (GFTT corners inside pole objects only, the classical points its map
// keeps) and one following about 500 GFTT corners over the whole frame, as a VIO front end
// would (TrackerOptions' defaults).
void BM_DetectAndTrack(benchmark::State& state, const TrackerOptions& options) {
  Setup s(static_cast<int>(state.range(0)));
  constexpr size_t kFrames = 30;
  std::vector<cv::Mat> frames;
  for (size_t k = 0; k < kFrames; ++k)
    frames.push_back(s.maker->Make(s.Time(k), kDriveEpochNs, k).image);
  ImageDetector detector(
      CameraCalibration{s.scenario.rig.T_body_cam, 10.0, s.scenario.rig.camera, InverseResponse()});
  const GroundPlane ground = GroundPlaneFromExtrinsics(s.scenario.rig.T_body_cam);
  auto tracker = std::make_unique<FrameTracker>(s.scenario.rig.camera, ground, options);
  cv::setNumThreads(1);
  size_t k = 0;
  for (auto _ : state) {
    const size_t i = k % kFrames;
    if (i == 0 && k > 0) {
      state.PauseTiming();  // the drive starts over: a new tracker
      tracker = std::make_unique<FrameTracker>(s.scenario.rig.camera, ground, options);
      state.ResumeTiming();
    }
    const SE3 T_cam_prevcam = i == 0 ? SE3::Identity() : Inverse(s.Camera(i)) * s.Camera(i - 1);
    FrameDetections detections = detector.Detect(0, frames[i]).value();
    const TrackedFrame tracked = tracker->Track(frames[i], std::move(detections), T_cam_prevcam);
    benchmark::DoNotOptimize(tracked.points.data());
    ++k;
  }
  cv::setNumThreads(-1);
  Finish(state, s, k);
}
#define SEMROAD_DETECT_AND_TRACK_BENCHMARK(name, options) \
  BENCHMARK_CAPTURE(BM_DetectAndTrack, name, options)     \
      ->Arg(50)                                           \
      ->Unit(benchmark::kMillisecond)                     \
      ->UseRealTime()                                     \
      ->MinTime(3.0)
SEMROAD_DETECT_AND_TRACK_BENCHMARK(mapping, MappingOptions().tracker);
SEMROAD_DETECT_AND_TRACK_BENCHMARK(gftt500, TrackerOptions());

#define SEMROAD_RENDER_BENCHMARK(name) \
  BENCHMARK(name)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0)
SEMROAD_RENDER_BENCHMARK(BM_RenderAndLabel);
SEMROAD_RENDER_BENCHMARK(BM_RenderStageScene);
SEMROAD_RENDER_BENCHMARK(BM_RenderStageSensor);
SEMROAD_RENDER_BENCHMARK(BM_RenderStageInstances);

}  // namespace
}  // namespace semroad::sim
