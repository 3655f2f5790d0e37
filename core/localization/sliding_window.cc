#include "core/localization/sliding_window.h"

#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <set>
#include <string>

#include "core/common/check.h"
#include "core/estimation/factors/imu_factor.h"
#include "core/geometry/geodesy.h"
#include "core/localization/localization_factors.h"

namespace semroad {
namespace {

Eigen::Map<Eigen::Quaterniond> Quat(double* q) { return Eigen::Map<Eigen::Quaterniond>(q); }
Eigen::Map<const Eigen::Quaterniond> Quat(const double* q) {
  return Eigen::Map<const Eigen::Quaterniond>(q);
}

}  // namespace

std::string SlidingWindowOptions::Check() const {
  if (size < 2) return "size must be >= 2";
  if (!(gps_tau_s > 0.0)) return "gps_tau_s must be > 0";
  if (!(gps_white_sigma_m >= 0.0)) return "gps_white_sigma_m must be >= 0";
  if (!(max_chain_gap_s > 0.0)) return "max_chain_gap_s must be > 0";
  if (!(gps_gate_chi2 > 0.0)) return "gps_gate_chi2 must be > 0";
  if (!(georeference_sigma_m > 0.0 && georeference_sigma_rad > 0.0))
    return "georeference sigmas must be > 0";
  if (!(visual_loss_scale > 0.0)) return "visual_loss_scale must be > 0";
  if (!(outlier_sigma > 0.0)) return "outlier_sigma must be > 0";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (!(nonholonomic_sigma_mps >= 0.0)) return "nonholonomic_sigma_mps must be >= 0";
  return "";
}

SlidingWindow::SlidingWindow(const Dataset& calibration, const SlidingWindowOptions& options)
    : options_(options),
      loss_(std::make_unique<ceres::CauchyLoss>(options.visual_loss_scale)),
      quaternion_(std::make_unique<ceres::EigenQuaternionManifold>()),
      camera_(calibration.camera_calibration.camera) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  const ImuCalibration& imu = calibration.imu_calibration;
  imu_noise_.gyro_noise_density = imu.gyroscope_noise_density;
  imu_noise_.accel_noise_density = imu.accelerometer_noise_density;
  gyro_random_walk_ = imu.gyroscope_random_walk;
  accel_random_walk_ = imu.accelerometer_random_walk;
  const SE3 T_cam_body = Inverse(calibration.camera_calibration.T_body_cam);
  T_cam_imu_ = T_cam_body * imu.T_body_imu;
  R_cam_body_ = T_cam_body.linear();
  p_cam_antenna_ = T_cam_body * calibration.gnss_calibration.p_body_antenna;
  g_world_ = Eigen::Vector3d(0.0, 0.0, -NormalGravityMagnitude(calibration.origin));
}

SlidingWindow::~SlidingWindow() = default;

void SlidingWindow::Clear() {
  states_.clear();
  factors_.clear();
  priors_.clear();
  chain_.reset();
  gated_since_ns_.reset();
}

void SlidingWindow::Reset(int64_t t_ns,
                          const SE3& T_map_cam,
                          const Eigen::Matrix<double, 9, 1>& motion,
                          const Eigen::Vector3d& rotation_sigma_rad,
                          const Eigen::Vector3d& position_sigma_m,
                          const Eigen::Matrix<double, 9, 1>& motion_sigma) {
  Clear();
  auto s = std::make_unique<State>();
  s->t_ns = t_ns;
  const Eigen::Quaterniond q(T_map_cam.linear());
  Quat(s->q) = q.normalized();
  Eigen::Map<Eigen::Vector3d>(s->p) = T_map_cam.translation();
  Eigen::Map<Eigen::Matrix<double, 9, 1>>(s->motion) = motion;
  factors_.push_back({std::make_shared<ceres::AutoDiffCostFunction<StatePriorFactor, 15, 4, 3, 9>>(
                          new StatePriorFactor(Quat(s->q), T_map_cam.translation(), motion,
                                               rotation_sigma_rad, position_sigma_m, motion_sigma)),
                      false,
                      {s->q, s->p, s->motion}});
  Quat(q_world_map_) = Eigen::Quaterniond::Identity();
  Eigen::Map<Eigen::Vector3d>(p_world_map_).setZero();
  factors_.push_back(
      {std::make_shared<ceres::AutoDiffCostFunction<StatePriorFactor, 6, 4, 3>>(
           new StatePriorFactor(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(),
                                Eigen::Matrix<double, 9, 1>::Zero(),
                                Eigen::Vector3d::Constant(options_.georeference_sigma_rad),
                                Eigen::Vector3d::Constant(options_.georeference_sigma_m),
                                Eigen::Matrix<double, 9, 1>::Ones())),
       false,
       {q_world_map_, p_world_map_}});
  AddNonholonomic(s.get());
  states_.push_back(std::move(s));
}

void SlidingWindow::AddNonholonomic(State* s) {
  if (options_.nonholonomic_sigma_mps <= 0.0) return;
  factors_.push_back({std::shared_ptr<ceres::CostFunction>(
                          NonholonomicFactor::Create(R_cam_body_, options_.nonholonomic_sigma_mps)),
                      false,
                      {s->q, s->motion}});
}

Result<WindowEstimate> SlidingWindow::Predict(const std::vector<ImuMeasurement>& imu,
                                              int64_t t_ns) const {
  SEMROAD_CHECK(initialized()) << "Predict before Reset";
  const State& s = *states_.back();
  WindowEstimate e = Newest();
  if (t_ns == s.t_ns) return e;
  const Eigen::Map<const Eigen::Matrix<double, 9, 1>> motion(s.motion);
  const Result<ImuPreintegration> pre =
      PreintegrateImu(imu, s.t_ns, t_ns, motion.segment<3>(3), motion.segment<3>(6), imu_noise_);
  if (!pre.ok()) return pre.error();
  // Forster Eq. 33 on the IMU frame, then back to the camera.
  const SE3 T_map_imu = e.T_map_cam * T_cam_imu_;
  const Eigen::Matrix3d R = T_map_imu.linear();
  const Eigen::Vector3d v = motion.head<3>();
  const double dt = pre->dt_s();
  SE3 T_next = SE3::Identity();
  T_next.linear() = R * pre->delta_R();
  T_next.translation() =
      T_map_imu.translation() + v * dt + 0.5 * g_world_ * dt * dt + R * pre->delta_p();
  e.t_ns = t_ns;
  e.T_map_cam = T_next * Inverse(T_cam_imu_);
  e.motion.head<3>() = v + g_world_ * dt + R * pre->delta_v();
  return e;
}

WindowEstimate SlidingWindow::Newest() const {
  SEMROAD_CHECK(initialized()) << "Newest before Reset";
  const State& s = *states_.back();
  WindowEstimate e;
  e.t_ns = s.t_ns;
  e.T_map_cam = MakeSE3(Quat(s.q).normalized(), Eigen::Map<const Eigen::Vector3d>(s.p));
  e.T_world_map =
      MakeSE3(Quat(q_world_map_).normalized(), Eigen::Map<const Eigen::Vector3d>(p_world_map_));
  e.motion = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(s.motion);
  return e;
}

std::vector<std::pair<int64_t, SE3>> SlidingWindow::Poses() const {
  std::vector<std::pair<int64_t, SE3>> out;
  for (const auto& s : states_)
    out.emplace_back(s->t_ns,
                     MakeSE3(Quat(s->q).normalized(), Eigen::Map<const Eigen::Vector3d>(s->p)));
  return out;
}

double SlidingWindow::GatedSeconds(int64_t t_ns) const {
  return gated_since_ns_ ? SecondsFromNs(t_ns - *gated_since_ns_) : 0.0;
}

Eigen::Vector3d SlidingWindow::AntennaInWorld(const State& s) const {
  return semroad::AntennaInWorld(q_world_map_, p_world_map_, s.q, s.p, p_cam_antenna_);
}

void SlidingWindow::AddGps(const EnuFix& fix,
                           State* state,
                           double prediction_sigma_m,
                           WindowUpdate* update) {
  const Eigen::Vector3d e_b = AntennaInWorld(*state) - fix.p_world;
  const Eigen::Matrix3d white =
      Eigen::Matrix3d::Identity() * options_.gps_white_sigma_m * options_.gps_white_sigma_m;
  const Eigen::Matrix3d spread =
      Eigen::Matrix3d::Identity() * prediction_sigma_m * prediction_sigma_m;
  const bool in_window = chain_ && std::any_of(states_.begin(), states_.end(), [&](const auto& s) {
                           return s.get() == chain_->state;
                         });
  const bool chained = in_window && chain_->state != state &&
                       SecondsFromNs(fix.t_ns - chain_->t_ns) <= options_.max_chain_gap_s;
  Eigen::Vector3d innovation = e_b;
  Eigen::Matrix3d covariance = fix.covariance_m2;
  double phi = 0.0;
  if (chained) {
    phi = std::exp(-SecondsFromNs(fix.t_ns - chain_->t_ns) / options_.gps_tau_s);
    const Eigen::Vector3d e_a = AntennaInWorld(*chain_->state) - chain_->p_world_fix;
    innovation = e_b - phi * e_a;
    covariance = (1.0 - phi * phi) * fix.covariance_m2 + (1.0 + phi * phi) * white;
  }
  const double chi2 = innovation.dot((covariance + spread).inverse() * innovation);
  if (!(chi2 <= options_.gps_gate_chi2)) {
    ++update->gps_gated;
    if (!gated_since_ns_) gated_since_ns_ = fix.t_ns;
    return;
  }
  gated_since_ns_.reset();
  ++update->gps_used;
  if (chained) {
    State* a = const_cast<State*>(chain_->state);
    factors_.push_back({std::shared_ptr<ceres::CostFunction>(MapGnssChainFactor::Create(
                            chain_->p_world_fix, fix.p_world, covariance, phi, p_cam_antenna_)),
                        false,
                        {q_world_map_, p_world_map_, a->q, a->p, state->q, state->p}});
  } else {
    factors_.push_back({std::shared_ptr<ceres::CostFunction>(
                            MapGnssFactor::Create(fix.p_world, fix.covariance_m2, p_cam_antenna_)),
                        false,
                        {q_world_map_, p_world_map_, state->q, state->p}});
  }
  chain_ = ChainLink{fix.t_ns, fix.p_world, state};
}

Result<WindowUpdate> SlidingWindow::AddFrame(int64_t t_ns,
                                             const std::vector<ImuMeasurement>& imu,
                                             const std::vector<EnuFix>& fixes,
                                             double prediction_sigma_m,
                                             const FrameObservations& observations) {
  SEMROAD_CHECK(initialized()) << "AddFrame before Reset";
  const auto start = std::chrono::steady_clock::now();
  WindowUpdate update;
  State* previous = states_.back().get();
  State* s = previous;
  if (t_ns != previous->t_ns) {
    const Result<WindowEstimate> predicted = Predict(imu, t_ns);
    if (!predicted.ok()) return predicted.error();
    auto next = std::make_unique<State>();
    next->t_ns = t_ns;
    Quat(next->q) = Eigen::Quaterniond(predicted->T_map_cam.linear()).normalized();
    Eigen::Map<Eigen::Vector3d>(next->p) = predicted->T_map_cam.translation();
    Eigen::Map<Eigen::Matrix<double, 9, 1>>(next->motion) = predicted->motion;
    const Eigen::Map<const Eigen::Matrix<double, 9, 1>> m(previous->motion);
    const Result<ImuPreintegration> pre =
        PreintegrateImu(imu, previous->t_ns, t_ns, m.segment<3>(3), m.segment<3>(6), imu_noise_);
    if (!pre.ok()) return pre.error();
    s = next.get();
    factors_.push_back(
        {std::shared_ptr<ceres::CostFunction>(ImuFactor::Create(
             pre.value(), g_world_, T_cam_imu_, gyro_random_walk_, accel_random_walk_)),
         false,
         {previous->q, previous->p, previous->motion, s->q, s->p, s->motion}});
    AddNonholonomic(s);
    states_.push_back(std::move(next));
  }
  const Eigen::Vector3d v_world = Eigen::Map<const Eigen::Vector3d>(s->motion);
  for (EnuFix fix : fixes) {
    // Carried to the state's time along the predicted velocity (the antenna's, to a few mm).
    fix.p_world += v_world * SecondsFromNs(t_ns - fix.t_ns);
    AddGps(fix, s, prediction_sigma_m, &update);
  }
  const size_t first_new = factors_.size();
  for (const MapPointObservation& o : observations.points) {
    factors_.push_back({std::shared_ptr<ceres::CostFunction>(
                            MapPointFactor::Create(o.p_map, o.pixel, o.sigma_px, camera_)),
                        true,
                        {s->q, s->p}});
  }
  for (const MapSplineObservation& o : observations.spline_samples) {
    factors_.push_back({std::shared_ptr<ceres::CostFunction>(MapSplineFactor::Create(
                            o.control, o.tension, o.pixel, o.sigma_px, camera_)),
                        true,
                        {s->q, s->p},
                        true});
  }
  if (const Status solved = Solve(&update); !solved.ok()) return solved.error();
  // The frame's own map observations judged at the solution.
  const size_t before = factors_.size();
  factors_.erase(
      std::remove_if(factors_.begin() + first_new, factors_.end(),
                     [&](const Factor& f) {
                       if (!f.spline) return false;
                       const char* mode = std::getenv("SEMROAD_DROP");
                       if (mode && std::string(mode) == "splines" && f.cost->num_residuals() != 1)
                         return false;
                       if (mode && std::string(mode) == "points" && f.cost->num_residuals() == 1)
                         return false;
                       std::vector<double> r(f.cost->num_residuals());
                       std::vector<const double*> values(f.blocks.begin(), f.blocks.end());
                       return !f.cost->Evaluate(values.data(), r.data(), nullptr) ||
                              Eigen::Map<Eigen::VectorXd>(r.data(), r.size()).norm() >
                                  options_.outlier_sigma;
                     }),
      factors_.end());
  update.outliers = static_cast<int>(before - factors_.size());
  if (update.outliers > 0) {
    if (const Status solved = Solve(&update); !solved.ok()) return solved.error();
  }
  if (static_cast<int>(states_.size()) > options_.size) MarginalizeOldest();
  update.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return update;
}

Status SlidingWindow::Solve(WindowUpdate* update) {
  // A map point the states have moved behind a camera cannot be evaluated: its factor goes.
  factors_.erase(std::remove_if(factors_.begin(), factors_.end(),
                                [](const Factor& f) {
                                  if (!f.robust) return false;
                                  std::vector<double> r(f.cost->num_residuals());
                                  std::vector<const double*> values(f.blocks.begin(),
                                                                    f.blocks.end());
                                  return !f.cost->Evaluate(values.data(), r.data(), nullptr);
                                }),
                 factors_.end());
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (const Factor& f : factors_)
    problem.AddResidualBlock(f.cost.get(), f.robust ? loss_.get() : nullptr, f.blocks);
  for (const auto& prior : priors_) problem.AddResidualBlock(prior.get(), nullptr, prior->blocks());
  for (const auto& s : states_)
    if (problem.HasParameterBlock(s->q)) problem.SetManifold(s->q, quaternion_.get());
  problem.SetManifold(q_world_map_, quaternion_.get());
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_SCHUR;
  options.max_num_iterations = options_.max_iterations;
  // The IMU factors tie neighbouring states to a fraction of a millimetre while the map and the
  // GPS move them together by centimetres to metres: a condition number near 1e10. The
  // Levenberg-Marquardt damping must start far below that, or its steps crawl.
  options.initial_trust_region_radius = 1e12;
  options.max_trust_region_radius = 1e16;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (summary.termination_type == ceres::FAILURE)
    return Error{"sliding window: " + summary.message};
  update->iterations = static_cast<int>(summary.iterations.size());
  return OkStatus();
}

void SlidingWindow::MarginalizeOldest() {
  State* oldest = states_.front().get();
  std::set<double*> leaving = {oldest->q, oldest->p, oldest->motion};
  std::vector<LinearizedFactorInput> inputs;
  std::vector<Factor> kept;
  for (Factor& f : factors_) {
    const bool touches = std::any_of(f.blocks.begin(), f.blocks.end(),
                                     [&](double* b) { return leaving.count(b) > 0; });
    if (!touches) {
      kept.push_back(std::move(f));
      continue;
    }
    inputs.push_back({f.cost.get(), f.robust ? loss_.get() : nullptr, f.blocks});
  }
  std::vector<std::shared_ptr<MarginalizationPrior>> kept_priors;
  std::vector<std::shared_ptr<MarginalizationPrior>> used_priors;
  for (auto& prior : priors_) {
    const bool touches = std::any_of(prior->blocks().begin(), prior->blocks().end(),
                                     [&](double* b) { return leaving.count(b) > 0; });
    if (touches) {
      inputs.push_back({prior.get(), nullptr, prior->blocks()});
      used_priors.push_back(prior);
    } else {
      kept_priors.push_back(prior);
    }
  }
  std::map<const double*, const ceres::Manifold*> manifolds;
  std::map<const double*, int> sizes;
  for (const auto& s : states_) {
    manifolds[s->q] = quaternion_.get();
    sizes[s->q] = 4;
    sizes[s->p] = 3;
    sizes[s->motion] = 9;
  }
  manifolds[q_world_map_] = quaternion_.get();
  sizes[q_world_map_] = 4;
  sizes[p_world_map_] = 3;
  std::shared_ptr<MarginalizationPrior> prior = Marginalize(inputs, leaving, manifolds, sizes);
  // The factors linearized into the prior are released only now: their costs were in use.
  factors_ = std::move(kept);
  priors_ = std::move(kept_priors);
  if (!prior->empty()) priors_.push_back(prior);
  if (chain_ && chain_->state == oldest) chain_.reset();
  states_.pop_front();
}

}  // namespace semroad
