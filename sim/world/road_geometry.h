#pragma once

#include <Eigen/Core>
#include <vector>

namespace semroad::sim {

/// One piece of a road's plan view (the x-y reference line): its curvature varies linearly with
/// arc length, which covers straights (0 -> 0), circular arcs (k -> k) and clothoids
/// (k0 -> k1, kappa(s) = kappa0 + s / A^2 with A^2 = length / (k1 - k0)).
struct PlanPrimitive {
  double length_m = 0.0;
  double curvature_start_per_m = 0.0;  // positive turns left
  double curvature_end_per_m = 0.0;

  static PlanPrimitive Straight(double length_m) { return {length_m, 0.0, 0.0}; }
  static PlanPrimitive Arc(double length_m, double curvature) {
    return {length_m, curvature, curvature};
  }
  static PlanPrimitive Clothoid(double length_m, double curvature_start, double curvature_end) {
    return {length_m, curvature_start, curvature_end};
  }
};

/// The state of the reference line at an arc length s.
struct PlanPose {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;            // of the tangent, from +x (east) towards +y (north)
  double curvature_per_m = 0.0;        // d(heading)/ds
  double curvature_rate_per_m2 = 0.0;  // d(curvature)/ds

  Eigen::Vector2d Tangent() const;
  /// Unit vector to the left of the direction of travel.
  Eigen::Vector2d Left() const;
};

/// A plan-view reference line made of primitives joined with continuous position, heading and
/// (when the primitives are chosen so) curvature. Positions inside clothoids are integrated with
/// 8-point Gauss-Legendre quadrature from cached nodes every kCacheStepM, accurate to ~1e-12 m.
class ReferenceLine {
 public:
  ReferenceLine() = default;
  ReferenceLine(const Eigen::Vector2d& start_m,
                double start_heading_rad,
                std::vector<PlanPrimitive> primitives);

  double length_m() const { return length_m_; }
  const std::vector<PlanPrimitive>& primitives() const { return primitives_; }
  /// Arc length at which primitive i starts.
  double PrimitiveStart(int i) const { return starts_[i].s_m; }

  /// Pose at arc length s, clamped to [0, length].
  PlanPose Evaluate(double s_m) const;

  static constexpr double kCacheStepM = 10.0;

 private:
  struct Node {
    double s_m;
    Eigen::Vector2d position_m;
    double heading_rad;
  };
  int PrimitiveIndex(double s_m) const;

  std::vector<PlanPrimitive> primitives_;
  std::vector<Node> starts_;               // one per primitive
  std::vector<std::vector<Node>> caches_;  // per primitive, nodes every kCacheStepM
  double length_m_ = 0.0;
};

/// A C3 profile over arc length built from smooth steps: value(s) = base + sum of steps, each
/// step a quintic smootherstep rising by `delta` over [start, start + length]. Its integral is
/// closed-form too, which gives the elevation from the grade.
class SmoothStepProfile {
 public:
  struct Step {
    double start_m;
    double length_m;
    double delta;
  };

  SmoothStepProfile() = default;
  explicit SmoothStepProfile(double base, std::vector<Step> steps = {})
      : base_(base), steps_(std::move(steps)) {}

  double Value(double s_m) const;
  double Derivative(double s_m) const;
  double SecondDerivative(double s_m) const;
  /// Integral of Value from 0 to s.
  double Integral(double s_m) const;
  const std::vector<Step>& steps() const { return steps_; }
  double MaxAbsValue() const;

 private:
  double base_ = 0.0;
  std::vector<Step> steps_;
};

/// A road's 3D surface over (s, l): plan reference line, elevation from a grade profile, and a
/// single-slope crossfall (z rises by crossfall * l to the left).
struct RoadSurface {
  ReferenceLine plan;
  SmoothStepProfile grade;      // dz/ds
  SmoothStepProfile crossfall;  // dz/dl
  double base_elevation_m = 0.0;

  double Elevation(double s_m) const { return base_elevation_m + grade.Integral(s_m); }
  /// The surface point at arc length s and lateral offset l (positive left).
  Eigen::Vector3d Point(double s_m, double l_m) const;
  /// Upward unit normal of the surface at (s, l).
  Eigen::Vector3d Normal(double s_m, double l_m) const;
  /// d Point / ds at (s, l).
  Eigen::Vector3d TangentS(double s_m, double l_m) const;
};

}  // namespace semroad::sim
