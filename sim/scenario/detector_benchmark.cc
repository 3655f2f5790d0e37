// The learned detector on rendered frames of town_loop's loc_summer drive (640x400), one
// thread, with the shipped model (models/detector.pt): the network alone, the decoding of its
// heads, both (Detect), and detection plus tracking; the image detector beside it. Pin to one
// core:
//   taskset -c 0 build/bin/semroad_sim_benchmark --benchmark_filter=Detect

#include <benchmark/benchmark.h>

#include "core/common/check.h"
#include "core/perception/image_detector.h"
#include "core/perception/learned/learned_detector.h"
#include "core/tracking/frame_tracker.h"
#include "sim/render/camera_sensor.h"
#include "sim/scenario/frame_maker.h"
#include "sim/scenario/simulate_job.h"
#include "sim/scenario/world_job.h"

namespace semroad::sim {
namespace {

// Frames 2 s apart, and the ten consecutive frames (10 Hz) of one second for tracking.
struct Frames {
  Frames()
      : scenario(
            LoadScenario(std::string(SEMROAD_SOURCE_DIR) + "/scenarios/town_loop.yaml").value()) {
    const World world = GenerateWorld(scenario.world);
    const DriveOptions& drive = *scenario.FindDrive("loc_summer");
    const Trajectory trajectory = DriveTrajectory(scenario, world, drive).value();
    std::vector<double> times;
    for (double t = 10.0; t < 11.0; t += 0.1) times.push_back(t);
    FrameMaker maker(scenario, world);
    maker.StartDrive(drive, trajectory, times);
    for (double t : times) images.push_back(maker.Make(t, kDriveEpochNs, 0).image);
  }
  Scenario scenario;
  std::vector<cv::Mat> images;
};

const Frames& TheFrames() {
  static const Frames frames;
  return frames;
}

// Run once before timing: libtorch's first frame of a size builds its convolutions' kernels
// (hundreds of milliseconds), which a run of thirty frames would average in.
std::unique_ptr<learned::LearnedDetector> Learned() {
  auto d = learned::LearnedDetector::Create(learned::DefaultModelPath());
  SEMROAD_CHECK(d.ok()) << d.error().message;
  (void)d.value()->Heads(TheFrames().images.front());
  return std::move(d.value());
}

void BM_DetectLearnedNetwork(benchmark::State& state) {
  const Frames& f = TheFrames();
  auto detector = Learned();
  size_t i = 0;
  for (auto _ : state) {
    const learned::HeadMaps heads = detector->Heads(f.images[i++ % f.images.size()]);
    benchmark::DoNotOptimize(heads.heat.data());
  }
}
BENCHMARK(BM_DetectLearnedNetwork)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void BM_DetectLearnedDecode(benchmark::State& state) {
  const Frames& f = TheFrames();
  const learned::HeadMaps heads = Learned()->Heads(f.images.front());
  for (auto _ : state)
    benchmark::DoNotOptimize(learned::DecodeHeads(heads, f.images[0].cols, f.images[0].rows));
}
BENCHMARK(BM_DetectLearnedDecode)->Unit(benchmark::kMillisecond);

void BM_DetectLearned(benchmark::State& state) {
  const Frames& f = TheFrames();
  auto detector = Learned();
  size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(detector->Detect(0, f.images[i++ % f.images.size()]));
}
BENCHMARK(BM_DetectLearned)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// Detection and tracking frame after frame (the camera's motion between frames unknown to the
// tracker: identity), as mapping and localization run them.
void BM_DetectLearnedAndTrack(benchmark::State& state) {
  const Frames& f = TheFrames();
  auto detector = Learned();
  FrameTracker tracker(f.scenario.rig.camera, GroundPlaneFromExtrinsics(f.scenario.rig.T_body_cam));
  size_t i = 0;
  for (auto _ : state) {
    const cv::Mat& image = f.images[i++ % f.images.size()];
    benchmark::DoNotOptimize(
        tracker.Track(image, detector->Detect(0, image).value(), SE3::Identity()));
  }
}
BENCHMARK(BM_DetectLearnedAndTrack)->Unit(benchmark::kMillisecond);

void BM_DetectImage(benchmark::State& state) {
  const Frames& f = TheFrames();
  const CameraCalibration calibration{f.scenario.rig.T_body_cam, 10.0, f.scenario.rig.camera,
                                      InverseResponse()};
  ImageDetector detector(calibration);
  size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(detector.Detect(0, f.images[i++ % f.images.size()]));
}
BENCHMARK(BM_DetectImage)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace semroad::sim
