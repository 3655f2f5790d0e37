#include "core/estimation/gnss_inertial.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/common/check.h"
#include "core/estimation/batch_solve.h"
#include "core/estimation/factors/gnss_factor.h"
#include "core/estimation/factors/imu_factor.h"
#include "core/estimation/imu_preintegration.h"
#include "core/geometry/geodesy.h"

namespace semroad {
namespace {

bool ImuCovers(const Dataset& d, int64_t t_ns) {
  return !d.imu.empty() && d.imu.front().t_ns <= t_ns && d.imu.back().t_ns >= t_ns;
}

}  // namespace

std::string GnssInertialOptions::Check() const {
  if (const std::string g = gnss.Check(); !g.empty()) return "gnss: " + g;
  if (!(min_heading_speed_mps > 0.0)) return "min_heading_speed_mps must be > 0";
  if (!(fix_match_s >= 0.0)) return "fix_match_s must be >= 0";
  if (!(gyro_bias_prior_rad_s > 0.0)) return "gyro_bias_prior_rad_s must be > 0";
  if (!(accel_bias_prior_mps2 > 0.0)) return "accel_bias_prior_mps2 must be > 0";
  if (!(float_correlation_s >= 0.0)) return "float_correlation_s must be >= 0";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (threads < 1) return "threads must be >= 1";
  return "";
}

std::vector<int64_t> SelectKeyframes(const Dataset& dataset,
                                     double min_distance_m,
                                     const GnssTrackOptions& gnss_options) {
  const GnssTrack gnss(dataset, gnss_options);
  std::vector<int64_t> times;
  Eigen::Vector3d last = Eigen::Vector3d::Zero();
  for (const CameraFrame& f : dataset.frames) {
    if (!ImuCovers(dataset, f.t_ns)) continue;
    const Result<GnssMotion> m = gnss.MotionAt(f.t_ns);
    if (!m.ok()) continue;
    if (times.empty() || (m->p_world - last).norm() >= min_distance_m) {
      times.push_back(f.t_ns);
      last = m->p_world;
    }
  }
  return times;
}

Result<std::vector<KeyframeState>> InitialStatesFromGnss(const Dataset& dataset,
                                                         const std::vector<int64_t>& times,
                                                         const GnssInertialOptions& options) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  const GnssTrack gnss(dataset, options.gnss);
  std::vector<GnssMotion> fits;
  for (int64_t t : times) {
    Result<GnssMotion> m = gnss.MotionAt(t);
    if (!m.ok()) return m.error();
    fits.push_back(m.value());
  }
  // Headings: from the velocity where the vehicle moves, else from the nearest keyframe after
  // (or, at the end, before) that does.
  std::vector<Eigen::Vector3d> directions(fits.size(), Eigen::Vector3d::Zero());
  int moving = -1;
  for (int k = static_cast<int>(fits.size()) - 1; k >= 0; --k) {
    if (fits[k].v_world.norm() >= options.min_heading_speed_mps) moving = k;
    if (moving >= 0) directions[k] = fits[moving].v_world;
  }
  if (moving < 0) return Error{dataset.dir + ": the vehicle never moves, GNSS gives no heading"};
  for (size_t k = 1; k < fits.size(); ++k) {
    if (directions[k].isZero()) directions[k] = directions[k - 1];
  }
  const SE3& T_body_cam = dataset.camera_calibration.T_body_cam;
  const Eigen::Vector3d& p_body_antenna = dataset.gnss_calibration.p_body_antenna;
  std::vector<KeyframeState> states;
  for (size_t k = 0; k < fits.size(); ++k) {
    const Eigen::Matrix3d R_world_body = BodyAlong(directions[k]);
    const Eigen::Vector3d p_world_body = fits[k].p_world - R_world_body * p_body_antenna;
    KeyframeState s;
    s.t_ns = times[k];
    s.q_world_cam = Eigen::Quaterniond(R_world_body * T_body_cam.linear()).normalized();
    s.p_world_cam = p_world_body + R_world_body * T_body_cam.translation();
    s.motion.head<3>() = fits[k].v_world;
    states.push_back(s);
  }
  return states;
}

Result<GnssInertialSummary> AddGnssInertialFactors(const Dataset& dataset,
                                                   const GnssInertialOptions& options,
                                                   std::vector<KeyframeState>* states,
                                                   ceres::Problem* problem) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  const ImuCalibration& imu = dataset.imu_calibration;
  ImuNoise noise;
  noise.gyro_noise_density = imu.gyroscope_noise_density;
  noise.accel_noise_density = imu.accelerometer_noise_density;
  if (!noise.Check().empty() || !(imu.gyroscope_random_walk > 0.0) ||
      !(imu.accelerometer_random_walk > 0.0))
    return Error{dataset.dir +
                 "/mav0/imu0/sensor.yaml: the noise densities and random walks must be > 0 to "
                 "weigh IMU factors"};
  const SE3 T_cam_body = Inverse(dataset.camera_calibration.T_body_cam);
  const SE3 T_cam_imu = T_cam_body * imu.T_body_imu;
  const Eigen::Vector3d p_cam_antenna = T_cam_body * dataset.gnss_calibration.p_body_antenna;
  const Eigen::Vector3d g_world(0.0, 0.0, -NormalGravityMagnitude(dataset.origin));

  GnssInertialSummary summary;
  summary.keyframes = static_cast<int>(states->size());
  for (KeyframeState& s : *states)
    problem->AddParameterBlock(s.q_world_cam.coeffs().data(), 4,
                               new ceres::EigenQuaternionManifold);
  if (!states->empty())
    problem->AddResidualBlock(
        TurnOnBiasPrior::Create(options.gyro_bias_prior_rad_s, options.accel_bias_prior_mps2),
        nullptr, states->front().motion.data());
  for (size_t k = 1; k < states->size(); ++k) {
    KeyframeState& a = (*states)[k - 1];
    KeyframeState& b = (*states)[k];
    const Result<ImuPreintegration> pre = PreintegrateImu(
        dataset.imu, a.t_ns, b.t_ns, a.motion.segment<3>(3), a.motion.segment<3>(6), noise);
    if (!pre.ok()) return Error{dataset.dir + "/mav0/imu0/data.csv: " + pre.error().message};
    problem->AddResidualBlock(
        ImuFactor::Create(pre.value(), g_world, T_cam_imu, imu.gyroscope_random_walk,
                          imu.accelerometer_random_walk),
        nullptr, a.q_world_cam.coeffs().data(), a.p_world_cam.data(), a.motion.data(),
        b.q_world_cam.coeffs().data(), b.p_world_cam.data(), b.motion.data());
    ++summary.imu_factors;
  }
  // Each fix constrains the keyframe taken at its time (the simulator's frames and fixes share
  // the clock's 100 ms ticks; a real logger's would need interpolation).
  const GnssTrack gnss(dataset, options.gnss);
  const int64_t match_ns = static_cast<int64_t>(std::llround(options.fix_match_s * 1e9));
  size_t k = 0;
  // The float fix before, at a keyframe, while an episode goes on (a fixed fix ends it).
  const EnuFix* float_before = nullptr;
  KeyframeState* float_keyframe = nullptr;
  for (const EnuFix& fix : gnss.fixes()) {
    const bool is_float = fix.fix == FixType::kFloat;
    if (!is_float) float_before = nullptr;
    if (is_float && !options.use_float_fixes) continue;
    while (k < states->size() && (*states)[k].t_ns < fix.t_ns - match_ns) ++k;
    if (k == states->size()) break;
    KeyframeState& s = (*states)[k];
    if (std::llabs(s.t_ns - fix.t_ns) > match_ns) continue;
    if (is_float && options.float_correlation_s > 0.0 && float_before != nullptr) {
      const double phi =
          std::exp(-SecondsFromNs(fix.t_ns - float_before->t_ns) / options.float_correlation_s);
      problem->AddResidualBlock(FloatGnssFactor::Create(float_before->p_world, fix.p_world,
                                                        fix.covariance_m2, phi, p_cam_antenna),
                                nullptr, float_keyframe->q_world_cam.coeffs().data(),
                                float_keyframe->p_world_cam.data(), s.q_world_cam.coeffs().data(),
                                s.p_world_cam.data());
    } else {
      problem->AddResidualBlock(GnssFactor::Create(fix.p_world, fix.covariance_m2, p_cam_antenna),
                                nullptr, s.q_world_cam.coeffs().data(), s.p_world_cam.data());
    }
    if (is_float) {
      float_before = &fix;
      float_keyframe = &s;
      ++summary.float_fixes;
    }
    ++summary.gnss_factors;
  }
  if (summary.gnss_factors == 0)
    return Error{dataset.dir + "/mav0/gnss0/data.csv: no fix at any keyframe time"};
  return summary;
}

Result<GnssInertialSummary> RefineGnssInertial(const Dataset& dataset,
                                               const GnssInertialOptions& options,
                                               std::vector<KeyframeState>* states) {
  ceres::Problem problem;
  Result<GnssInertialSummary> summary = AddGnssInertialFactors(dataset, options, states, &problem);
  if (!summary.ok()) return summary;
  Result<BatchSolveStats> solve =
      SolveBatch(&problem, options.max_iterations, options.threads, "GNSS-inertial batch");
  if (!solve.ok()) return solve.error();
  GnssInertialSummary out = summary.value();
  out.solve = solve.value();
  return out;
}

}  // namespace semroad
