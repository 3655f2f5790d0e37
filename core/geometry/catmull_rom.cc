#include "core/geometry/catmull_rom.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>

#include "core/common/check.h"

namespace semroad {

CatmullRomSpline::CatmullRomSpline(std::vector<Eigen::Vector3d> control_points, double tension)
    : control_(std::move(control_points)), tension_(tension) {
  SEMROAD_CHECK(control_.size() >= 4)
      << "a Catmull-Rom spline needs at least 4 control points, got " << control_.size();
}

int CatmullRomSpline::Segment(double t, double* u) const {
  const double clamped = std::clamp(t, t_min(), t_max());
  const int k = std::min(static_cast<int>(std::floor(clamped)), last_segment());
  if (u) *u = clamped - k;
  return k;
}

void CatmullRomSpline::Coefficients(
    int k, Eigen::Vector3d* a, Eigen::Vector3d* b, Eigen::Vector3d* c, Eigen::Vector3d* d) const {
  const double tau = tension_;
  const Eigen::Vector3d& p0 = control_[k - 2];
  const Eigen::Vector3d& p1 = control_[k - 1];
  const Eigen::Vector3d& p2 = control_[k];
  const Eigen::Vector3d& p3 = control_[k + 1];
  // Rows of the matrix of Eq. 2.
  *a = -tau * p0 + (2 - tau) * p1 + (tau - 2) * p2 + tau * p3;
  *b = 2 * tau * p0 + (tau - 3) * p1 + (3 - 2 * tau) * p2 - tau * p3;
  *c = -tau * p0 + tau * p2;
  *d = p1;
}

Eigen::Vector3d CatmullRomSpline::Position(double t) const {
  double u = 0;
  const int k = Segment(t, &u);
  Eigen::Vector3d a, b, c, d;
  Coefficients(k, &a, &b, &c, &d);
  return ((a * u + b) * u + c) * u + d;
}

Eigen::Vector3d CatmullRomSpline::Derivative(double t) const {
  double u = 0;
  const int k = Segment(t, &u);
  Eigen::Vector3d a, b, c, d;
  Coefficients(k, &a, &b, &c, &d);
  return (3 * a * u + 2 * b) * u + c;
}

Eigen::Vector3d CatmullRomSpline::SecondDerivative(double t) const {
  double u = 0;
  const int k = Segment(t, &u);
  Eigen::Vector3d a, b, c, d;
  Coefficients(k, &a, &b, &c, &d);
  return 6 * a * u + 2 * b;
}

double CatmullRomSpline::ArcLength(double t0, double t1) const {
  static constexpr double kNodes[8] = {
      -0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
      0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
  static constexpr double kWeights[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                         0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                         0.2223810344533745, 0.1012285362903763};
  t0 = std::clamp(t0, t_min(), t_max());
  t1 = std::clamp(t1, t_min(), t_max());
  if (t1 < t0) std::swap(t0, t1);
  double length = 0.0;
  for (double a = t0; a < t1;) {
    const double b = std::min(t1, std::floor(a) + 1.0);
    for (int i = 0; i < 8; ++i) {
      length +=
          0.5 * (b - a) * kWeights[i] * Derivative(a + 0.5 * (b - a) * (kNodes[i] + 1.0)).norm();
    }
    a = b;
  }
  return length;
}

CurveClosestPoint CatmullRomSpline::ClosestPoint(const Eigen::Vector3d& p) const {
  return ClosestPoint(p, first_segment(), last_segment());
}

CurveClosestPoint CatmullRomSpline::ClosestPoint(const Eigen::Vector3d& p,
                                                 int first_segment,
                                                 int last_segment) const {
  first_segment = std::max(2, first_segment);
  last_segment = std::min(this->last_segment(), last_segment);
  SEMROAD_CHECK(first_segment <= last_segment)
      << "no segment in [" << first_segment << ", " << last_segment << "]";
  // Candidate local minima of the squared distance: interior stationary points with positive
  // curvature of the distance, and the two ends of the range.
  struct Candidate {
    double t, distance2;
    bool local_minimum;
  };
  std::vector<Candidate> candidates;
  const auto distance2 = [&](double t) { return (Position(t) - p).squaredNorm(); };
  // An end is a local minimum when the distance grows into the curve from it.
  const double t_first = first_segment, t_last = last_segment + 1.0;
  candidates.push_back(
      {t_first, distance2(t_first), Derivative(t_first).dot(Position(t_first) - p) >= 0});
  candidates.push_back(
      {t_last, distance2(t_last), Derivative(t_last).dot(Position(t_last) - p) <= 0});
  for (int k = first_segment; k <= last_segment; ++k) {
    Eigen::Vector3d a, b, c, d;
    Coefficients(k, &a, &b, &c, &d);
    const Eigen::Vector3d e = d - p;
    // f(u) = C'(u) . (C(u) - P) = (3a u^2 + 2b u + c) . (a u^3 + b u^2 + c u + e), degree 5.
    Eigen::Matrix<double, 6, 1> f;
    f << c.dot(e), c.dot(c) + 2 * b.dot(e), 3 * b.dot(c) + 3 * a.dot(e),
        2 * b.dot(b) + 4 * a.dot(c), 5 * a.dot(b), 3 * a.dot(a);
    // Drop vanishing leading terms (straight or uniformly spaced segments lower the degree).
    const double scale = f.cwiseAbs().maxCoeff();
    if (scale == 0.0) continue;
    int degree = 5;
    while (degree > 0 && std::abs(f[degree]) <= 1e-12 * scale) --degree;
    if (degree == 0) continue;
    std::vector<double> roots;
    if (degree == 1) {
      roots.push_back(-f[0] / f[1]);
    } else {
      // Eigenvalues of the companion matrix, without the eigenvectors that Eigen's
      // PolynomialSolver also computes (they cost most of its time).
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 5, 5> companion =
          Eigen::MatrixXd::Zero(degree, degree);
      companion.diagonal(-1).setOnes();
      companion.col(degree - 1) = -f.head(degree) / f[degree];
      const Eigen::EigenSolver<decltype(companion)> eigen(companion, /*computeEigenvectors=*/false);
      for (int i = 0; i < degree; ++i) {
        const std::complex<double> z = eigen.eigenvalues()[i];
        if (std::abs(z.imag()) <= 1e-7 * std::max(1.0, std::abs(z))) roots.push_back(z.real());
      }
    }
    for (double u : roots) {
      if (u < -1e-9 || u > 1 + 1e-9) continue;
      u = std::clamp(u, 0.0, 1.0);
      // Polish with Newton on f, then keep only minima: f'(u) > 0.
      double df = 0;
      for (int it = 0; it < 3; ++it) {
        double value = 0;
        df = 0;
        for (int i = degree; i >= 0; --i) value = value * u + f[i];
        for (int i = degree; i >= 1; --i) df = df * u + i * f[i];
        if (df != 0) u = std::clamp(u - value / df, 0.0, 1.0);
      }
      if (df <= 0) continue;
      candidates.push_back({k + u, distance2(k + u), true});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return x.distance2 < y.distance2 || (x.distance2 == y.distance2 && x.t < y.t);
  });
  CurveClosestPoint out;
  out.t = candidates[0].t;
  out.distance_m = std::sqrt(candidates[0].distance2);
  out.point = Position(out.t);
  // The next candidate that is a different minimum (not the same one found from two segments).
  for (size_t i = 1; i < candidates.size(); ++i) {
    if (candidates[i].local_minimum && std::abs(candidates[i].t - out.t) > 1e-6 &&
        (Position(candidates[i].t) - out.point).norm() > 1e-6) {
      out.second_t = candidates[i].t;
      out.second_distance_m = std::sqrt(candidates[i].distance2);
      break;
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> CatmullRomSpline::Sample(double step_m) const {
  std::vector<Eigen::Vector3d> out;
  for (int k = first_segment(); k <= last_segment(); ++k) {
    const double length = ArcLength(k, k + 1);
    const int n = std::max(1, static_cast<int>(std::ceil(length / step_m)));
    for (int i = 0; i < n; ++i) out.push_back(Position(k + static_cast<double>(i) / n));
  }
  out.push_back(Position(t_max()));
  return out;
}

CatmullRomSpline SubSpline(const CatmullRomSpline& spline, double t0, double t1, double spacing_m) {
  SEMROAD_CHECK(t0 < t1 && spacing_m > 0.0) << "SubSpline needs t0 < t1 and a spacing";
  // The stretch as a dense polyline with its arc length, to place the knots by length.
  constexpr int kStepsPerSegment = 200;
  const int steps = std::max(1, static_cast<int>(std::ceil((t1 - t0) * kStepsPerSegment)));
  std::vector<Eigen::Vector3d> dense(steps + 1);
  std::vector<double> length(steps + 1, 0.0);
  for (int i = 0; i <= steps; ++i) {
    dense[i] = spline.Position(t0 + (t1 - t0) * i / steps);
    if (i > 0) length[i] = length[i - 1] + (dense[i] - dense[i - 1]).norm();
  }
  const int segments = std::max(1, static_cast<int>(std::lround(length.back() / spacing_m)));
  std::vector<Eigen::Vector3d> control = {Eigen::Vector3d::Zero()};  // the outer one, below
  for (int j = 0, i = 0; j <= segments; ++j) {
    const double s = length.back() * j / segments;
    while (i + 1 < steps && length[i + 1] < s) ++i;
    const double span = length[i + 1] - length[i];
    const double u = span > 0.0 ? std::clamp((s - length[i]) / span, 0.0, 1.0) : 0.0;
    control.push_back(dense[i] + u * (dense[i + 1] - dense[i]));
  }
  // The outer points give the end knots the original's direction, with the magnitude a knot's
  // tangent has at this spacing: C'(knot) = tension (C_next - C_previous).
  const double tension = spline.tension(), chord = length.back() / segments;
  control.front() = control[2] - chord / tension * spline.Derivative(t0).normalized();
  const Eigen::Vector3d before_end = control[control.size() - 2];
  control.push_back(before_end + chord / tension * spline.Derivative(t1).normalized());
  return CatmullRomSpline(std::move(control), tension);
}

}  // namespace semroad
