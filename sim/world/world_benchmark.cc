// Benchmarks of the world generator: `build/bin/semroad_sim_benchmark`.

#include <benchmark/benchmark.h>

#include "sim/world/gltf_export.h"
#include "sim/world/world.h"

namespace semroad::sim {
namespace {

// A world with about 10 km of roads: a 2.2 x 1.6 km loop and two cross streets.
WorldOptions TenKilometres() {
  WorldOptions o;
  o.loop_width_m = 2200;
  o.loop_height_m = 1600;
  o.corner_radius_m = 120;
  o.corner_clothoid_m = 60;
  o.corner_jitter_m = 60;
  o.cross_streets = 2;
  o.cross_street_overhang_m = 150;
  o.hills = 6;
  o.max_grade = 0.05;
  return o;
}

void BM_GenerateWorld10km(benchmark::State& state) {
  const WorldOptions options = TenKilometres();
  double km = 0.0;
  size_t entities = 0;
  for (auto _ : state) {
    const World world = GenerateWorld(options);
    km = world.TotalRoadLength() / 1000.0;
    entities = world.entities.size() + world.lanes.size();
    benchmark::DoNotOptimize(world.entities.data());
  }
  state.counters["road_km"] = km;
  state.counters["entities"] = static_cast<double>(entities);
}
BENCHMARK(BM_GenerateWorld10km)->Unit(benchmark::kMillisecond);

void BM_WorldToGlb10km(benchmark::State& state) {
  const World world = GenerateWorld(TenKilometres());
  size_t bytes = 0;
  for (auto _ : state) {
    const std::string glb = WorldToGlb(world);
    bytes = glb.size();
    benchmark::DoNotOptimize(glb.data());
  }
  state.counters["glb_MB"] = bytes / 1e6;
}
BENCHMARK(BM_WorldToGlb10km)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace semroad::sim
