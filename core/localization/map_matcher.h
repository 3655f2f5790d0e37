#pragma once

// The localizer's queries of a semantic map (Sec. II-I): a local search (class-and-index 2D-3D
// candidates from the landmarks the observers near a GPS fix see, generalized PnP-RANSAC over the
// last frames), and, while tracking, the association of a frame's detections with the map
// entities projected from the predicted pose (Hungarian method, a pixel gate, a ratio test).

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
#include "core/localization/localization_map.h"
#include "core/localization/sliding_window.h"
#include "core/map/observer_index.h"
#include "core/map/semantic_map.h"
#include "core/perception/detection.h"

namespace semroad {

class MapMatcher : public LocalizationMap {
 public:
  /// `map` in the frame the localizer estimates in (MapInFrameOf the dataset's origin).
  MapMatcher(SemanticMap map, const PinholeRadtanCamera& camera, const MatcherOptions& options);

  const SemanticMap& map() const { return map_; }

  /// One generalized camera over the views, as the window carries them: class-and-index
  /// candidates near their projections from the prior, GP3P-RANSAC.
  LocalSearchResult LocalSearch(const std::vector<SearchView>& views,
                                const std::vector<int>& observers) const override;
  /// Hungarian association per class and index, dash ends by their pairs, lanes by their curves.
  MapMatches Track(const FrameDetections& detections,
                   const SE3& T_map_cam,
                   const TrackGates& gates) const override;
  int landmark_count() const override { return static_cast<int>(map_.landmarks.size()); }
  int spline_count() const override { return static_cast<int>(map_.splines.size()); }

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
  PointGrid2d landmark_grid_;
  std::vector<CatmullRomSpline> splines_;
  std::vector<int> spline_of_sample_, segment_of_sample_;  // of each point of spline_grid_
  PointGrid2d spline_grid_;
  std::vector<std::vector<int>> landmarks_of_observer_;
};

}  // namespace semroad
