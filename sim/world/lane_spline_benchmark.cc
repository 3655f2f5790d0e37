// Benchmark of the lane spline fit (Sec. II-E): consensus initialization and refinement of a
// 1 km lane from 5000 points, for several control point spacings lambda1; the counters give
// the fit's RMS against the exact curve. `build/bin/semroad_sim_benchmark
// --benchmark_filter=Spline`.

#include <benchmark/benchmark.h>

#include "core/geometry/random.h"
#include "core/mapping/spline_initialization.h"
#include "sim/world/road_geometry.h"

namespace semroad::sim {
namespace {

// A 1 km lane edge with the curves of the simulated towns: 45 m and 80 m corners, clothoids.
RoadSurface OneKilometreLane() {
  RoadSurface s;
  s.plan =
      ReferenceLine(Eigen::Vector2d::Zero(), 0.0,
                    {PlanPrimitive::Straight(150), PlanPrimitive::Clothoid(30, 0, 1 / 45.0),
                     PlanPrimitive::Arc(40, 1 / 45.0), PlanPrimitive::Clothoid(30, 1 / 45.0, 0),
                     PlanPrimitive::Straight(250), PlanPrimitive::Clothoid(50, 0, -1 / 80.0),
                     PlanPrimitive::Arc(100, -1 / 80.0), PlanPrimitive::Clothoid(50, -1 / 80.0, 0),
                     PlanPrimitive::Straight(300)});
  s.grade = SmoothStepProfile(0.0, {{200, 60, 0.04}, {500, 120, -0.08}, {800, 60, 0.04}});
  return s;
}

void BM_SplineFit1km(benchmark::State& state) {
  const double lambda = static_cast<double>(state.range(0));
  const RoadSurface lane = OneKilometreLane();
  Random random(1);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 5000; ++i) {
    // Lane samples with 1 cm of noise, as from a careful back-projection.
    points.push_back(
        lane.Point(random.Uniform(0, lane.plan.length_m()), -3.5) +
        Eigen::Vector3d(random.Gaussian(0.01), random.Gaussian(0.01), random.Gaussian(0.01)));
  }
  SplineFitOptions options;
  options.lambda1_m = lambda;
  SplineFitSummary summary;
  std::optional<CatmullRomSpline> spline;
  for (auto _ : state) {
    spline = FitSpline(points, options, &summary);
    benchmark::DoNotOptimize(spline);
  }
  double sum2 = 0;
  int n = 0;
  for (double s = 5.0; s < lane.plan.length_m() - 5.0; s += 0.5) {
    const double d = spline->ClosestPoint(lane.Point(s, -3.5)).distance_m;
    sum2 += d * d;
    ++n;
  }
  state.counters["rms_cm"] = 100.0 * std::sqrt(sum2 / n);
  state.counters["control_points"] = summary.control_points;
  state.counters["sequences"] = summary.sequences;
  state.counters["iterations"] = summary.refine_iterations;
}
BENCHMARK(BM_SplineFit1km)->Arg(5)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace semroad::sim
