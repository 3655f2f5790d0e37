// The localizer's stages on town_loop's loc_summer frames (oracle detections) and the oracle map
// of map_summer, one thread: the map query of tight tracking (projection and association), a
// local search from a pose metres off (one frame, and ten pooled), one frame of the whole localizer
// in tight tracking (the window's update with its association). Pin to one core:
//   taskset -c 0 build/bin/semroad_sim_benchmark --benchmark_filter=Localiz

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <memory>

#include "core/common/check.h"
#include "core/estimation/gnss_track.h"
#include "core/localization/localizer.h"
#include "sensors/dataset_writer.h"
#include "sim/oracle/oracle_detector.h"
#include "sim/oracle/oracle_map.h"
#include "sim/scenario/frame_maker.h"
#include "sim/scenario/simulate_job.h"
#include "sim/scenario/world_job.h"
#include "sim/trajectory/trajectory.h"

namespace semroad::sim {
namespace {

struct Setup {
  Setup()
      : scenario(
            LoadScenario(std::string(SEMROAD_SOURCE_DIR) + "/scenarios/town_loop.yaml").value()) {
    world = GenerateWorld(scenario.world);
    const DriveOptions& mapping = *scenario.FindDrive("map_summer");
    const DriveOptions& drive = *scenario.FindDrive("loc_summer");
    const Trajectory map_trajectory = DriveTrajectory(scenario, world, mapping).value();
    map_content = SimulateDrive(scenario, world, mapping, map_trajectory);
    trajectory = std::make_unique<Trajectory>(DriveTrajectory(scenario, world, drive).value());
    content = SimulateDrive(scenario, world, drive, *trajectory);
    // The datasets as the core reads them: their streams, without frames on disk.
    dataset = AsDataset(content);
    map = MakeOracleMap(world, AsDataset(map_content)).map;
    const OracleDetector oracle("", OracleOptions{});
    FrameMaker maker(scenario, world);
    for (size_t k = 0; k < kFrames; ++k) times_s.push_back(6.0 + 0.1 * k);
    maker.StartDrive(drive, *trajectory, times_s);
    for (size_t k = 0; k < kFrames; ++k) {
      const int64_t t = kDriveEpochNs + static_cast<int64_t>(std::llround(times_s[k] * 1e9));
      times_ns.push_back(t);
      detections.push_back(oracle.FromLabels(maker.Make(times_s[k], t, k).labels));
    }
  }
  // The dataset as the core reads it (written and read back; no frames rendered to disk).
  static Dataset AsDataset(const sensors::DatasetContent& c) {
    const std::string dir = "/tmp/semroad_localization_benchmark_" + std::to_string(getpid());
    SEMROAD_CHECK(sensors::WriteDataset(c, dir).ok());
    Dataset d = ReadDataset(dir).value();
    std::filesystem::remove_all(dir);
    return d;
  }
  SE3 Camera(size_t k) const { return trajectory->Pose(times_s[k]) * scenario.rig.T_body_cam; }

  static constexpr size_t kFrames = 40;
  Scenario scenario;
  World world;
  sensors::DatasetContent map_content, content;
  std::unique_ptr<Trajectory> trajectory;
  Dataset dataset;
  SemanticMap map;
  std::vector<double> times_s;
  std::vector<int64_t> times_ns;
  std::vector<FrameDetections> detections;
};

const Setup& TheSetup() {
  static const Setup* setup = new Setup;
  return *setup;
}

void BM_LocalizationTrackingQuery(benchmark::State& state) {
  const Setup& s = TheSetup();
  const MapMatcher matcher(s.map, s.dataset.camera_calibration.camera, MatcherOptions{});
  size_t k = 0, associations = 0;
  for (auto _ : state) {
    const MapMatches m =
        matcher.Track(s.detections[k % Setup::kFrames], s.Camera(k % Setup::kFrames), TrackGates{});
    associations += m.Count();
    ++k;
  }
  state.counters["associations"] = static_cast<double>(associations) / k;
}

void BM_LocalizationLocalSearch(benchmark::State& state) {
  const Setup& s = TheSetup();
  const MapMatcher matcher(s.map, s.dataset.camera_calibration.camera, MatcherOptions{});
  // The prior a consumer fix gives, alike for every frame of the window: 2 m off to the side and
  // 1.5 m ahead, 2 deg off in heading about the newest camera.
  const auto prior_error = [&](const SE3& T_world_newest) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.035, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d c = T_world_newest.translation();
    return MakeSE3(Eigen::Quaterniond(R),
                   c + T_world_newest.linear() * Eigen::Vector3d(2.0, 0.0, 1.5) - R * c);
  };
  // The frames pooled: the newest and those before it, as the window holds them.
  const size_t frames = static_cast<size_t>(state.range(0));
  size_t k = 0, found = 0;
  for (auto _ : state) {
    const size_t now = frames - 1 + k % (Setup::kFrames - frames + 1);
    const SE3 error = prior_error(s.Camera(now));
    std::vector<SearchView> views;
    for (size_t j = now + 1 - frames; j <= now; ++j)
      views.push_back({&s.detections[j], error * s.Camera(j)});
    const std::vector<int> observers = matcher.ObserversNear(views.back().T_map_cam.translation());
    const LocalSearchResult r = matcher.LocalSearch(views, observers);
    found += r.found;
    ++k;
  }
  state.counters["found"] = static_cast<double>(found) / k;
}

// One frame of tight tracking: prediction, association, the window's update and marginalization.
void BM_LocalizationFrame(benchmark::State& state) {
  const Setup& s = TheSetup();
  const GnssTrack gnss(s.dataset);
  size_t frames = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Localizer localizer(s.map, s.dataset);
    size_t imu = 0, fix = 0;
    const auto feed = [&](int64_t t) {
      for (; imu < s.dataset.imu.size() && s.dataset.imu[imu].t_ns <= t; ++imu)
        localizer.AddImu(s.dataset.imu[imu]);
      for (; fix < gnss.fixes().size() && gnss.fixes()[fix].t_ns <= t; ++fix)
        localizer.AddFix(gnss.fixes()[fix]);
    };
    // Locked and the window full before timing.
    size_t k = 0;
    for (; k < 20; ++k) {
      feed(s.times_ns[k]);
      benchmark::DoNotOptimize(localizer.ProcessFrame(s.times_ns[k], s.detections[k]));
    }
    state.ResumeTiming();
    for (; k < Setup::kFrames; ++k) {
      feed(s.times_ns[k]);
      benchmark::DoNotOptimize(localizer.ProcessFrame(s.times_ns[k], s.detections[k]));
      ++frames;
    }
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["ms_per_frame"] = benchmark::Counter(
      static_cast<double>(frames), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_LocalizationTrackingQuery)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LocalizationLocalSearch)
    ->ArgName("frames")
    ->Arg(1)
    ->Arg(10)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LocalizationFrame)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace semroad::sim
