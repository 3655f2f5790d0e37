#include "core/localization/point_map_matcher.h"

#include <algorithm>
#include <limits>
#include <memory>

#include "core/common/check.h"
#include "core/localization/generalized_camera.h"

namespace semroad {
namespace {

std::vector<Eigen::Vector2d> Horizontal(const PointMap& map) {
  std::vector<Eigen::Vector2d> out;
  for (const MapPoint& p : map.points) out.push_back(p.p_world.head<2>());
  return out;
}

}  // namespace

PointMapMatcher::PointMapMatcher(PointMap map,
                                 const PinholeRadtanCamera& camera,
                                 const MatcherOptions& options)
    : LocalizationMap(map.observers, camera, options),
      map_(std::move(map)),
      point_grid_(Horizontal(map_), options.max_range_m) {
  points_of_observer_.resize(map_.observers.size());
  for (size_t p = 0; p < map_.points.size(); ++p)
    for (int o : map_.points[p].observers)
      if (o >= 0 && o < static_cast<int>(points_of_observer_.size()))
        points_of_observer_[o].push_back(static_cast<int>(p));
}

std::vector<PointMapMatcher::Projected> PointMapMatcher::ProjectPoints(
    const std::vector<int>& points, const SE3& T_map_cam, double margin_px) const {
  const SE3 T_cam_map = Inverse(T_map_cam);
  std::vector<Projected> out;
  for (int p : points) {
    const Eigen::Vector3d p_cam = T_cam_map * map_.points[p].p_world;
    if (p_cam.z() > options_.max_range_m) continue;
    const std::optional<Eigen::Vector2d> px = camera_.Project(p_cam, nullptr, options_.min_depth_m);
    if (px && camera_.InImage(*px, -margin_px)) out.push_back({p, *px});
  }
  return out;
}

std::vector<CornerDescriptor> PointMapMatcher::Describe(const FrameDetections& detections) const {
  std::vector<CornerDescriptor> out(detections.points.size());
  const bool binary = map_.descriptor_kind == PointDescriptorKind::kBinary;
  for (size_t i = 0; i < out.size(); ++i) {
    if (binary) {
      out[i].bits = detections.points[i].descriptor;
    } else {
      out[i].projected = map_.projection.Project(detections.points[i].descriptor);
    }
  }
  return out;
}

std::vector<int> PointMapMatcher::MatchByDescriptor(const FrameDetections& detections,
                                                    const std::vector<Projected>& projected,
                                                    double gate_px,
                                                    int* ambiguous) const {
  const std::vector<CornerDescriptor> corners = Describe(detections);
  std::vector<Eigen::Vector2d> at;
  for (const Projected& p : projected) at.push_back(p.pixel);
  const PointGrid2d grid(std::move(at), gate_px);
  std::vector<int> match(corners.size(), -1);
  std::vector<float> distance(corners.size(), 0.0f);
  // Per projected point, the corner that fits it best so far.
  std::vector<int> owner(projected.size(), -1);
  for (size_t i = 0; i < corners.size(); ++i) {
    float best = std::numeric_limits<float>::infinity(), second = best;
    int best_j = -1;
    for (int j : grid.Within(detections.points[i].pixel, gate_px)) {
      const float d = map_.points[projected[j].point].DistanceTo(corners[i]);
      if (d < best) {
        second = best;
        best = d;
        best_j = j;
      } else if (d < second) {
        second = d;
      }
    }
    if (best_j < 0) continue;
    if (best >= static_cast<float>(options_.descriptor_ratio) * second) {
      ++*ambiguous;
      continue;
    }
    const int previous = owner[best_j];
    if (previous >= 0 && distance[previous] <= best) continue;
    if (previous >= 0) match[previous] = -1;
    owner[best_j] = static_cast<int>(i);
    match[i] = best_j;
    distance[i] = best;
  }
  for (int& m : match)
    if (m >= 0) m = projected[m].point;
  return match;
}

void PointMapMatcher::AddPoint(int point,
                               const PointFeatureDetection& corner,
                               MapMatches* out) const {
  out->observations.points.push_back({map_.points[point].p_world, corner.pixel, corner.sigma_px});
  out->landmarks.push_back(point);
  ++out->feature_points;
}

LocalSearchResult PointMapMatcher::LocalSearch(const std::vector<SearchView>& views,
                                               const std::vector<int>& observers) const {
  SEMROAD_CHECK(!views.empty()) << "a local search needs a frame";
  LocalSearchResult result;
  std::vector<int> seen;
  for (int o : observers)
    seen.insert(seen.end(), points_of_observer_[o].begin(), points_of_observer_[o].end());
  std::sort(seen.begin(), seen.end());
  seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
  // Every view's corners matched from its own prior, the views one generalized camera.
  GeneralizedCamera camera(views);
  struct Candidate {
    int view, corner, point;
  };
  std::vector<Candidate> candidates;
  for (size_t v = 0; v < views.size(); ++v) {
    const std::vector<PointFeatureDetection>& corners = views[v].detections->points;
    int ambiguous = 0;
    const std::vector<int> match = MatchByDescriptor(
        *views[v].detections, ProjectPoints(seen, views[v].T_map_cam, options_.search_gate_px),
        options_.search_gate_px, &ambiguous);
    for (size_t i = 0; i < match.size(); ++i) {
      if (match[i] < 0) continue;
      camera.Add(static_cast<int>(v), camera_.Unproject(corners[i].pixel).normalized(),
                 map_.points[match[i]].p_world);
      candidates.push_back({static_cast<int>(v), static_cast<int>(i), match[i]});
    }
  }
  result.candidates = static_cast<int>(candidates.size());
  if (result.candidates < options_.min_point_inliers) {
    result.reason = "too few descriptor matches (" + std::to_string(result.candidates) + " of " +
                    std::to_string(options_.min_point_inliers) + ")";
    return result;
  }
  // A fixed seed: the same frames give the same pose.
  const std::optional<opengv::transformation_t> found = camera.Ransac(
      std::make_shared<GeneralizedCamera::PoseProblem>(
          camera.adapter(), GeneralizedCamera::PoseProblem::GP3P, /*randomSeed=*/false),
      options_.ransac_reprojection_px, camera_.fx, options_.ransac_iterations);
  if (!found) {
    result.reason = "PnP-RANSAC found no pose";
    return result;
  }
  const double max_angle = options_.ransac_reprojection_px / camera_.fx;
  const auto inliers_of = [&](const opengv::transformation_t& model) {
    std::vector<int> out;
    for (size_t i = 0; i < candidates.size(); ++i) {
      const std::optional<double> angle = camera.Angle(model, i, options_.min_depth_m);
      if (angle && *angle <= max_angle) out.push_back(static_cast<int>(i));
    }
    return out;
  };
  opengv::transformation_t model = *found;
  std::vector<int> inliers = inliers_of(model);
  if (inliers.size() >= 4) {
    model = camera.Refine(model, inliers);
    inliers = inliers_of(model);
  }
  // The acceptance counts the newest frame's inliers alone: windows and crosswalk stripes repeat,
  // and over ten frames as many chance matches agree with a pose a period off (loc_summer: 11
  // false locks when counting the points of every frame).
  std::vector<int> distinct;
  const int now = static_cast<int>(views.size()) - 1;
  for (int i : inliers)
    if (candidates[i].view == now) distinct.push_back(candidates[i].point);
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  result.inliers = result.entities = static_cast<int>(distinct.size());
  result.T_map_cam = camera.NewestPose(model);
  if (result.inliers < options_.min_point_inliers) {
    result.reason = "too few inliers (" + std::to_string(result.inliers) + " points of " +
                    std::to_string(result.candidates) + " matches; " +
                    std::to_string(options_.min_point_inliers) + " needed)";
    return result;
  }
  const double offset = (result.T_map_cam.translation() - camera.prior_center()).norm();
  if (offset > options_.max_search_offset_m) {
    result.reason = "PnP pose " + std::to_string(static_cast<int>(offset)) + " m from the prior";
    return result;
  }
  result.found = true;
  for (int i : inliers)
    if (candidates[i].view == now)
      AddPoint(candidates[i].point, views.back().detections->points[candidates[i].corner],
               &result.matches);
  return result;
}

MapMatches PointMapMatcher::Track(const FrameDetections& detections,
                                  const SE3& T_map_cam,
                                  const TrackGates& gates) const {
  const double gate_px = gates.point_px;
  MapMatches out;
  const std::vector<Projected> projected =
      ProjectPoints(point_grid_.Within(T_map_cam.translation().head<2>(), options_.max_range_m),
                    T_map_cam, gate_px);
  const std::vector<int> match = MatchByDescriptor(detections, projected, gate_px, &out.ambiguous);
  for (size_t i = 0; i < match.size(); ++i)
    if (match[i] >= 0) AddPoint(match[i], detections.points[i], &out);
  return out;
}

}  // namespace semroad
