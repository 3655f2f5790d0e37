#pragma once

// What the localizer asks of a map (Sec. II-I), whichever kind it is: the semantic map
// (map_matcher.h: class-and-index candidates, generalized PnP, Hungarian association) or the
// conventional point map (point_map_matcher.h: descriptor matching, PnP-RANSAC). Both answer
// with associations of the frame's pixels to fixed map points (and splines), which the sliding
// window weighs alike.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/common/semantic_class.h"
#include "core/geometry/pinhole_camera.h"
#include "core/geometry/se3.h"
#include "core/localization/sliding_window.h"
#include "core/map/observer_index.h"
#include "core/map/semantic_map.h"
#include "core/perception/detection.h"

namespace semroad {

struct MatcherOptions {
  double observer_radius_m = 30.0;  // the observers a GPS fix selects
  double max_range_m = 60.0;        // map entities further from the camera are not projected
  double min_depth_m = 1.0;
  // Local search: a candidate's projection from the prior pose (GPS and IMU, metres off) must
  // lie within this of the detection; each detection keeps its nearest few.
  double search_gate_px = 160.0;
  int search_candidates_per_keypoint = 4;
  double ransac_reprojection_px = 3.0;
  int ransac_iterations = 1000;
  int min_inliers = 12;  // the paper's acceptance
  int min_entities = 5;
  // Dash ends repeat along a line: a pose from them alone can be a dash period off along the
  // road, further than the GPS can tell. RANSAC samples only other landmarks (each pose is
  // another object's: a sign, a lamp, an arrow), and so many entities must be among the inliers.
  int min_other_entities = 1;
  // A PnP pose this far from the prior is a wrong solution: a consumer fix is within 3 sigma
  // (6 m) of the truth, and lamps and dashes repeat every 6 to 40 m along the road.
  double max_search_offset_m = 8.0;
  // Tracking: a match is rejected when another candidate lies within this ratio of its
  // distance (the paper's 4.0).
  double ambiguity_ratio = 4.0;
  int max_samples_per_lane = 8;  // spline observations a lane detection contributes
  double lane_step_m = 0.5;      // the projected curve's sampling
  // Point maps: a feature's nearest map descriptor is its match when the second nearest is
  // farther by 1 / this (Lowe's ratio test on the PCA descriptors).
  double descriptor_ratio = 0.8;
  // A point map's search: inliers among its corners' matches (each its own entity).
  int min_point_inliers = 25;
  std::string Check() const;
};

/// A frame's associations, counted per kind for the output.
struct MapMatches {
  FrameObservations observations;
  std::vector<int> landmarks;  // per point observation, its map landmark (or map point)
  std::vector<int> splines;    // per associated lane detection, its map spline
  int points_by_class[kNumSemanticClasses] = {0};
  int feature_points = 0;  // of a point map
  int lane_detections = 0;
  int ambiguous = 0;  // rejected by the ratio test
  int Count() const { return static_cast<int>(landmarks.size()) + lane_detections; }
};

/// Tracking's association gates: deep keypoints and lanes, and conventional corners (GFTT is
/// precise to a pixel: the paper's 3 px for classical points in tight tracking).
struct TrackGates {
  double deep_px = 20.0;
  double point_px = 3.0;
};

/// A frame of a local search: its detections and the window's (GPS-inertial) pose of it.
struct SearchView {
  const FrameDetections* detections = nullptr;
  SE3 T_map_cam = SE3::Identity();
};

struct LocalSearchResult {
  bool found = false;
  std::string reason;  // why not, when not
  SE3 T_map_cam = SE3::Identity();
  int candidates = 0, inliers = 0, entities = 0;
  MapMatches matches;  // the inliers in the newest frame
};

class LocalizationMap {
 public:
  /// `observers` in the frame the localizer estimates in (the dataset's origin).
  LocalizationMap(std::vector<MapObserver> observers,
                  const PinholeRadtanCamera& camera,
                  const MatcherOptions& options);
  virtual ~LocalizationMap() = default;

  const std::vector<MapObserver>& observers() const { return observers_; }
  std::vector<int> ObserversNear(const Eigen::Vector3d& p_map) const;
  /// The camera height of the observer horizontally nearest p_map, if one lies within the
  /// observer radius: where the road is, which a consumer fix knows to metres only.
  std::optional<double> CameraHeightNear(const Eigen::Vector3d& p_map) const;
  /// The median over `points` of their reprojection error from T_map_cam in sigmas (each its
  /// own); none without points.
  std::optional<double> MedianPointSigmas(const std::vector<MapPointObservation>& points,
                                          const SE3& T_map_cam) const;

  /// The pose of the newest of `views` (the others are earlier frames, holding with it through
  /// their poses relative to it) from the map points the observers see; the matches are the
  /// newest frame's.
  virtual LocalSearchResult LocalSearch(const std::vector<SearchView>& views,
                                        const std::vector<int>& observers) const = 0;
  /// Associations within the gates of the projections from T_map_cam.
  virtual MapMatches Track(const FrameDetections& detections,
                           const SE3& T_map_cam,
                           const TrackGates& gates) const = 0;
  virtual int landmark_count() const = 0;  // points of either kind
  virtual int spline_count() const = 0;

 protected:
  std::vector<MapObserver> observers_;
  PinholeRadtanCamera camera_;
  MatcherOptions options_;
  ObserverIndex observer_index_;
};

}  // namespace semroad
