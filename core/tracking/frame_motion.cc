#include "core/tracking/frame_motion.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/common/check.h"
#include "core/geometry/geodesy.h"

namespace semroad {
namespace {
// What a car does at most along its path (m/s^2); GNSS noise can fit a parabola beyond it.
constexpr double kMaxAccel = 4.0;
}  // namespace

SE3 RelativeImuMotion(const ImuPreintegration& pre, const ImuKinematics& at_t0) {
  const double dt = pre.dt_s();
  SE3 T = SE3::Identity();
  T.linear() = pre.delta_R();
  T.translation() = at_t0.v_imu * dt + 0.5 * at_t0.g_imu * dt * dt + pre.delta_p();
  return T;
}

std::string FrameMotionOptions::Check() const {
  if (!(speed_window_s > 0.0)) return "speed_window_s must be > 0";
  if (min_fixes < 3) return "min_fixes must be >= 3 (a parabola has three parameters)";
  if (!(max_reach_s >= 0.5 * speed_window_s)) return "max_reach_s must be >= speed_window_s / 2";
  return "";
}

FrameMotion::FrameMotion(const Dataset& dataset, const FrameMotionOptions& options)
    : options_(options),
      imu_(dataset.imu),
      T_body_imu_(dataset.imu_calibration.T_body_imu),
      T_body_cam_(dataset.camera_calibration.T_body_cam) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  noise_.gyro_noise_density = dataset.imu_calibration.gyroscope_noise_density;
  noise_.accel_noise_density = dataset.imu_calibration.accelerometer_noise_density;
  if (!noise_.Check().empty()) noise_ = ImuNoise{};  // the motion itself needs no covariance
  const LocalEnu enu(dataset.origin);
  for (const GnssMeasurement& g : dataset.gnss) {
    if (g.fix == FixType::kNone) continue;
    gnss_t_ns_.push_back(g.t_ns);
    gnss_enu_.push_back(enu.ToEnu(g.position));
  }
}

Result<ImuKinematics> FrameMotion::KinematicsFromGnss(int64_t t_ns, int64_t t_next_ns) const {
  // Velocity and acceleration: a least-squares parabola through the positions in the window.
  // The window grows beyond speed_window_s until it holds min_fixes (a 1 Hz receiver).
  const int64_t half = static_cast<int64_t>(std::llround(0.5e9 * options_.speed_window_s));
  size_t first =
      std::lower_bound(gnss_t_ns_.begin(), gnss_t_ns_.end(), t_ns - half) - gnss_t_ns_.begin();
  size_t last =
      std::upper_bound(gnss_t_ns_.begin(), gnss_t_ns_.end(), t_ns + half) - gnss_t_ns_.begin();
  const size_t min_fixes = static_cast<size_t>(options_.min_fixes);
  while (last - first < min_fixes && (first > 0 || last < gnss_t_ns_.size())) {
    // Take the nearer of the two neighbours outside the window.
    const bool take_before = last == gnss_t_ns_.size() ||
                             (first > 0 && t_ns - gnss_t_ns_[first - 1] <= gnss_t_ns_[last] - t_ns);
    take_before ? --first : ++last;
  }
  const double reach_s = last > first ? std::max(SecondsFromNs(t_ns - gnss_t_ns_[first]),
                                                 SecondsFromNs(gnss_t_ns_[last - 1] - t_ns))
                                      : 0.0;
  if (last - first < min_fixes || reach_s > options_.max_reach_s) {
    std::ostringstream why;
    why << "fewer than " << min_fixes << " GNSS fixes within " << options_.max_reach_s << " s of "
        << t_ns << " ns";
    return Error{why.str()};
  }
  Eigen::MatrixX3d design(last - first, 3);
  Eigen::MatrixX3d positions(last - first, 3);
  for (size_t i = first; i < last; ++i) {
    const double dt = SecondsFromNs(gnss_t_ns_[i] - t_ns);
    design.row(i - first) << 1.0, dt, 0.5 * dt * dt;
    positions.row(i - first) = gnss_enu_[i].transpose();
  }
  const Eigen::Matrix3d fit = design.colPivHouseholderQr().solve(positions);
  const Eigen::Vector3d v_world = fit.row(1).transpose(), a_world = fit.row(2).transpose();
  const double speed = v_world.norm();
  const double along_accel =
      speed > 0.5 ? std::clamp(a_world.dot(v_world) / speed, -kMaxAccel, kMaxAccel) : 0.0;

  // The velocity along the body's forward axis, seen in the IMU frame.
  const Eigen::Matrix3d R_imu_body = T_body_imu_.linear().transpose();
  ImuKinematics k;
  k.v_imu = R_imu_body * Eigen::Vector3d(speed, 0.0, 0.0);
  const auto pre = PreintegrateImu(imu_, t_ns, t_next_ns, Eigen::Vector3d::Zero(),
                                   Eigen::Vector3d::Zero(), noise_);
  if (!pre.ok()) return pre.error();
  // Gravity in the IMU frame: the world acceleration seen in the moving frame is dv/dt + w x v,
  // and the accelerometer measures it minus gravity. The mean rate and force over the interval come
  // from the preintegration: dR ~ Exp(w dt), dv ~ f dt.
  const double dt = pre.value().dt_s();
  const Eigen::Vector3d w = LogSO3(pre.value().delta_R()) / dt;
  const Eigen::Vector3d f = pre.value().delta_v() / dt;
  k.g_imu = along_accel * R_imu_body.col(0) + w.cross(k.v_imu) - f;
  return k;
}

Result<SE3> FrameMotion::CameraMotion(int64_t t0_ns,
                                      int64_t t1_ns,
                                      const ImuKinematics& at_t0) const {
  const auto pre =
      PreintegrateImu(imu_, t0_ns, t1_ns, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), noise_);
  if (!pre.ok()) return pre.error();
  const SE3 T_imu0_imu1 = RelativeImuMotion(pre.value(), at_t0);
  const SE3 T_imu_cam = Inverse(T_body_imu_) * T_body_cam_;
  return Inverse(T_imu_cam) * Inverse(T_imu0_imu1) * T_imu_cam;
}

Result<SE3> FrameMotion::CameraMotion(int64_t t0_ns, int64_t t1_ns) const {
  const auto k = KinematicsFromGnss(t0_ns, t1_ns);
  if (!k.ok()) return k.error();
  return CameraMotion(t0_ns, t1_ns, k.value());
}

}  // namespace semroad
