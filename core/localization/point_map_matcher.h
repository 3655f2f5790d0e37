#pragma once

// The localizer's queries of a conventional point map (the paper's baseline, Sec. III): a frame's
// GFTT corners (FrameDetections::points) matched to the map's points by their descriptors (the
// map's 10-float projection of BRISK, or BRISK's bits),
// generalized PnP-RANSAC (opengv, as the semantic search) over the last frames for the local
// search, and while tracking, each corner's nearest descriptor among the map points projected
// within the gate.

#include <vector>

#include "core/geometry/point_grid.h"
#include "core/localization/localization_map.h"
#include "core/pointmap/point_map.h"

namespace semroad {

class PointMapMatcher : public LocalizationMap {
 public:
  /// `map` in the frame the localizer estimates in (PointMapInFrameOf the dataset's origin).
  PointMapMatcher(PointMap map, const PinholeRadtanCamera& camera, const MatcherOptions& options);

  const PointMap& map() const { return map_; }

  /// Every view's corners against the points the observers see, each to its nearest descriptor
  /// among those projecting within the search gate from its prior (ratio test), then GP3P-RANSAC
  /// over the views: at least min_point_inliers points within max_search_offset_m of the prior.
  LocalSearchResult LocalSearch(const std::vector<SearchView>& views,
                                const std::vector<int>& observers) const override;
  MapMatches Track(const FrameDetections& detections,
                   const SE3& T_map_cam,
                   const TrackGates& gates) const override;
  int landmark_count() const override { return static_cast<int>(map_.points.size()); }
  int spline_count() const override { return 0; }

 private:
  struct Projected {
    int point;
    Eigen::Vector2d pixel;
  };
  // The map points among `points` that project into the image from T_map_cam (with `margin_px`
  // beyond its border), within the range.
  std::vector<Projected> ProjectPoints(const std::vector<int>& points,
                                       const SE3& T_map_cam,
                                       double margin_px) const;
  // For each corner, its match among `projected` within `gate_px`: the nearest descriptor
  // passing the ratio test, each map point to the corner that fits it best; -1 for none.
  std::vector<int> MatchByDescriptor(const FrameDetections& detections,
                                     const std::vector<Projected>& projected,
                                     double gate_px,
                                     int* ambiguous) const;
  std::vector<CornerDescriptor> Describe(const FrameDetections& detections) const;
  void AddPoint(int point, const PointFeatureDetection& corner, MapMatches* out) const;

  PointMap map_;
  PointGrid2d point_grid_;
  std::vector<std::vector<int>> points_of_observer_;
};

}  // namespace semroad
