#pragma once

// Online localization on a map (Sec. II-I), semantic or conventional: the paper's state machine
// over a sliding window estimator. Causal: each frame is processed with the IMU samples and GPS
// fixes up to its time, and the pose it reports is the one the window has then.
//
//   uninitialized --(map observers within 30 m of the GPS fix)--> local search
//   local search --(PnP-RANSAC over the last second: >= 12 landmarks from >= 5 entities)-->
//                                                                       loose tracking
//   loose tracking --(stable, > 4 associations, and settled, for a few frames)--> tight tracking
//   tight tracking --(not stable)--> loose tracking --(unstable for a second)--> local search
//   any --(no map observers near the pose)--> uninitialized
//
// Off the map (uninitialized, local search) the window carries a GPS-inertial pose.

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/common/result.h"
#include "core/estimation/gnss_track.h"
#include "core/io/dataset.h"
#include "core/localization/map_matcher.h"
#include "core/localization/sliding_window.h"
#include "core/map/semantic_map.h"
#include "core/perception/detection.h"

namespace semroad {

enum class LocalizerState : int {
  kUninitialized = 0,
  kLocalSearch = 1,
  kLooseTracking = 2,
  kTightTracking = 3,
};
inline constexpr int kNumLocalizerStates = 4;
const char* LocalizerStateName(LocalizerState s);  // "uninitialized", "local_search", ...
bool IsTracking(LocalizerState s);

struct LocalizerOptions {
  MatcherOptions matcher;
  SlidingWindowOptions window;
  double tight_gate_px = 20.0;  // the paper's sigma2 for deep keypoints
  double loose_gate_px = 30.0;
  // A point map's corners: the paper's 3 px for classical points in tight tracking; loose
  // tracking, which the paper does without them, takes them within a wider gate.
  double tight_point_gate_px = 3.0;
  double loose_point_gate_px = 10.0;
  int min_stable_associations = 5;  // "stable with > 4 associations"
  // ...of which so many map points: lane lines alone do not hold the pose along the road.
  int min_stable_points = 2;
  int frames_to_tighten = 3;  // stable frames in loose tracking before tight...
  // ...and as many frames in a row whose update moved the pose by less than this from its IMU
  // prediction: a pose still converging onto the map (a local search's from far points, or
  // pulled back after a drift) is not tight yet. In tight tracking on town_loop 99 % of the
  // updates move it less than 0.045 m; converging from a metre off, 0.05-0.6 m a frame.
  double settled_m = 0.05;
  int frames_to_loosen = 2;  // unstable frames in tight tracking before loose
  // Unstable frames before tracking counts as lost: the IMU carries the pose within the loose
  // gate for seconds, and the image detector's recall leaves stretches of few associations.
  int max_unstable_frames = 30;
  // Lost this recently, the pose is still good enough to associate by projection: the local
  // search first tries the loose gate around it.
  double reacquire_s = 10.0;
  // A local search pools this many frames, the newest and those before it in the window (their
  // GPS-inertial poses relative to it hold to a decimetre over a second): one frame of the image
  // detector rarely holds 12 inliers from 5 entities.
  int search_frames = 10;
  // After that many searches in vain, one every this many frames: each frame is still in some
  // search's pool, and a map that never matches costs a third.
  int search_every_frames = 3;
  // A search's pose is refused when none of the frame's lane detections, this many or more,
  // meets a map lane line from it: the keypoints can agree on a pose degrees or a lane off.
  int lanes_to_check = 2;
  // Starting from GPS: two fixes this far apart within this long give the heading; or, where
  // the map has an observer near the fix heading within 45 deg of theirs, the road's heading
  // from it, as soon as the fixes are this far apart (a consumer fix scatters by 0.3 m).
  double gps_start_min_distance_m = 3.0;
  double gps_start_map_distance_m = 1.2;
  double map_heading_max_rad = 0.785;
  double gps_start_max_s = 3.0;
  // Two consecutive fixes this long apart and closer than this: the car stands (or creeps), and
  // starts at the map's nearest observer's heading.
  double gps_standing_distance_m = 1.5, gps_standing_min_s = 0.5;
  // Off the map, a pose this fast backward faces the wrong way (a standing start's heading).
  double backward_speed_mps = 1.0;
  double max_fix_age_s = 2.0;  // a fix older than this selects no observers
  // The pose's spread per axis, for the GPS gate: on the map, centimetres to decimetres; off
  // it, the GPS-inertial pose is as good as the consumer fixes that made it.
  double tracking_sigma_m = 0.3, off_map_sigma_m = 3.0;
  double max_fix_lag_s = 0.5;  // fixes older than this at a frame (a camera dropout) are dropped
  // Off the map, the GPS is all there is: refused this long, or this many sigma of the
  // receiver's own spread from the pose (the chained fixes only weigh the error's changes, so a
  // pose a lost track left metres off would stay there), it is believed again.
  double gps_restart_after_gated_s = 5.0;
  double gps_restart_sigma = 4.0;
  // A lock a dash period off along the road passes every single fix (2 m sigma) but not their
  // mean over a minute of tracking: the receiver's error wanders, but not metres one way for a
  // minute. Beyond this many sigmas of that mean (its Gauss-Markov spread), the pose is off.
  double gps_mean_window_s = 60.0;
  double gps_mean_restart_sigma = 3.5;
  // The start's uncertainty: from GPS (tilt, yaw; velocity) and from a local search.
  double gps_start_tilt_sigma_rad = 0.03, gps_start_yaw_sigma_rad = 0.1;
  double map_heading_sigma_rad = 0.05;  // a lane change or a curve between observers
  double gps_start_velocity_sigma_mps = 1.0;
  // A start's height from the map's nearest observer (the road's, a grade and a crossfall off)
  // rather than the consumer fix's (4 m sigma vertically).
  double map_height_sigma_m = 0.5;
  double search_rotation_sigma_rad = 0.02, search_position_sigma_m = 0.5;
  double velocity_sigma_mps = 0.5;
  double gyro_bias_sigma_rad_s = 0.0175, accel_bias_sigma_mps2 = 0.196;  // BMI088 turn-on
  std::string Check() const;
};

/// A detection's pixel associated with a map landmark (an index into the map's landmarks).
struct PointAssociation {
  int landmark = -1;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
};

/// What the localizer reports for one camera frame.
struct LocalizedFrame {
  int64_t t_ns = 0;
  LocalizerState state = LocalizerState::kUninitialized;
  std::string reason;                 // why the state is what it is (set on every frame)
  bool transition = false;            // the state changed at this frame
  bool has_pose = false;              // false before the GPS gave a start
  SE3 T_world_imu = SE3::Identity();  // the IMU's pose, world ENU (as the ground truth's)
  int points_by_class[kNumSemanticClasses] = {0};  // associated map points
  int feature_points = 0;                          // associated points of a point map
  int lane_detections = 0;                         // associated with a spline
  int spline_samples = 0;
  std::vector<PointAssociation> point_associations;  // the frame's, as the window weighed them
  int associations = 0;
  int ambiguous = 0;
  // The median reprojection error of the associated map points from the reported pose, in
  // their sigmas: how well the pose agrees with what it associated.
  std::optional<double> point_sigmas;
  double correction_m = 0.0;  // how far the window's update moved the pose from its prediction
  int gps_used = 0, gps_gated = 0;
  bool searched = false;  // a local search ran on this frame
  double map_query_s = 0.0, local_search_s = 0.0, optimization_s = 0.0;
};

class Localizer {
 public:
  /// `map` in the frame of the dataset's origin (MapInFrameOf), built with options.matcher.
  Localizer(std::unique_ptr<LocalizationMap> map,
            const Dataset& calibration,
            const LocalizerOptions& options = {});
  /// On a semantic map (MapMatcher).
  Localizer(SemanticMap map, const Dataset& calibration, const LocalizerOptions& options = {});

  void AddImu(const ImuMeasurement& m);
  void AddFix(const EnuFix& fix);
  /// The frame at t_ns (after every IMU sample and fix up to t_ns was added).
  Result<LocalizedFrame> ProcessFrame(int64_t t_ns, const FrameDetections& detections);
  /// Forgets every state (a restart fault): the next frames start from the GPS again.
  void Restart();

  const LocalizationMap& map() const { return *map_; }

 private:
  bool StartFromGps(int64_t t_ns);
  /// How many sigmas of the fix's covariance the estimate's antenna lies from it.
  double SigmasFromFix(const WindowEstimate& e,
                       const Eigen::Vector3d& p_world_fix,
                       const Eigen::Matrix3d& covariance_m2) const;
  /// The newest fix, not yet weighed, lies gps_restart_sigma from the predicted antenna.
  bool FarFromNewFix(int64_t t_ns) const;
  /// Adds a tracked frame's fix residual along the road; the mean residual's sigmas once
  /// gps_mean_window_s of them are in, with the mean in metres.
  std::optional<std::pair<double, double>> AlongRoadResidual(const WindowEstimate& e,
                                                             int64_t t_ns,
                                                             const Eigen::Vector3d& p_world_fix,
                                                             const Eigen::Matrix3d& covariance_m2);
  /// The road's heading at a GPS fix from the map's nearest observer heading within
  /// max_angle_rad of `track`.
  std::optional<Eigen::Vector3d> RoadHeading(const Eigen::Vector3d& p_world,
                                             const Eigen::Vector3d& track,
                                             double max_angle_rad) const;
  bool DrivingBackward(const WindowEstimate& e) const;
  /// A search's pose projects the map's lane lines onto at least one of the frame's detected
  /// ones (tight gate), where the frame has lanes_to_check or more and the map has lanes.
  bool LanesAgree(const FrameDetections& detections, const SE3& T_map_cam) const;
  TrackGates TightGates() const { return {options_.tight_gate_px, options_.tight_point_gate_px}; }
  TrackGates LooseGates() const { return {options_.loose_gate_px, options_.loose_point_gate_px}; }
  void SetState(LocalizerState s, const std::string& reason, LocalizedFrame* out);
  /// The local search over the frame and those before it that the window holds.
  LocalSearchResult Search(const FrameDetections& detections,
                           const SE3& T_map_cam,
                           const std::vector<int>& observers);

  LocalizerOptions options_;
  std::unique_ptr<LocalizationMap> map_;
  SlidingWindow window_;
  SE3 T_cam_body_, T_cam_imu_;
  SE3 T_body_antenna_ = SE3::Identity();
  std::vector<ImuMeasurement> imu_;
  std::vector<EnuFix> fixes_;                               // every fix so far
  std::deque<std::pair<int64_t, FrameDetections>> recent_;  // the frames before this one
  size_t next_fix_ = 0;                                     // the first not yet given to the window
  LocalizerState state_ = LocalizerState::kUninitialized;
  int stable_run_ = 0, unstable_run_ = 0;
  int frames_to_search_ = 0;      // frames until the next local search (0: this one)
  int failed_searches_ = 0;       // in a row, since the last tracked frame
  int64_t last_tracked_ns_ = -1;  // the last frame in tracking (-1: none since the start)
  int settled_run_ = 0;           // frames in a row whose update moved the pose less than settled_m
  struct AlongResidual {
    int64_t t_ns;
    double m, variance_m2;
  };
  std::deque<AlongResidual> along_residuals_;  // this lock's fixes, its last gps_mean_window_s
};

}  // namespace semroad
