#include "core/localization/localization_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/check.h"

namespace semroad {

std::string MatcherOptions::Check() const {
  if (!(observer_radius_m > 0.0)) return "observer_radius_m must be > 0";
  if (!(max_range_m > min_depth_m && min_depth_m > 0.0))
    return "expected 0 < min_depth_m < max_range_m";
  if (!(search_gate_px > 0.0) || search_candidates_per_keypoint < 1)
    return "search gate and candidates must be > 0";
  if (!(ransac_reprojection_px > 0.0) || ransac_iterations < 1) return "RANSAC settings";
  if (min_inliers < 4 || min_entities < 1) return "min_inliers >= 4, min_entities >= 1";
  if (!(ambiguity_ratio >= 1.0)) return "ambiguity_ratio must be >= 1";
  if (max_samples_per_lane < 1 || !(lane_step_m > 0.0)) return "lane sampling";
  if (!(descriptor_ratio > 0.0 && descriptor_ratio <= 1.0))
    return "descriptor_ratio: expected in (0, 1]";
  if (min_point_inliers < 4) return "min_point_inliers: expected >= 4";
  return "";
}

LocalizationMap::LocalizationMap(std::vector<MapObserver> observers,
                                 const PinholeRadtanCamera& camera,
                                 const MatcherOptions& options)
    : observers_(std::move(observers)),
      camera_(camera),
      options_(options),
      observer_index_(observers_, options.observer_radius_m) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
}

std::vector<int> LocalizationMap::ObserversNear(const Eigen::Vector3d& p_map) const {
  return observer_index_.Within(p_map, options_.observer_radius_m);
}

std::optional<double> LocalizationMap::CameraHeightNear(const Eigen::Vector3d& p_map) const {
  std::optional<double> height;
  double nearest = std::numeric_limits<double>::infinity();
  for (int o : ObserversNear(p_map)) {
    const Eigen::Vector3d& p = observers_[o].p_world_cam;
    const double d = (p - p_map).head<2>().norm();
    if (d < nearest) {
      nearest = d;
      height = p.z();
    }
  }
  return height;
}

std::optional<double> LocalizationMap::MedianPointSigmas(
    const std::vector<MapPointObservation>& points, const SE3& T_map_cam) const {
  if (points.empty()) return std::nullopt;
  const SE3 T_cam_map = Inverse(T_map_cam);
  std::vector<double> sigmas;
  for (const MapPointObservation& o : points) {
    const std::optional<Eigen::Vector2d> px =
        camera_.Project(T_cam_map * o.p_map, nullptr, options_.min_depth_m);
    sigmas.push_back(px ? (*px - o.pixel).norm() / o.sigma_px
                        : std::numeric_limits<double>::infinity());
  }
  std::nth_element(sigmas.begin(), sigmas.begin() + sigmas.size() / 2, sigmas.end());
  return sigmas[sigmas.size() / 2];
}

}  // namespace semroad
