// Rendering plus labelling, frames per second, on town_loop's loc_summer drive (traffic 0.5,
// shadows on). Args: the camera's resolution scale in percent (50: 640x400, 100: 1280x800).
// Pin to two cores to measure what CI has: taskset -c 0,1 build/bin/semroad_sim_benchmark
//   --benchmark_filter=Render

#include <benchmark/benchmark.h>

#include "sim/scenario/frame_maker.h"
#include "sim/scenario/simulate_job.h"
#include "sim/scenario/world_job.h"
#include "sensors/rig.h"

namespace semroad::sim {
namespace {

void BM_RenderAndLabel(benchmark::State& state) {
  Scenario scenario = LoadScenario(std::string(SEMROAD_SOURCE_DIR) + "/scenarios/town_loop.yaml").value();
  scenario.rig.camera = sensors::Ar0144Camera().Scaled(state.range(0) / 100.0);
  const World world = GenerateWorld(scenario.world);
  const DriveOptions& drive = *scenario.FindDrive("loc_summer");
  const Trajectory trajectory = DriveTrajectory(scenario, world, drive).value();
  std::vector<double> times;
  for (double t = 0.0; t < trajectory.duration_s(); t += 0.1) times.push_back(t);
  FrameMaker maker(scenario, world);
  maker.StartDrive(drive, trajectory, times);
  maker.Make(times[10], 0, 0);  // compiles the shaders
  size_t k = 0;
  for (auto _ : state) {
    const double t = times[(100 + k) % times.size()];
    RenderedFrame frame = maker.Make(t, kDriveEpochNs + static_cast<int64_t>(t * 1e9), k);
    benchmark::DoNotOptimize(frame.image.data);
    ++k;
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(k), benchmark::Counter::kIsRate);
  state.SetLabel(std::to_string(scenario.rig.camera.width) + "x" + std::to_string(scenario.rig.camera.height));
}
BENCHMARK(BM_RenderAndLabel)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5.0);

}  // namespace
}  // namespace semroad::sim
