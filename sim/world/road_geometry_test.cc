#include "sim/world/road_geometry.h"

#include <gtest/gtest.h>

#include <cmath>

namespace semroad::sim {
namespace {

// Brute-force plan position: midpoint rule with 1e5 steps per primitive (error ~1e-9 m here).
Eigen::Vector2d BruteForcePosition(const ReferenceLine& line, double s_target) {
  Eigen::Vector2d p = line.Evaluate(0).position_m;
  constexpr int kSteps = 100000;
  const double ds = s_target / kSteps;
  for (int i = 0; i < kSteps; ++i) {
    const double h = line.Evaluate((i + 0.5) * ds).heading_rad;
    p += ds * Eigen::Vector2d(std::cos(h), std::sin(h));
  }
  return p;
}

ReferenceLine TestLine() {
  // Straight, clothoid into a 40 m arc, arc, clothoid out, straight, reverse clothoid.
  return ReferenceLine(
      Eigen::Vector2d(10, -5), 0.3,
      {PlanPrimitive::Straight(25.0), PlanPrimitive::Clothoid(30.0, 0.0, 1 / 40.0),
       PlanPrimitive::Arc(35.0, 1 / 40.0), PlanPrimitive::Clothoid(30.0, 1 / 40.0, 0.0),
       PlanPrimitive::Straight(12.0), PlanPrimitive::Clothoid(25.0, 0.0, -1 / 60.0)});
}

TEST(ReferenceLine, PositionsMatchBruteForceIntegration) {
  const ReferenceLine line = TestLine();
  for (double s : {7.0, 31.5, 55.0, 80.0, 112.0, 140.0, line.length_m()}) {
    // 1e-6 m: far below any use (paint is 0.1 m wide), well above quadrature round-off.
    EXPECT_LT((line.Evaluate(s).position_m - BruteForcePosition(line, s)).norm(), 1e-6)
        << "s=" << s;
  }
}

TEST(ReferenceLine, ClothoidCurvatureIsLinearAndContinuous) {
  const ReferenceLine line = TestLine();
  // A clothoid from 0: kappa(u) = u / A^2 with A^2 = L / kappa_end.
  const double a2 = 30.0 * 40.0;
  EXPECT_NEAR(line.Evaluate(25.0 + 12.0).curvature_per_m, 12.0 / a2, 1e-12);
  for (size_t i = 1; i < line.primitives().size(); ++i) {
    const double s = line.PrimitiveStart(static_cast<int>(i));
    constexpr double kEps = 1e-7;
    const PlanPose before = line.Evaluate(s - kEps), after = line.Evaluate(s + kEps);
    EXPECT_NEAR(before.curvature_per_m, after.curvature_per_m, 1e-8) << "joint " << i;
    EXPECT_NEAR(before.heading_rad, after.heading_rad, 1e-8) << "joint " << i;
    EXPECT_LT((before.position_m - after.position_m).norm(), 1e-6) << "joint " << i;
  }
}

TEST(ReferenceLine, HeadingIsDerivativeOfPosition) {
  const ReferenceLine line = TestLine();
  for (double s = 1.0; s < line.length_m() - 1.0; s += 3.7) {
    constexpr double kStep = 1e-4;
    const Eigen::Vector2d d =
        (line.Evaluate(s + kStep).position_m - line.Evaluate(s - kStep).position_m) / (2 * kStep);
    EXPECT_LT((d - line.Evaluate(s).Tangent()).norm(), 1e-7) << "s=" << s;
  }
}

TEST(SmoothStepProfile, DerivativesAndIntegralAreConsistent) {
  const SmoothStepProfile p(0.01, {{10.0, 40.0, 0.05}, {70.0, 80.0, -0.1}, {200.0, 40.0, 0.05}});
  for (double s = -5.0; s < 260.0; s += 1.3) {
    constexpr double kStep = 1e-4;
    EXPECT_NEAR((p.Value(s + kStep) - p.Value(s - kStep)) / (2 * kStep), p.Derivative(s), 1e-8);
    EXPECT_NEAR((p.Derivative(s + kStep) - p.Derivative(s - kStep)) / (2 * kStep),
                p.SecondDerivative(s), 1e-7);
    EXPECT_NEAR((p.Integral(s + kStep) - p.Integral(s - kStep)) / (2 * kStep), p.Value(s), 1e-9);
  }
  EXPECT_NEAR(p.Value(300.0), 0.01, 1e-15);
  EXPECT_NEAR(p.MaxAbsValue(), 0.06, 1e-12);
}

TEST(RoadSurface, NormalIsOrthogonalToTheSurface) {
  RoadSurface surface;
  surface.plan = TestLine();
  surface.grade = SmoothStepProfile(0.0, {{20.0, 50.0, 0.05}});
  surface.crossfall = SmoothStepProfile(0.0, {{30.0, 30.0, -0.04}});
  for (double s = 5.0; s < 150.0; s += 11.0) {
    for (double l : {-5.0, 0.0, 3.5}) {
      const Eigen::Vector3d n = surface.Normal(s, l);
      constexpr double kStep = 1e-5;
      const Eigen::Vector3d ds = surface.Point(s + kStep, l) - surface.Point(s - kStep, l);
      const Eigen::Vector3d dl = surface.Point(s, l + kStep) - surface.Point(s, l - kStep);
      EXPECT_NEAR(n.dot(ds.normalized()), 0.0, 1e-6);
      EXPECT_NEAR(n.dot(dl.normalized()), 0.0, 1e-6);
      EXPECT_GT(n.z(), 0.9);
      EXPECT_LT((ds / (2 * kStep) - surface.TangentS(s, l)).norm(), 1e-6);
    }
  }
}

}  // namespace
}  // namespace semroad::sim
