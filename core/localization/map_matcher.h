#pragma once

// The localizer's map queries (Sec. II-I): which observers lie near a GPS fix, a local search
// (class-and-index 2D-3D candidates from the landmarks those observers see, generalized
// PnP-RANSAC over the last frames), and,
// while tracking, the association of a frame's detections with the map entities projected
// from the predicted pose (Hungarian method, a pixel gate, a ratio test).

#include <Eigen/Core>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/catmull_rom.h"
#include "core/geometry/pinhole_camera.h"
#include "core/geometry/point_grid.h"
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
  std::string Check() const;
};

/// A frame's associations, counted per kind for the output.
struct MapMatches {
  FrameObservations observations;
  std::vector<int> landmarks;  // per point observation, its map landmark
  std::vector<int> splines;    // per associated lane detection, its map spline
  int points_by_class[kNumSemanticClasses] = {0};
  int lane_detections = 0;
  int ambiguous = 0;  // rejected by the ratio test
  int Count() const { return static_cast<int>(landmarks.size()) + lane_detections; }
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

class MapMatcher {
 public:
  /// `map` in the frame the localizer estimates in (MapInFrameOf the dataset's origin).
  MapMatcher(SemanticMap map, const PinholeRadtanCamera& camera, const MatcherOptions& options);

  const SemanticMap& map() const { return map_; }
  std::vector<int> ObserversNear(const Eigen::Vector3d& p_map) const;
  /// The camera height of the observer horizontally nearest p_map, if one lies within the
  /// observer radius: where the road is, which a consumer fix knows to metres only.
  std::optional<double> CameraHeightNear(const Eigen::Vector3d& p_map) const;

  /// The pose of the newest of `views` (the others, earlier frames, hold with it through their
  /// poses relative to it: one generalized camera, as the window carries them) from the
  /// landmarks the observers see; the matches are the newest frame's.
  LocalSearchResult LocalSearch(const std::vector<SearchView>& views,
                                const std::vector<int>& observers) const;

  /// The median over `points` of their reprojection error from T_map_cam in sigmas (each its
  /// own); none without points.
  std::optional<double> MedianPointSigmas(const std::vector<MapPointObservation>& points,
                                          const SE3& T_map_cam) const;

  /// Associations within `gate_px` of the projections from T_map_cam.
  MapMatches Track(const FrameDetections& detections, const SE3& T_map_cam, double gate_px) const;

 private:
  struct Keypoint {
    SemanticClass semantic_class;
    int index;
    Eigen::Vector2d pixel;
    double sigma_px;
  };
  static std::vector<Keypoint> KeypointsOf(const FrameDetections& detections);
  void AddPoint(int landmark, const Keypoint& k, MapMatches* out) const;
  // Per dash-end entity, its corners 0 and 1 (landmark, projected pixel) where in view.
  using DashEnds = std::map<int, std::array<std::optional<std::pair<int, Eigen::Vector2d>>, 2>>;
  void TrackDashEnds(const FrameDetections& detections,
                     const DashEnds& ends,
                     double gate_px,
                     MapMatches* out) const;
  void TrackLanes(const FrameDetections& detections,
                  const SE3& T_map_cam,
                  double gate_px,
                  MapMatches* out) const;

  SemanticMap map_;
  PinholeRadtanCamera camera_;
  MatcherOptions options_;
  ObserverIndex observers_;
  PointGrid2d landmark_grid_;
  std::vector<CatmullRomSpline> splines_;
  std::vector<int> spline_of_sample_, segment_of_sample_;  // of each point of spline_grid_
  PointGrid2d spline_grid_;
  std::vector<std::vector<int>> landmarks_of_observer_;
};

}  // namespace semroad
