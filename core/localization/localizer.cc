#include "core/localization/localizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/common/check.h"
#include "core/common/clock.h"

namespace semroad {
namespace {

// IMU samples older than this behind the newest are dropped (the window needs the last frame
// interval; a camera dropout of a few seconds still finds its samples).
constexpr double kImuKeepS = 10.0;

// The spread of a window_s mean of a first-order Gauss-Markov process over its own spread.
double GaussMarkovMeanSpread(double window_s, double tau_s) {
  const double x = window_s / tau_s;
  return std::sqrt(2.0 / x * (1.0 - (1.0 - std::exp(-x)) / x));
}

}  // namespace

const char* LocalizerStateName(LocalizerState s) {
  switch (s) {
    case LocalizerState::kUninitialized:
      return "uninitialized";
    case LocalizerState::kLocalSearch:
      return "local_search";
    case LocalizerState::kLooseTracking:
      return "loose_tracking";
    case LocalizerState::kTightTracking:
      return "tight_tracking";
  }
  return "?";
}

bool IsTracking(LocalizerState s) {
  return s == LocalizerState::kLooseTracking || s == LocalizerState::kTightTracking;
}

std::string LocalizerOptions::Check() const {
  if (const std::string m = matcher.Check(); !m.empty()) return "matcher: " + m;
  if (const std::string w = window.Check(); !w.empty()) return "window: " + w;
  if (!(tight_gate_px > 0.0 && loose_gate_px >= tight_gate_px))
    return "expected 0 < tight_gate_px <= loose_gate_px";
  if (!(tight_point_gate_px > 0.0 && loose_point_gate_px >= tight_point_gate_px))
    return "expected 0 < tight_point_gate_px <= loose_point_gate_px";
  if (search_frames < 1) return "search_frames must be >= 1";
  if (search_every_frames < 1 || search_every_frames > search_frames)
    return "search_every_frames must be in [1, search_frames]";
  if (min_stable_associations < 1 || min_stable_points < 0 || frames_to_tighten < 1 ||
      frames_to_loosen < 1 || max_unstable_frames < frames_to_loosen)
    return "stability counts must be >= 1";
  if (!(settled_m > 0.0)) return "settled_m must be > 0";
  if (!(gps_start_min_distance_m > 0.0 && gps_start_max_s > 0.0)) return "GPS start settings";
  if (!(max_fix_age_s > 0.0 && max_fix_lag_s > 0.0 && gps_restart_after_gated_s > 0.0))
    return "GPS ages must be > 0";
  if (!(gps_mean_window_s > 0.0 && gps_mean_restart_sigma > 0.0))
    return "gps_mean_window_s and gps_mean_restart_sigma must be > 0";
  return "";
}

Localizer::Localizer(SemanticMap map, const Dataset& calibration, const LocalizerOptions& options)
    : Localizer(std::make_unique<MapMatcher>(
                    std::move(map), calibration.camera_calibration.camera, options.matcher),
                calibration,
                options) {}

Localizer::Localizer(std::unique_ptr<LocalizationMap> map,
                     const Dataset& calibration,
                     const LocalizerOptions& options)
    : options_(options),
      map_(std::move(map)),
      window_(calibration, options.window),
      T_cam_body_(Inverse(calibration.camera_calibration.T_body_cam)),
      T_cam_imu_(T_cam_body_ * calibration.imu_calibration.T_body_imu) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  T_body_antenna_.translation() = calibration.gnss_calibration.p_body_antenna;
}

void Localizer::AddImu(const ImuMeasurement& m) {
  imu_.push_back(m);
  // Trimmed in bulk, so the copy is paid once per few thousand samples.
  if (imu_.size() > 8192) {
    const int64_t keep_from = m.t_ns - static_cast<int64_t>(kImuKeepS * 1e9);
    imu_.erase(imu_.begin(),
               std::lower_bound(imu_.begin(), imu_.end(), keep_from,
                                [](const ImuMeasurement& a, int64_t t) { return a.t_ns < t; }));
  }
}

void Localizer::AddFix(const EnuFix& fix) { fixes_.push_back(fix); }

void Localizer::Restart() {
  window_.Clear();
  recent_.clear();
  state_ = LocalizerState::kUninitialized;
  last_tracked_ns_ = -1;
  stable_run_ = unstable_run_ = settled_run_ = frames_to_search_ = failed_searches_ = 0;
  next_fix_ = fixes_.size();
  along_residuals_.clear();
}

double Localizer::SigmasFromFix(const WindowEstimate& e,
                                const Eigen::Vector3d& p_world_fix,
                                const Eigen::Matrix3d& covariance_m2) const {
  const Eigen::Vector3d antenna =
      e.T_world_map * e.T_map_cam * T_cam_body_ * T_body_antenna_.translation();
  const Eigen::Vector3d d = antenna - p_world_fix;
  return std::sqrt(d.dot(covariance_m2.inverse() * d));
}

bool Localizer::FarFromNewFix(int64_t t_ns) const {
  if (next_fix_ >= fixes_.size() || fixes_.back().t_ns > t_ns) return false;
  const EnuFix& fix = fixes_.back();
  const Result<WindowEstimate> predicted = window_.Predict(imu_, t_ns);
  if (!predicted.ok()) return false;
  return SigmasFromFix(*predicted, fix.p_world, fix.covariance_m2) > options_.gps_restart_sigma;
}

std::optional<std::pair<double, double>> Localizer::AlongRoadResidual(
    const WindowEstimate& e,
    int64_t t_ns,
    const Eigen::Vector3d& p_world_fix,
    const Eigen::Matrix3d& covariance_m2) {
  // In the map's frame, not through T_M: T_M absorbs the receiver's slow error, and with it
  // some of an offset pose's. The map is georeferenced, so the fixes' mean belongs there.
  const Eigen::Vector3d velocity = e.motion.head<3>();
  if (velocity.head<2>().norm() < options_.backward_speed_mps) return std::nullopt;
  const Eigen::Vector3d u = Eigen::Vector3d(velocity.x(), velocity.y(), 0.0).normalized();
  const Eigen::Vector3d antenna = e.T_map_cam * T_cam_body_ * T_body_antenna_.translation();
  along_residuals_.push_back({t_ns, u.dot(p_world_fix - antenna), u.dot(covariance_m2 * u)});
  const int64_t window_ns = static_cast<int64_t>(options_.gps_mean_window_s * 1e9);
  while (along_residuals_.front().t_ns < t_ns - window_ns) along_residuals_.pop_front();
  // Full once its first fix is about a window old (the receiver's 1 Hz leaves a second's gap).
  if (along_residuals_.front().t_ns > t_ns - window_ns + static_cast<int64_t>(2e9))
    return std::nullopt;
  double sum = 0.0, variance = 0.0;
  for (const AlongResidual& r : along_residuals_) {
    sum += r.m;
    variance += r.variance_m2;
  }
  const double n = static_cast<double>(along_residuals_.size());
  const double mean = sum / n;
  const double spread = std::sqrt(variance / n) * GaussMarkovMeanSpread(options_.gps_mean_window_s,
                                                                        options_.window.gps_tau_s);
  return std::make_pair(std::abs(mean) / spread, mean);
}

std::optional<Eigen::Vector3d> Localizer::RoadHeading(const Eigen::Vector3d& p_world,
                                                      const Eigen::Vector3d& track,
                                                      double max_angle_rad) const {
  std::optional<Eigen::Vector3d> best;
  double best_distance = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d along =
      track.head<2>().norm() > 0.0 ? track.head<2>().normalized() : Eigen::Vector2d(1.0, 0.0);
  for (int o : map_->ObserversNear(p_world)) {
    const MapObserver& observer = map_->observers()[o];
    const double angle = observer.rotvec_world_cam.norm();
    const Eigen::Matrix3d R =
        angle > 0.0 ? Eigen::AngleAxisd(angle, observer.rotvec_world_cam / angle).toRotationMatrix()
                    : Eigen::Matrix3d::Identity();
    const Eigen::Vector2d forward = R.col(2).head<2>();  // the optical axis, horizontal
    if (forward.norm() < 0.5) continue;
    const double distance = (observer.p_world_cam - p_world).head<2>().norm();
    if (std::acos(std::clamp(forward.normalized().dot(along), -1.0, 1.0)) <= max_angle_rad &&
        distance < best_distance) {
      best_distance = distance;
      best = Eigen::Vector3d(forward.x(), forward.y(), 0.0).normalized();
    }
  }
  return best;
}

bool Localizer::StartFromGps(int64_t t_ns) {
  if (fixes_.empty() || SecondsFromNs(t_ns - fixes_.back().t_ns) > options_.max_fix_age_s)
    return false;
  const EnuFix& last = fixes_.back();
  for (size_t i = fixes_.size() - 1; i-- > 0;) {
    const EnuFix& before = fixes_[i];
    const double dt = SecondsFromNs(last.t_ns - before.t_ns);
    if (dt > options_.gps_start_max_s) break;
    const Eigen::Vector3d d = last.p_world - before.p_world;
    const double moved = d.head<2>().norm();
    // Standing (or nearly) at a first start: the fixes' scatter says nothing of the heading, the
    // road's does; the mapping drive's way along it, until the car moves (a car facing the
    // other way is then seen driving backward, and starts again). A restart waits for the car to
    // move: stopped at a junction, the nearest observer can be on the crossing road.
    const bool standing = !window_.initialized() && moved < options_.gps_standing_distance_m &&
                          i + 1 == fixes_.size() - 1 && dt >= options_.gps_standing_min_s;
    if (!standing && moved < options_.gps_start_map_distance_m) continue;
    const std::optional<Eigen::Vector3d> road =
        RoadHeading(last.p_world, d, standing ? M_PI : options_.map_heading_max_rad);
    if (!road && (standing || moved < options_.gps_start_min_distance_m)) continue;
    const Eigen::Vector3d v = d / dt;
    SE3 T_world_body = SE3::Identity();
    T_world_body.linear() = BodyAlong(road ? *road : v);
    const SE3 T_world_antenna0 = T_world_body * T_body_antenna_;
    T_world_body.translation() =
        last.p_world + v * SecondsFromNs(t_ns - last.t_ns) - (T_world_antenna0.translation());
    Eigen::Matrix<double, 9, 1> motion = Eigen::Matrix<double, 9, 1>::Zero();
    motion.head<3>() = v;
    Eigen::Matrix<double, 9, 1> motion_sigma;
    motion_sigma << Eigen::Vector3d::Constant(options_.gps_start_velocity_sigma_mps),
        Eigen::Vector3d::Constant(options_.gyro_bias_sigma_rad_s),
        Eigen::Vector3d::Constant(options_.accel_bias_sigma_mps2);
    Eigen::Vector3d position_sigma = last.covariance_m2.diagonal().cwiseSqrt();
    // The map frame is the world's at a start (T_M the identity).
    SE3 T_map_cam = T_world_body * Inverse(T_cam_body_);
    if (const std::optional<double> h = map_->CameraHeightNear(T_map_cam.translation())) {
      T_map_cam.translation().z() = *h;
      position_sigma.z() = std::min(position_sigma.z(), options_.map_height_sigma_m);
    }
    window_.Reset(
        t_ns, T_map_cam, motion,
        Eigen::Vector3d(options_.gps_start_tilt_sigma_rad, options_.gps_start_tilt_sigma_rad,
                        road ? options_.map_heading_sigma_rad : options_.gps_start_yaw_sigma_rad),
        position_sigma, motion_sigma);
    recent_.clear();
    next_fix_ = fixes_.size();  // these fixes are in the start's prior
    return true;
  }
  return false;
}

bool Localizer::LanesAgree(const FrameDetections& detections, const SE3& T_map_cam) const {
  // A map without lanes (a point map, the box objects alone) cannot check them.
  if (static_cast<int>(detections.lanes.size()) < options_.lanes_to_check ||
      map_->spline_count() == 0)
    return true;
  return map_->Track(detections, T_map_cam, TightGates()).lane_detections > 0;
}

bool Localizer::DrivingBackward(const WindowEstimate& e) const {
  const Eigen::Vector3d forward = (e.T_map_cam * Inverse(T_cam_body_)).linear().col(0);
  return forward.dot(e.motion.head<3>()) < -options_.backward_speed_mps;
}

namespace {

// A frame can pass through several states (started, searched, found): it keeps every reason.
void Note(const std::string& text, LocalizedFrame* out) {
  out->reason = out->reason.empty() ? text : out->reason + "; " + text;
}

}  // namespace

void Localizer::SetState(LocalizerState s, const std::string& reason, LocalizedFrame* out) {
  Note(reason, out);
  if (s != state_) {
    out->transition = true;
    stable_run_ = unstable_run_ = 0;
  }
  state_ = s;
  out->state = s;
}

LocalSearchResult Localizer::Search(const FrameDetections& detections,
                                    const SE3& T_map_cam,
                                    const std::vector<int>& observers) {
  // Only frames the window still holds have a pose relative to this one.
  const std::vector<std::pair<int64_t, SE3>> poses = window_.Poses();
  std::vector<SearchView> views;
  for (const auto& [t, d] : recent_) {
    const auto it = std::find_if(poses.begin(), poses.end(),
                                 [t = t](const auto& pose) { return pose.first == t; });
    if (it != poses.end()) views.push_back({&d, it->second});
  }
  views.push_back({&detections, T_map_cam});
  if (static_cast<int>(views.size()) > options_.search_frames)
    views.erase(views.begin(), views.end() - options_.search_frames);
  // The car is on the mapped road: the views rise or sink together to its height.
  if (const std::optional<double> h = map_->CameraHeightNear(T_map_cam.translation()))
    for (SearchView& v : views) v.T_map_cam.translation().z() += *h - T_map_cam.translation().z();
  return map_->LocalSearch(views, observers);
}

Result<LocalizedFrame> Localizer::ProcessFrame(int64_t t_ns, const FrameDetections& detections) {
  LocalizedFrame out;
  out.t_ns = t_ns;
  out.state = state_;
  if (!window_.initialized()) {
    if (!StartFromGps(t_ns)) {
      SetState(LocalizerState::kUninitialized, "waiting for GPS fixes that give a heading", &out);
      return out;
    }
    out.transition = true;
    SetState(LocalizerState::kUninitialized, "started from the GPS", &out);
  } else if (!IsTracking(state_) &&
             (window_.GatedSeconds(t_ns) > options_.gps_restart_after_gated_s ||
              FarFromNewFix(t_ns) || DrivingBackward(window_.Newest()))) {
    if (StartFromGps(t_ns)) {
      last_tracked_ns_ = -1;
      out.transition = true;
      SetState(LocalizerState::kUninitialized,
               "off the map the GPS disagrees with the pose: restarted from it", &out);
    }
  }
  // The fixes since the last frame, without those a dropout left too old.
  std::vector<EnuFix> fixes;
  for (; next_fix_ < fixes_.size() && fixes_[next_fix_].t_ns <= t_ns; ++next_fix_)
    if (SecondsFromNs(t_ns - fixes_[next_fix_].t_ns) <= options_.max_fix_lag_s)
      fixes.push_back(fixes_[next_fix_]);
  const Result<WindowEstimate> predicted = window_.Predict(imu_, t_ns);
  if (!predicted.ok())
    return Error{"frame at " + std::to_string(t_ns) + " ns: " + predicted.error().message};

  FrameObservations observations;
  MapMatches matches;
  std::optional<std::string> stable;  // a stable frame of tracking: its associations
  const auto query_start = std::chrono::steady_clock::now();
  if (!IsTracking(state_)) {
    // The GPS fix selects the observers (Sec. II-I): the newest, if recent.
    const bool fresh =
        !fixes_.empty() && SecondsFromNs(t_ns - fixes_.back().t_ns) <= options_.max_fix_age_s;
    const Eigen::Vector3d fix_in_map =
        fresh ? predicted->T_world_map.inverse() * fixes_.back().p_world
              : predicted->T_map_cam.translation();
    const std::vector<int> observers = map_->ObserversNear(fix_in_map);
    out.map_query_s = SecondsSince(query_start);
    if (observers.empty()) {
      SetState(LocalizerState::kUninitialized,
               "no map observers within " +
                   std::to_string(static_cast<int>(options_.matcher.observer_radius_m)) +
                   " m of the " + (fresh ? "GPS fix" : "GPS-inertial pose"),
               &out);
    } else {
      if (state_ != LocalizerState::kLocalSearch)
        SetState(LocalizerState::kLocalSearch,
                 std::to_string(observers.size()) + " map observers near the GPS fix", &out);
      const auto search_start = std::chrono::steady_clock::now();
      const bool recent =
          last_tracked_ns_ >= 0 && SecondsFromNs(t_ns - last_tracked_ns_) <= options_.reacquire_s;
      MapMatches reacquired;
      if (recent) reacquired = map_->Track(detections, predicted->T_map_cam, LooseGates());
      const bool reacquire = recent && reacquired.Count() >= options_.min_stable_associations;
      const bool due = !reacquire && frames_to_search_ <= 0;
      const LocalSearchResult search =
          due ? Search(detections, predicted->T_map_cam, observers) : LocalSearchResult{};
      if (due) {
        // A full pool of frames searched in vain: from then on every few frames.
        frames_to_search_ =
            ++failed_searches_ >= options_.search_frames ? options_.search_every_frames - 1 : 0;
      } else if (!reacquire) {
        --frames_to_search_;
      }
      out.searched = due;
      if (due || recent) out.local_search_s = SecondsSince(search_start);
      if (reacquire) {
        matches = std::move(reacquired);
        SetState(LocalizerState::kLooseTracking,
                 "reacquired by projection: " + std::to_string(matches.Count()) + " associations",
                 &out);
      } else if (search.found && !LanesAgree(detections, search.T_map_cam)) {
        Note("local search: the pose's lane lines miss every detected one", &out);
      } else if (search.found) {
        Eigen::Matrix<double, 9, 1> motion = predicted->motion, motion_sigma;
        motion_sigma << Eigen::Vector3d::Constant(options_.velocity_sigma_mps),
            Eigen::Vector3d::Constant(options_.gyro_bias_sigma_rad_s),
            Eigen::Vector3d::Constant(options_.accel_bias_sigma_mps2);
        // The velocity turns with the pose the search found.
        motion.head<3>() = search.T_map_cam.linear() * predicted->T_map_cam.linear().transpose() *
                           predicted->motion.head<3>();
        along_residuals_.clear();  // a new lock is judged by its own fixes
        window_.Reset(t_ns, search.T_map_cam, motion,
                      Eigen::Vector3d::Constant(options_.search_rotation_sigma_rad),
                      Eigen::Vector3d::Constant(options_.search_position_sigma_m), motion_sigma);
        matches = search.matches;
        SetState(LocalizerState::kLooseTracking,
                 "local search: " + std::to_string(search.inliers) + " inliers from " +
                     std::to_string(search.entities) + " entities",
                 &out);
      } else if (due) {
        Note("local search: " + search.reason, &out);
      }
    }
  } else {
    const std::vector<int> observers = map_->ObserversNear(predicted->T_map_cam.translation());
    if (observers.empty()) {
      out.map_query_s = SecondsSince(query_start);
      SetState(LocalizerState::kUninitialized, "left the map: no observers near the pose", &out);
    } else {
      const bool tight = state_ == LocalizerState::kTightTracking;
      matches = map_->Track(detections, predicted->T_map_cam, tight ? TightGates() : LooseGates());
      out.map_query_s = SecondsSince(query_start);
      const int n = matches.Count();
      const int points = static_cast<int>(matches.landmarks.size());
      const std::string count = std::to_string(n) + " associations";
      if (n >= options_.min_stable_associations && points >= options_.min_stable_points) {
        unstable_run_ = 0;
        ++stable_run_;
        stable = count;  // tight or not once the update shows whether the pose has settled
      } else {
        stable_run_ = 0;
        ++unstable_run_;
        if (unstable_run_ > options_.max_unstable_frames) {
          SetState(LocalizerState::kLocalSearch,
                   "lost: fewer than " + std::to_string(options_.min_stable_associations) +
                       " associations for " + std::to_string(unstable_run_) + " frames",
                   &out);
          matches = MapMatches{};  // a lost track's few matches are not trusted
        } else if (tight && unstable_run_ >= options_.frames_to_loosen) {
          const int run = unstable_run_;
          SetState(LocalizerState::kLooseTracking, "unstable: " + count, &out);
          unstable_run_ = run;
        } else {
          Note("unstable: " + count, &out);
        }
      }
    }
  }
  const Result<WindowUpdate> update = window_.AddFrame(
      t_ns, imu_, fixes, IsTracking(state_) ? options_.tracking_sigma_m : options_.off_map_sigma_m,
      matches.observations);
  if (!update.ok())
    return Error{"frame at " + std::to_string(t_ns) + " ns: " + update.error().message};
  out.optimization_s = update->seconds;
  out.gps_used = update->gps_used;
  out.gps_gated = update->gps_gated;
  for (int c = 0; c < kNumSemanticClasses; ++c) out.points_by_class[c] = matches.points_by_class[c];
  out.feature_points = matches.feature_points;
  out.lane_detections = matches.lane_detections;
  out.spline_samples = static_cast<int>(matches.observations.spline_samples.size());
  for (size_t i = 0; i < matches.landmarks.size(); ++i)
    out.point_associations.push_back({matches.landmarks[i], matches.observations.points[i].pixel});
  out.associations = matches.Count();
  out.ambiguous = matches.ambiguous;
  WindowEstimate now = window_.Newest();
  out.point_sigmas = map_->MedianPointSigmas(matches.observations.points, now.T_map_cam);
  if (IsTracking(state_) && update->gps_used > 0 && update->gps_gated == 0) {
    // The gate weighs a fix's error against the last one's (the receiver's error wanders): a
    // pose drifting along the road a metre a second passes it. Its distance from the fix does
    // not: beyond the receiver's own spread the pose, not the fix, is off.
    const EnuFix& fix = fixes.back();
    const Eigen::Vector3d p_fix = fix.p_world + (now.T_world_map.linear() * now.motion.head<3>()) *
                                                    SecondsFromNs(t_ns - fix.t_ns);
    const double sigmas = SigmasFromFix(now, p_fix, fix.covariance_m2);
    const auto along = AlongRoadResidual(now, t_ns, p_fix, fix.covariance_m2);
    std::string reason;
    if (sigmas > options_.gps_restart_sigma) {
      reason = "lost: a fix the gate accepted lies " + std::to_string(static_cast<int>(sigmas)) +
               " sigma from the pose (drifted)";
    } else if (along && along->first > options_.gps_mean_restart_sigma) {
      char text[160];
      std::snprintf(text, sizeof(text),
                    "lost: the fixes of the last %.0f s lie %.1f m %s the pose along the road "
                    "(%.1f sigma of their mean)",
                    options_.gps_mean_window_s, std::abs(along->second),
                    along->second < 0.0 ? "behind" : "ahead of", along->first);
      reason = text;
    }
    if (!reason.empty()) {
      // Nothing of the drifted pose is worth reacquiring by projection: start over from the GPS.
      last_tracked_ns_ = -1;
      if (StartFromGps(t_ns)) {
        SetState(LocalizerState::kUninitialized, reason + "; restarted from the GPS", &out);
        now = window_.Newest();
      } else {
        SetState(LocalizerState::kLocalSearch, reason, &out);
      }
    }
  }
  if (IsTracking(state_)) {
    last_tracked_ns_ = t_ns;
    frames_to_search_ = failed_searches_ = 0;  // a lost track searches every frame again
  }
  out.correction_m = (now.T_map_cam.translation() - predicted->T_map_cam.translation()).norm();
  settled_run_ = out.correction_m < options_.settled_m ? settled_run_ + 1 : 0;
  if (stable && state_ == LocalizerState::kLooseTracking &&
      stable_run_ >= options_.frames_to_tighten && settled_run_ >= options_.frames_to_tighten) {
    SetState(LocalizerState::kTightTracking,
             "stable and settled for " + std::to_string(options_.frames_to_tighten) + " frames (" +
                 *stable + ")",
             &out);
  } else if (stable) {
    Note(*stable, &out);
  }
  recent_.emplace_back(t_ns, detections);
  while (static_cast<int>(recent_.size()) >= options_.search_frames) recent_.pop_front();
  out.has_pose = true;
  out.T_world_imu = now.T_map_cam * T_cam_imu_;
  return out;
}

}  // namespace semroad
