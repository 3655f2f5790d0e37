#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/common/check.h"

namespace semroad::sim {

/// A uniform cubic B-spline x(u) = sum_k B_k(u) c_k with knots every `spacing` of u, starting at
/// u = origin: C2-continuous, and monotone when its scalar control points are. The curve on
/// [origin, origin + (n - 3) * spacing] uses all n control points.
template <int Dim>
class UniformCubicBSpline {
 public:
  using Vector = Eigen::Matrix<double, Dim, 1>;

  UniformCubicBSpline() = default;
  UniformCubicBSpline(double origin, double spacing, std::vector<Vector> control)
      : origin_(origin), spacing_(spacing), control_(std::move(control)) {
    SEMROAD_CHECK(control_.size() >= 4) << "a cubic B-spline needs 4 control points";
    SEMROAD_CHECK(spacing_ > 0) << "knot spacing " << spacing_;
  }

  double begin() const { return origin_; }
  double end() const { return origin_ + (static_cast<double>(control_.size()) - 3.0) * spacing_; }

  /// The value (order 0) or the derivative of order 1 or 2 with respect to u; u is clamped to
  /// the spline's range.
  Vector Evaluate(double u, int order = 0) const {
    const double x = (std::clamp(u, begin(), end()) - origin_) / spacing_;
    int i = static_cast<int>(std::floor(x));
    i = std::clamp(i, 0, static_cast<int>(control_.size()) - 4);
    const double f = x - i;
    double b[4];
    if (order == 0) {
      const double g = 1.0 - f;
      b[0] = g * g * g / 6.0;
      b[1] = (3.0 * f * f * f - 6.0 * f * f + 4.0) / 6.0;
      b[2] = (-3.0 * f * f * f + 3.0 * f * f + 3.0 * f + 1.0) / 6.0;
      b[3] = f * f * f / 6.0;
    } else if (order == 1) {
      b[0] = -(1.0 - f) * (1.0 - f) / 2.0;
      b[1] = (3.0 * f * f - 4.0 * f) / 2.0;
      b[2] = (-3.0 * f * f + 2.0 * f + 1.0) / 2.0;
      b[3] = f * f / 2.0;
      for (double& v : b) v /= spacing_;
    } else {
      SEMROAD_CHECK(order == 2) << "derivative order " << order;
      b[0] = 1.0 - f;
      b[1] = 3.0 * f - 2.0;
      b[2] = -3.0 * f + 1.0;
      b[3] = f;
      for (double& v : b) v /= spacing_ * spacing_;
    }
    Vector out = Vector::Zero();
    for (int k = 0; k < 4; ++k) out += b[k] * control_[i + k];
    return out;
  }

 private:
  double origin_ = 0.0;
  double spacing_ = 1.0;
  std::vector<Vector> control_;
};

}  // namespace semroad::sim
