#include "core/geometry/catmull_rom.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry/random.h"

namespace semroad {
namespace {

CatmullRomSpline RandomCurve(Random& random, int points, double spacing_m, double wiggle_m) {
  std::vector<Eigen::Vector3d> control;
  Eigen::Vector3d p(0, 0, 0);
  double heading = 0.0;
  for (int i = 0; i < points; ++i) {
    control.push_back(p + Eigen::Vector3d(random.Gaussian(wiggle_m), random.Gaussian(wiggle_m),
                                          random.Gaussian(0.2 * wiggle_m)));
    heading += random.Gaussian(0.6);
    p += spacing_m *
         Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.05 * random.Gaussian(1.0));
  }
  return CatmullRomSpline(control);
}

// Dense sampling, then golden-section refinement around the best sample: an independent answer.
std::pair<double, double> BruteForceClosest(const CatmullRomSpline& s, const Eigen::Vector3d& p) {
  constexpr int kPerSegment = 4000;
  double best_t = s.t_min(), best_d = 1e300;
  for (int i = 0; i <= s.num_segments() * kPerSegment; ++i) {  // t_max - t_min = num_segments
    const double t = s.t_min() + static_cast<double>(i) / kPerSegment;
    const double d = (s.Position(t) - p).norm();
    if (d < best_d) {
      best_d = d;
      best_t = t;
    }
  }
  double lo = std::max(s.t_min(), best_t - 1.0 / kPerSegment),
         hi = std::min(s.t_max(), best_t + 1.0 / kPerSegment);
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 80; ++it) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if ((s.Position(a) - p).norm() < (s.Position(b) - p).norm())
      hi = b;
    else
      lo = a;
  }
  const double t = 0.5 * (lo + hi);
  return {t, (s.Position(t) - p).norm()};
}

TEST(CatmullRom, PassesThroughItsMiddleControlPointsWithTensionTangents) {
  Random random(1);
  const CatmullRomSpline s = RandomCurve(random, 8, 10.0, 1.0);
  for (int k = 2; k <= s.last_segment() + 1; ++k) {
    EXPECT_LT((s.Position(k) - s.control()[k - 1]).norm(), 1e-12);
    // C'(k) = tau (C_k+1 - C_k-1).
    EXPECT_LT((s.Derivative(k) - 0.5 * (s.control()[k] - s.control()[k - 2])).norm(), 1e-12);
  }
  // Derivatives against finite differences, and the templated form against the class.
  for (double t = 2.05; t < s.t_max(); t += 0.37) {
    constexpr double kH = 1e-6;
    EXPECT_LT((s.Derivative(t) - (s.Position(t + kH) - s.Position(t - kH)) / (2 * kH)).norm(),
              1e-6);
    EXPECT_LT(
        (s.SecondDerivative(t) - (s.Derivative(t + kH) - s.Derivative(t - kH)) / (2 * kH)).norm(),
        1e-5);
    double u = 0;
    const int k = s.Segment(t, &u);
    const Eigen::Vector3d q =
        CatmullRomPoint(s.control()[k - 2].data(), s.control()[k - 1].data(), s.control()[k].data(),
                        s.control()[k + 1].data(), u, 0.5);
    EXPECT_LT((q - s.Position(t)).norm(), 1e-12);
  }
}

TEST(CatmullRom, ArcLengthOfAStraightLineIsItsLength) {
  const CatmullRomSpline s({{-10, 0, 0}, {0, 0, 0}, {10, 0, 0}, {20, 0, 0}, {30, 0, 0}});
  EXPECT_NEAR(s.Length(), 20.0, 1e-9);
  EXPECT_NEAR(s.ArcLength(2.5, 3.5), 10.0, 1e-9);
}

TEST(CatmullRom, ClosestPointMatchesBruteForce) {
  Random random(2);
  int compared = 0;
  for (int curve = 0; curve < 20; ++curve) {
    // Some curves with tightly spaced, noisy control points: sharp bends near cusps.
    const bool sharp = curve % 4 == 0;
    const CatmullRomSpline s = RandomCurve(random, 7, sharp ? 2.0 : 15.0, sharp ? 3.0 : 1.0);
    for (int i = 0; i < 25; ++i) {
      // Points around the curve, including beyond its ends.
      const double t = random.Uniform(s.t_min() - 0.5, s.t_max() + 0.5);
      const Eigen::Vector3d p =
          s.Position(std::clamp(t, s.t_min(), s.t_max())) +
          Eigen::Vector3d(random.Gaussian(4), random.Gaussian(4), random.Gaussian(2)) +
          (t < s.t_min()   ? -5.0
           : t > s.t_max() ? 5.0
                           : 0.0) *
              Eigen::Vector3d::UnitX();
      const CurveClosestPoint c = s.ClosestPoint(p);
      const auto [bt, bd] = BruteForceClosest(s, p);
      EXPECT_NEAR(c.distance_m, bd, 1e-6)
          << "curve " << curve << " point " << i;  // the 1e-6 m
      EXPECT_LE(c.distance_m, bd + 1e-9);
      if (c.second_t) {
        EXPECT_GE(c.second_distance_m, c.distance_m);
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, 500);
}

TEST(CatmullRom, SecondMinimumOfAHairpinIsTheOtherLeg) {
  // A U-turn: a point between the legs is near both; the second-best minimum is the other leg.
  const CatmullRomSpline s(
      {{0, -10, 0}, {0, 0, 0}, {0, 20, 0}, {10, 30, 0}, {20, 20, 0}, {20, 0, 0}, {20, -10, 0}});
  const CurveClosestPoint c = s.ClosestPoint(Eigen::Vector3d(8, 5, 0));
  ASSERT_TRUE(c.second_t.has_value());
  EXPECT_NEAR(c.distance_m, 8.0, 0.5);
  EXPECT_NEAR(c.second_distance_m, 12.0, 0.5);
  EXPECT_GT(std::abs(*c.second_t - c.t), 1.5);  // on the other leg, segments apart
}

// A 45 m corner (the sharpest the generator builds) with knots 10 m apart, cut to a stretch
// that starts and ends inside segments: the piece runs from C(t0) to C(t1) and stays on the
// original within 1 cm (measured 4.6 mm: its knots sit elsewhere on the arc, and a Catmull-Rom
// at 10 m spacing bends between them a little differently from the original).
TEST(CatmullRom, SubSplineFollowsTheStretchItIsCutFrom) {
  constexpr double kRadiusM = 45.0, kStepRad = 10.0 / kRadiusM;
  std::vector<Eigen::Vector3d> control;
  for (int i = -1; i <= 9; ++i)
    control.emplace_back(kRadiusM * std::cos(i * kStepRad), kRadiusM * std::sin(i * kStepRad),
                         0.1 * i);
  const CatmullRomSpline s(control);
  const double t0 = 2.7, t1 = 8.4;
  const CatmullRomSpline piece = SubSpline(s, t0, t1, 10.0);
  EXPECT_LT((piece.Position(piece.t_min()) - s.Position(t0)).norm(), 1e-9);
  EXPECT_LT((piece.Position(piece.t_max()) - s.Position(t1)).norm(), 1e-9);
  EXPECT_NEAR(piece.Length(), s.ArcLength(t0, t1), 0.01 * s.ArcLength(t0, t1));
  EXPECT_EQ(piece.num_segments(), 6);  // 57 m at about 10 m
  for (double t = piece.t_min(); t <= piece.t_max(); t += 0.025) {
    const CurveClosestPoint c = s.ClosestPoint(piece.Position(t));
    EXPECT_LT(c.distance_m, 0.01) << "t " << t;
    EXPECT_GE(c.t, t0 - 1e-6);
    EXPECT_LE(c.t, t1 + 1e-6);
  }
}

}  // namespace
}  // namespace semroad
