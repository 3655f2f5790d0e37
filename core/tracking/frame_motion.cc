#include "core/tracking/frame_motion.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"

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

FrameMotion::FrameMotion(const Dataset& dataset, const GnssTrackOptions& gnss)
    : gnss_(dataset, gnss),
      imu_(dataset.imu),
      T_body_imu_(dataset.imu_calibration.T_body_imu),
      T_body_cam_(dataset.camera_calibration.T_body_cam) {
  noise_.gyro_noise_density = dataset.imu_calibration.gyroscope_noise_density;
  noise_.accel_noise_density = dataset.imu_calibration.accelerometer_noise_density;
  if (!noise_.Check().empty()) noise_ = ImuNoise{};  // the motion itself needs no covariance
}

Result<ImuKinematics> FrameMotion::KinematicsFromGnss(int64_t t_ns, int64_t t_next_ns) const {
  const Result<GnssMotion> gnss = gnss_.MotionAt(t_ns);
  if (!gnss.ok()) return gnss.error();
  const Eigen::Vector3d& v_world = gnss->v_world;
  const Eigen::Vector3d& a_world = gnss->a_world;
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
