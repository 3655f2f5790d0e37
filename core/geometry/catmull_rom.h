#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace semroad {

/// One segment of a Catmull-Rom spline, Eq. 2 (Sec. II-E): the point at t' in [0, 1] between
/// c1 and c2, shaped by c0 and c3, with tension tau. Templated so Ceres can differentiate
/// through the control points and t'.
template <typename T>
Eigen::Matrix<T, 3, 1> CatmullRomPoint(
    const T* c0, const T* c1, const T* c2, const T* c3, const T& u, double tau) {
  // [u^3 u^2 u 1] A [c0 c1 c2 c3]^T with A from Eq. 2.
  const T u2 = u * u, u3 = u2 * u;
  const T w0 = -tau * u3 + 2.0 * tau * u2 - tau * u;
  const T w1 = (2.0 - tau) * u3 + (tau - 3.0) * u2 + T(1.0);
  const T w2 = (tau - 2.0) * u3 + (3.0 - 2.0 * tau) * u2 + tau * u;
  const T w3 = tau * u3 - tau * u2;
  Eigen::Matrix<T, 3, 1> p;
  for (int i = 0; i < 3; ++i) p[i] = w0 * c0[i] + w1 * c1[i] + w2 * c2[i] + w3 * c3[i];
  return p;
}

/// The closest point of a curve to a query point, and the second-best distinct local minimum
/// (for the ambiguity filter of Sec. II-F), if the curve has one.
struct CurveClosestPoint {
  double t = 0.0;
  double distance_m = 0.0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::optional<double> second_t;
  double second_distance_m = 0.0;
};

/// A piecewise Catmull-Rom spline over control points C_1 .. C_M+2 (Sec. II-E): parameter
/// t = k + t' in [2, M + 1], segment k (2 <= k <= M) between C_k and C_k+1, so M - 1 segments;
/// C_1 and C_M+2 lie off the curve and set its end directions. Control points are stored
/// 0-based: C_k is control()[k-1].
class CatmullRomSpline {
 public:
  CatmullRomSpline() = default;
  explicit CatmullRomSpline(std::vector<Eigen::Vector3d> control_points, double tension = 0.5);

  const std::vector<Eigen::Vector3d>& control() const { return control_; }
  std::vector<Eigen::Vector3d>& mutable_control() { return control_; }
  double tension() const { return tension_; }
  int num_segments() const { return static_cast<int>(control_.size()) - 3; }
  int first_segment() const { return 2; }
  int last_segment() const { return num_segments() + 1; }
  double t_min() const { return 2.0; }
  double t_max() const { return last_segment() + 1.0; }

  /// Segment k (first_segment() .. last_segment()) holding t, and t' within it.
  int Segment(double t, double* u = nullptr) const;
  Eigen::Vector3d Position(double t) const;
  Eigen::Vector3d Derivative(double t) const;        // dC/dt
  Eigen::Vector3d SecondDerivative(double t) const;  // d2C/dt2
  /// Arc length between t0 and t1 (8-point Gauss-Legendre per segment).
  double ArcLength(double t0, double t1) const;
  double Length() const { return ArcLength(t_min(), t_max()); }

  /// Closest point by solving C'(t) . (C(t) - P) = 0 on every segment (a quintic, with Eigen's
  /// PolynomialSolver), keeping real roots in [0, 1] and comparing with the knots (Sec. II-E).
  CurveClosestPoint ClosestPoint(const Eigen::Vector3d& p) const;
  /// The same restricted to segments [first, last].
  CurveClosestPoint ClosestPoint(const Eigen::Vector3d& p,
                                 int first_segment,
                                 int last_segment) const;

  /// Points every step_m along the curve (at least at both ends).
  std::vector<Eigen::Vector3d> Sample(double step_m) const;

 private:
  // Polynomial coefficients of segment k: C(u) = a u^3 + b u^2 + c u + d.
  void Coefficients(
      int k, Eigen::Vector3d* a, Eigen::Vector3d* b, Eigen::Vector3d* c, Eigen::Vector3d* d) const;

  std::vector<Eigen::Vector3d> control_;
  double tension_ = 0.5;
};

/// The stretch of `spline` between t0 and t1 (t0 < t1) as a spline of its own: knots on the curve
/// at equal arc length, about `spacing_m` apart (at least one segment), from C(t0) to C(t1), and
/// outer control points that give the end knots the original's direction. Within the stretch it
/// follows the original to the accuracy of a Catmull-Rom interpolation at that spacing.
CatmullRomSpline SubSpline(const CatmullRomSpline& spline, double t0, double t1, double spacing_m);

}  // namespace semroad
