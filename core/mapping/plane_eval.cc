#include "core/mapping/plane_eval.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>

#include "core/geometry/point_grid.h"

namespace semroad {
namespace {

// The true camera pose at a keyframe time (the simulator's ground truth holds every frame time).
std::optional<SE3> TrueCameraPose(const Dataset& d, int64_t t_ns) {
  const auto it = std::lower_bound(d.ground_truth.begin(), d.ground_truth.end(), t_ns,
                                   [](const GroundTruthState& s, int64_t t) { return s.t_ns < t; });
  constexpr int64_t kMatchNs = 3'000'000;
  if (it == d.ground_truth.end() || it->t_ns - t_ns > kMatchNs) return std::nullopt;
  const SE3 T_imu_cam = Inverse(d.imu_calibration.T_body_imu) * d.camera_calibration.T_body_cam;
  return MakeSE3(it->q_world_imu, it->p_world_imu) * T_imu_cam;
}

// True road surface points (lane contours), for the points near a keyframe.
class RoadPoints {
 public:
  explicit RoadPoints(const WorldTruth& truth)
      : points_(Gather(truth)), grid_(Horizontal(points_), 10.0) {}
  std::vector<Eigen::Vector3d> Within(const Eigen::Vector3d& centre, double radius) const {
    std::vector<Eigen::Vector3d> out;
    for (int i : grid_.Within(centre.head<2>(), radius)) out.push_back(points_[i]);
    return out;
  }

 private:
  static std::vector<Eigen::Vector3d> Gather(const WorldTruth& truth) {
    std::vector<Eigen::Vector3d> points;
    for (const WorldTruth::Contour& c : truth.contours)
      points.insert(points.end(), c.points.begin(), c.points.end());
    return points;
  }
  static std::vector<Eigen::Vector2d> Horizontal(const std::vector<Eigen::Vector3d>& points) {
    std::vector<Eigen::Vector2d> out;
    for (const Eigen::Vector3d& p : points) out.push_back(p.head<2>());
    return out;
  }
  std::vector<Eigen::Vector3d> points_;
  PointGrid2d grid_;
};

// Where a ground plane is judged: the road the camera looks at, where its points are lifted.
constexpr double kNearestM = 3.0, kFarthestM = 20.0, kLateralM = 8.0;
// The true points must spread across (two lines 2 m apart at least) to fix the plane's tilt.
constexpr double kMinAcrossM2 = 1.0;
constexpr int kMinRoadPoints = 20;

// Per keyframe: the angle (deg) between a ground plane's normal and the true road's it looks
// at, and the distance of that road's centroid from the plane; empty where the road seen is
// too little to judge by.
struct GroundError {
  double normal_deg = 0.0, offset_m = 0.0;
};
std::vector<std::optional<GroundError>> JudgeGroundPlanes(
    const Dataset& dataset,
    const std::vector<KeyframeState>& keyframes,
    const std::vector<Eigen::Vector4d>& planes,
    const RoadPoints& road) {
  std::vector<std::optional<GroundError>> out(planes.size());
  for (size_t k = 0; k < keyframes.size() && k < planes.size(); ++k) {
    const std::optional<SE3> T_true = TrueCameraPose(dataset, keyframes[k].t_ns);
    if (!T_true) continue;
    std::vector<Eigen::Vector3d> seen;
    for (const Eigen::Vector3d& p : road.Within(T_true->translation(), kFarthestM + kLateralM)) {
      const Eigen::Vector3d c = Inverse(*T_true) * p;
      if (c.z() >= kNearestM && c.z() <= kFarthestM && std::abs(c.x()) <= kLateralM)
        seen.push_back(p);
    }
    if (static_cast<int>(seen.size()) < kMinRoadPoints) continue;
    const PointsPlane road_plane = FitPlaneToPoints(seen);
    if (road_plane.variances_m2[1] < kMinAcrossM2) continue;
    // The estimated plane, n^T x + d = 0 in the keyframe's estimated camera, in the world.
    const SE3 T_est = keyframes[k].T_world_cam();
    const Eigen::Vector4d& G = planes[k];
    const Eigen::Vector3d n_world = T_est.linear() * G.head<3>();
    const double d_world = G(3) - n_world.dot(T_est.translation());
    out[k] = GroundError{
        std::acos(std::min(1.0, std::abs(n_world.dot(road_plane.normal)))) * 180.0 / M_PI,
        std::abs(n_world.dot(road_plane.centroid) + d_world)};
  }
  return out;
}

}  // namespace

PlaneErrors EvaluatePlanes(const Dataset& dataset,
                           const MappingResult& result,
                           const WorldTruth& truth) {
  PlaneErrors out;
  const RoadPoints road(truth);
  const auto stats = [](const std::vector<std::optional<GroundError>>& errors,
                        const std::function<bool(size_t)>& take) {
    std::vector<double> normal_deg, offset_m;
    for (size_t k = 0; k < errors.size(); ++k) {
      if (!errors[k] || !take(k)) continue;
      normal_deg.push_back(errors[k]->normal_deg);
      offset_m.push_back(errors[k]->offset_m);
    }
    GroundPlaneErrors g;
    g.keyframes = static_cast<int>(normal_deg.size());
    const MapErrors::Stats normals = StatsOf(normal_deg);
    g.normal_median_deg = normals.median_m;
    g.normal_max_deg = normals.max_m;
    g.offset = StatsOf(offset_m);
    return g;
  };
  out.ground = stats(JudgeGroundPlanes(dataset, result.keyframes, result.ground_planes, road),
                     [](size_t) { return true; });
  const std::vector<std::optional<GroundError>> initial =
      JudgeGroundPlanes(dataset, result.keyframes, result.initial_ground_planes.planes, road);
  for (const GroundPlaneSource source :
       {GroundPlaneSource::kGroundSigns, GroundPlaneSource::kRoadCorners,
        GroundPlaneSource::kExtrinsics}) {
    out.initial_ground.emplace_back(source, stats(initial, [&](size_t k) {
                                      return result.initial_ground_planes.sources[k] == source;
                                    }));
  }

  // Poles: the instance most of a plane's points lie nearest to (same class and index).
  struct PoleValues {
    std::vector<double> to_keypoints, to_true_plane, true_off_plane;
    void Add(double a, double b, double c) {
      to_keypoints.push_back(a);
      to_true_plane.push_back(b);
      true_off_plane.push_back(c);
    }
    PlaneErrors::PoleErrors Stats() const {
      return {StatsOf(to_keypoints), StatsOf(to_true_plane), StatsOf(true_off_plane)};
    }
  };
  PoleValues all;
  std::map<SemanticClass, PoleValues> by_class;
  for (const VerticalPlane& V : result.poles) {
    std::map<std::pair<int, SemanticClass>, int> votes;
    for (const SemanticLandmark& l : result.landmarks) {
      if (l.track_id != V.track_id || !IsPoleClass(l.semantic_class) || l.Classical()) continue;
      const WorldTruth::Keypoint* nearest =
          NearestKeypoint(truth, l.semantic_class, l.index, l.PointInWorld(result.keyframes));
      if (nearest) votes[{nearest->instance_id, nearest->semantic_class}]++;
    }
    if (votes.empty()) continue;
    const auto [instance, semantic_class] =
        std::max_element(votes.begin(), votes.end(), [](auto& a, auto& b) {
          return a.second < b.second;
        })->first;
    std::vector<Eigen::Vector3d> true_points;
    for (const WorldTruth::Keypoint& t : truth.keypoints) {
      if (t.instance_id == instance) true_points.push_back(t.p_world);
    }
    // The true plane (along the estimate where the keypoints give no direction), its normal
    // turned to the estimate's (a plane has two).
    const Eigen::Vector2d normal(std::cos(V.phi_e[0]), std::sin(V.phi_e[0]));
    VerticalPlane truth_plane{
        V.track_id, FitVerticalPlane(true_points, Eigen::Vector3d(-normal.y(), normal.x(), 0.0))};
    if (normal.dot(Eigen::Vector2d(std::cos(truth_plane.phi_e[0]),
                                   std::sin(truth_plane.phi_e[0]))) < 0.0) {
      truth_plane.phi_e = {truth_plane.phi_e[0] + M_PI, -truth_plane.phi_e[1]};
    }
    double to_keypoints = 0.0, to_true_plane = 0.0, true_off_plane = 0.0;
    for (const Eigen::Vector3d& p : true_points) {
      to_keypoints = std::max(to_keypoints, std::abs(V.Distance(p)));
      to_true_plane = std::max(to_true_plane, std::abs(V.Distance(p) - truth_plane.Distance(p)));
      true_off_plane = std::max(true_off_plane, std::abs(truth_plane.Distance(p)));
    }
    all.Add(to_keypoints, to_true_plane, true_off_plane);
    by_class[semantic_class].Add(to_keypoints, to_true_plane, true_off_plane);
  }
  out.poles = all.Stats();
  for (const auto& [semantic_class, values] : by_class)
    out.poles_by_class.emplace_back(semantic_class, values.Stats());
  return out;
}

}  // namespace semroad
