#include "sim/trajectory/trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/common/file_io.h"

namespace semroad::sim {
namespace {

// Knots of the distance-over-time spline: 0.5 s smooths the corners of the planned speed
// profile into a jerk of a few m/s^3, as a driver would.
constexpr double kTimeKnotS = 0.5;
constexpr double kPlanStepM = 0.25;  // grid of the speed profile

// Route distance at uniform times, from a speed profile limited by curvature, stops and
// acceleration (a forward and a backward pass over the distance grid).
std::vector<double> PlanDistance(const RoutePath& path, const SpeedOptions& o) {
  const double length = path.length_m();
  const int n = static_cast<int>(std::ceil(length / kPlanStepM));
  std::vector<double> sigma(n + 1), v(n + 1);
  std::vector<bool> stop(n + 1, false);
  for (int i = 0; i <= n; ++i) {
    sigma[i] = std::min(length, i * kPlanStepM);
    // Curvature at this distance (nearest sample), widened over 10 m so the vehicle brakes
    // before the curve rather than in it.
    double kappa = 0.0;
    const int k0 = static_cast<int>(sigma[i] / RoutePath::kStepM);
    for (int k = std::max(0, k0 - 10); k <= std::min<int>(path.points.size() - 1, k0 + 10); ++k) {
      kappa = std::max(kappa, std::abs(path.curvature_per_m[k]));
    }
    v[i] =
        std::min(o.cruise_speed_mps, std::sqrt(o.max_lateral_accel_mps2 / std::max(kappa, 1e-9)));
  }
  for (double s : path.stops_m) {
    const int i = std::clamp(static_cast<int>(std::lround(s / kPlanStepM)), 0, n);
    v[i] = 0.0;
    stop[i] = true;
  }
  v[0] = v[n] = 0.0;
  for (int i = 1; i <= n; ++i) {
    v[i] = std::min(v[i],
                    std::sqrt(v[i - 1] * v[i - 1] + 2 * o.accel_mps2 * (sigma[i] - sigma[i - 1])));
  }
  for (int i = n - 1; i >= 0; --i) {
    v[i] = std::min(v[i],
                    std::sqrt(v[i + 1] * v[i + 1] + 2 * o.decel_mps2 * (sigma[i + 1] - sigma[i])));
  }
  // Times of the grid nodes (constant acceleration between nodes), with a dwell at each stop.
  std::vector<double> t_node(n + 1, 0.0), t_leave(n + 1, 0.0);
  for (int i = 0; i <= n; ++i) {
    if (i > 0) {
      const double mean = 0.5 * (v[i - 1] + v[i]);
      t_node[i] = t_leave[i - 1] + (sigma[i] - sigma[i - 1]) / std::max(mean, 1e-6);
    }
    t_leave[i] = t_node[i] + (stop[i] && i > 0 && i < n ? o.stop_duration_s : 0.0);
  }
  std::vector<double> samples;
  int j = 0;
  for (double t = 0.0; t <= t_leave[n]; t += kTimeKnotS) {
    while (j < n && t_node[j + 1] <= t) ++j;
    double s;
    if (t <= t_leave[j]) {
      s = sigma[j];  // dwelling at node j
    } else {
      // Constant acceleration between nodes j and j + 1.
      const double dt = t_node[j + 1] - t_leave[j];
      const double a = (v[j + 1] - v[j]) / std::max(dt, 1e-9);
      const double tau = t - t_leave[j];
      s = std::min(sigma[j + 1], sigma[j] + v[j] * tau + 0.5 * a * tau * tau);
    }
    samples.push_back(s);
  }
  samples.push_back(length);
  return samples;
}

Eigen::Vector3d NormalizedDerivative(const Eigen::Vector3d& v, const Eigen::Vector3d& dv) {
  // d(v / |v|) = (I - u u^T) dv / |v|.
  const double norm = v.norm();
  const Eigen::Vector3d u = v / norm;
  return (dv - u * u.dot(dv)) / norm;
}

}  // namespace

std::string SpeedOptions::Check() const {
  if (!(cruise_speed_mps > 0.5 && cruise_speed_mps < 60.0))
    return "cruise speed must be in (0.5, 60) m/s";
  if (!(max_lateral_accel_mps2 > 0.1)) return "max lateral acceleration must exceed 0.1 m/s^2";
  if (!(accel_mps2 > 0.1 && decel_mps2 > 0.1))
    return "acceleration and deceleration must exceed 0.1 m/s^2";
  if (!(stop_duration_s >= 0.0)) return "stop duration must not be negative";
  return "";
}

Trajectory::Trajectory(const RoutePath& path, const SpeedOptions& speed)
    : length_m_(path.length_m()) {
  const std::string problem = speed.Check();
  SEMROAD_CHECK(problem.empty()) << problem;
  SEMROAD_CHECK(path.points.size() >= 4) << "route too short";
  // Control points one step beyond each end (extrapolated) so the curve spans the whole path.
  std::vector<Eigen::Vector3d> points, ups;
  points.push_back(2 * path.points.front() - path.points[1]);
  ups.push_back(path.normals.front());
  points.insert(points.end(), path.points.begin(), path.points.end());
  ups.insert(ups.end(), path.normals.begin(), path.normals.end());
  points.push_back(2 * path.points.back() - path.points[path.points.size() - 2]);
  ups.push_back(path.normals.back());
  // With control points c_-1 .. c_n+1 the curve runs over [0, n] in units of kStepM.
  position_ = UniformCubicBSpline<3>(0.0, RoutePath::kStepM, points);
  up_ = UniformCubicBSpline<3>(0.0, RoutePath::kStepM, ups);
  length_m_ = position_.end();

  // At rest at both ends: repeated control points give zero velocity and acceleration.
  std::vector<double> samples = PlanDistance(path, speed);
  for (double& s : samples) s = std::min(s, length_m_);
  std::vector<Eigen::Matrix<double, 1, 1>> control;
  for (int k = 0; k < 3; ++k) control.push_back(Eigen::Matrix<double, 1, 1>(0.0));
  for (double s : samples) control.push_back(Eigen::Matrix<double, 1, 1>(s));
  for (int k = 0; k < 3; ++k) control.push_back(Eigen::Matrix<double, 1, 1>(length_m_));
  distance_ = UniformCubicBSpline<1>(0.0, kTimeKnotS, control);
  duration_s_ = distance_.end();
}

Trajectory::Frame Trajectory::FrameAt(double sigma) const {
  const Eigen::Vector3d a = position_.Evaluate(sigma, 1), da = position_.Evaluate(sigma, 2);
  const Eigen::Vector3d up = up_.Evaluate(sigma), dup = up_.Evaluate(sigma, 1);
  const Eigen::Vector3d x = a.normalized(), dx = NormalizedDerivative(a, da);
  const Eigen::Vector3d w = up.cross(x), dw = dup.cross(x) + up.cross(dx);
  const Eigen::Vector3d y = w.normalized(), dy = NormalizedDerivative(w, dw);
  const Eigen::Vector3d z = x.cross(y), dz = dx.cross(y) + x.cross(dy);
  Frame f;
  f.R << x, y, z;
  f.dR_ds << dx, dy, dz;
  return f;
}

SE3 Trajectory::Pose(double t) const {
  const double sigma = Distance(t);
  SE3 T = SE3::Identity();
  T.linear() = FrameAt(sigma).R;
  T.translation() = position_.Evaluate(sigma);
  return T;
}

Eigen::Vector3d Trajectory::AngularVelocityBody(double t) const {
  const double sigma = Distance(t), sigma_dot = distance_.Evaluate(t, 1)(0);
  const Frame f = FrameAt(sigma);
  return Vee(f.R.transpose() * f.dR_ds) * sigma_dot;
}

Eigen::Vector3d Trajectory::VelocityWorld(double t) const {
  return position_.Evaluate(Distance(t), 1) * distance_.Evaluate(t, 1)(0);
}

Eigen::Vector3d Trajectory::AccelerationWorld(double t) const {
  const double sigma = Distance(t);
  const double v = distance_.Evaluate(t, 1)(0), a = distance_.Evaluate(t, 2)(0);
  return position_.Evaluate(sigma, 2) * v * v + position_.Evaluate(sigma, 1) * a;
}

Status WriteTumTrajectory(const Trajectory& trajectory, double rate_hz, const std::string& path) {
  std::ostringstream out;
  const int n = static_cast<int>(std::floor(trajectory.duration_s() * rate_hz));
  char line[256];
  for (int i = 0; i <= n; ++i) {
    const double t = i / rate_hz;
    const SE3 T = trajectory.Pose(t);
    const Eigen::Quaterniond q(T.linear());
    std::snprintf(line, sizeof(line), "%.6f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", t,
                  T.translation().x(), T.translation().y(), T.translation().z(), q.x(), q.y(),
                  q.z(), q.w());
    out << line;
  }
  return WriteFileAtomic(path, out.str());
}

}  // namespace semroad::sim
