#include "sim/world/road_geometry.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace semroad::sim {
namespace {

// 8-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr double kGaussNodes[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                   -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                   0.7966664774136267,  0.9602898564975363};
constexpr double kGaussWeights[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                     0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                     0.2223810344533745, 0.1012285362903763};

// Advances a pose along a primitive by du from local arc length u0, heading(u) quadratic in u.
Eigen::Vector2d IntegrateChord(double heading0, double kappa0, double rate, double u0, double du) {
  if (du == 0.0) return Eigen::Vector2d::Zero();
  if (rate == 0.0) {
    // Straight or arc: closed form.
    const double h0 = heading0 + kappa0 * u0;
    if (std::abs(kappa0) < 1e-12) return du * Eigen::Vector2d(std::cos(h0), std::sin(h0));
    const double h1 = h0 + kappa0 * du;
    return Eigen::Vector2d(std::sin(h1) - std::sin(h0), std::cos(h0) - std::cos(h1)) / kappa0;
  }
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int i = 0; i < 8; ++i) {
    const double u = u0 + 0.5 * du * (kGaussNodes[i] + 1.0);
    const double h = heading0 + kappa0 * u + 0.5 * rate * u * u;
    sum += kGaussWeights[i] * Eigen::Vector2d(std::cos(h), std::sin(h));
  }
  return 0.5 * du * sum;
}

// Quintic smootherstep S(x) = 6x^5 - 15x^4 + 10x^3 on [0, 1], its derivatives and integral.
double Smoother(double x) { return x * x * x * (x * (6 * x - 15) + 10); }
double SmootherD1(double x) { return 30 * x * x * (x - 1) * (x - 1); }
double SmootherD2(double x) { return 60 * x * (x - 1) * (2 * x - 1); }
double SmootherIntegral(double x) { return x * x * x * x * (x * (x - 3) + 2.5); }

}  // namespace

Eigen::Vector2d PlanPose::Tangent() const {
  return Eigen::Vector2d(std::cos(heading_rad), std::sin(heading_rad));
}
Eigen::Vector2d PlanPose::Left() const {
  return Eigen::Vector2d(-std::sin(heading_rad), std::cos(heading_rad));
}

ReferenceLine::ReferenceLine(const Eigen::Vector2d& start_m,
                             double start_heading_rad,
                             std::vector<PlanPrimitive> primitives)
    : primitives_(std::move(primitives)) {
  SEMROAD_CHECK(!primitives_.empty()) << "a reference line needs at least one primitive";
  Node node{0.0, start_m, start_heading_rad};
  for (const PlanPrimitive& p : primitives_) {
    SEMROAD_CHECK(p.length_m > 0.0) << "primitive length " << p.length_m;
    starts_.push_back(node);
    const double rate = (p.curvature_end_per_m - p.curvature_start_per_m) / p.length_m;
    std::vector<Node> cache;
    Node c = node;
    for (double u = 0.0; u < p.length_m; u += kCacheStepM) {
      c.s_m = node.s_m + u;
      c.heading_rad = node.heading_rad + p.curvature_start_per_m * u + 0.5 * rate * u * u;
      cache.push_back(c);
      const double du = std::min(kCacheStepM, p.length_m - u);
      c.position_m += IntegrateChord(node.heading_rad, p.curvature_start_per_m, rate, u, du);
    }
    caches_.push_back(std::move(cache));
    node.s_m += p.length_m;
    node.position_m = c.position_m;
    node.heading_rad += 0.5 * (p.curvature_start_per_m + p.curvature_end_per_m) * p.length_m;
  }
  length_m_ = node.s_m;
}

int ReferenceLine::PrimitiveIndex(double s_m) const {
  const auto it = std::upper_bound(starts_.begin(), starts_.end(), s_m,
                                   [](double s, const Node& n) { return s < n.s_m; });
  return std::max(0, static_cast<int>(it - starts_.begin()) - 1);
}

PlanPose ReferenceLine::Evaluate(double s_m) const {
  SEMROAD_CHECK(!primitives_.empty()) << "empty reference line";
  s_m = std::clamp(s_m, 0.0, length_m_);
  const int i = PrimitiveIndex(s_m);
  const PlanPrimitive& p = primitives_[i];
  const Node& start = starts_[i];
  const double rate = (p.curvature_end_per_m - p.curvature_start_per_m) / p.length_m;
  const double u = std::min(s_m - start.s_m, p.length_m);
  const std::vector<Node>& cache = caches_[i];
  const int k = std::min(static_cast<int>(u / kCacheStepM), static_cast<int>(cache.size()) - 1);
  const double u_node = cache[k].s_m - start.s_m;

  PlanPose pose;
  pose.position_m = cache[k].position_m + IntegrateChord(start.heading_rad, p.curvature_start_per_m,
                                                         rate, u_node, u - u_node);
  pose.heading_rad = start.heading_rad + p.curvature_start_per_m * u + 0.5 * rate * u * u;
  pose.curvature_per_m = p.curvature_start_per_m + rate * u;
  pose.curvature_rate_per_m2 = rate;
  return pose;
}

double SmoothStepProfile::Value(double s_m) const {
  double v = base_;
  for (const Step& st : steps_) {
    const double x = (s_m - st.start_m) / st.length_m;
    if (x >= 1.0)
      v += st.delta;
    else if (x > 0.0)
      v += st.delta * Smoother(x);
  }
  return v;
}

double SmoothStepProfile::Derivative(double s_m) const {
  double d = 0.0;
  for (const Step& st : steps_) {
    const double x = (s_m - st.start_m) / st.length_m;
    if (x > 0.0 && x < 1.0) d += st.delta * SmootherD1(x) / st.length_m;
  }
  return d;
}

double SmoothStepProfile::SecondDerivative(double s_m) const {
  double d = 0.0;
  for (const Step& st : steps_) {
    const double x = (s_m - st.start_m) / st.length_m;
    if (x > 0.0 && x < 1.0) d += st.delta * SmootherD2(x) / (st.length_m * st.length_m);
  }
  return d;
}

double SmoothStepProfile::Integral(double s_m) const {
  double v = base_ * s_m;
  for (const Step& st : steps_) {
    const double x = (s_m - st.start_m) / st.length_m;
    if (x >= 1.0)
      v += st.delta * st.length_m * (x - 0.5);
    else if (x > 0.0)
      v += st.delta * st.length_m * SmootherIntegral(x);
  }
  return v;
}

double SmoothStepProfile::MaxAbsValue() const {
  // Steps are monotone, so the extremes are at the step ends.
  double max_abs = std::abs(base_);
  for (const Step& st : steps_) {
    max_abs = std::max(max_abs, std::abs(Value(st.start_m)));
    max_abs = std::max(max_abs, std::abs(Value(st.start_m + st.length_m)));
  }
  return max_abs;
}

Eigen::Vector3d RoadSurface::Point(double s_m, double l_m) const {
  const PlanPose pose = plan.Evaluate(s_m);
  const Eigen::Vector2d xy = pose.position_m + l_m * pose.Left();
  return Eigen::Vector3d(xy.x(), xy.y(), Elevation(s_m) + crossfall.Value(s_m) * l_m);
}

Eigen::Vector3d RoadSurface::TangentS(double s_m, double l_m) const {
  const PlanPose pose = plan.Evaluate(s_m);
  // d/ds of (position + l * left) = tangent * (1 - kappa * l).
  const Eigen::Vector2d dxy = pose.Tangent() * (1.0 - pose.curvature_per_m * l_m);
  return Eigen::Vector3d(dxy.x(), dxy.y(), grade.Value(s_m) + crossfall.Derivative(s_m) * l_m);
}

Eigen::Vector3d RoadSurface::Normal(double s_m, double l_m) const {
  const PlanPose pose = plan.Evaluate(s_m);
  const Eigen::Vector3d d_ds = TangentS(s_m, l_m);
  const Eigen::Vector3d d_dl(pose.Left().x(), pose.Left().y(), crossfall.Value(s_m));
  return d_ds.cross(d_dl).normalized();
}

}  // namespace semroad::sim
