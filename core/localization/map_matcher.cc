#include "core/localization/map_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>

#include "core/common/check.h"
#include "core/geometry/hungarian.h"
#include "core/localization/generalized_camera.h"

namespace semroad {
namespace {

std::vector<Eigen::Vector2d> LandmarkPoints(const SemanticMap& map) {
  std::vector<Eigen::Vector2d> out;
  for (const MapLandmark& l : map.landmarks) out.push_back(l.p_world.head<2>());
  return out;
}

// Spline samples every 2 m, for "which splines pass near" queries.
constexpr double kSplineIndexStepM = 2.0;

// A spline's visible points from a camera, in order of t.
struct ProjectedCurve {
  std::vector<double> t;
  std::vector<Eigen::Vector2d> pixel;
  std::vector<bool> breaks_before;  // a gap (behind, outside) before this point
};

ProjectedCurve Project(const CatmullRomSpline& spline,
                       int first_segment,
                       int last_segment,
                       const SE3& T_cam_map,
                       const PinholeRadtanCamera& camera,
                       double step_m,
                       double min_depth_m,
                       double max_range_m) {
  ProjectedCurve out;
  bool gap = true;
  for (int k = first_segment; k <= last_segment; ++k) {
    const double length = (spline.Position(k + 1.0) - spline.Position(k)).norm();
    const int n = std::max(2, static_cast<int>(std::ceil(length / step_m)));
    for (int i = 0; i < n || (k == spline.last_segment() && i == n); ++i) {
      const double t = k + static_cast<double>(i) / n;
      if (t > spline.t_max()) break;
      const Eigen::Vector3d p_cam = T_cam_map * spline.Position(t);
      const std::optional<Eigen::Vector2d> px =
          p_cam.z() < max_range_m ? camera.Project(p_cam, nullptr, min_depth_m) : std::nullopt;
      if (!px || !camera.InImage(*px)) {
        gap = true;
        continue;
      }
      out.t.push_back(t);
      out.pixel.push_back(*px);
      out.breaks_before.push_back(gap);
      gap = false;
    }
  }
  return out;
}

// Distance from a pixel to the projected curve, and the curve parameter there.
std::pair<double, double> NearestOnCurve(const Eigen::Vector2d& pixel, const ProjectedCurve& c) {
  // Squared distances: a segment's clamped projection covers its end points, so a lone point
  // (the first after a gap) is the only one measured by itself.
  double best = std::numeric_limits<double>::infinity(), best_t = 0.0;
  for (size_t i = 0; i < c.pixel.size(); ++i) {
    if (i == 0 || c.breaks_before[i]) {
      const double d2 = (c.pixel[i] - pixel).squaredNorm();
      if (d2 < best) {
        best = d2;
        best_t = c.t[i];
      }
      continue;
    }
    const Eigen::Vector2d d = c.pixel[i] - c.pixel[i - 1];
    const double u =
        std::clamp((pixel - c.pixel[i - 1]).dot(d) / std::max(d.squaredNorm(), 1e-18), 0.0, 1.0);
    const double d2 = (c.pixel[i - 1] + u * d - pixel).squaredNorm();
    if (d2 < best) {
      best = d2;
      best_t = c.t[i - 1] + u * (c.t[i] - c.t[i - 1]);
    }
  }
  return {std::sqrt(best), best_t};
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::infinity();
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The assignment's matches that no other candidate comes near: for each matched (row, col),
// every other entry of its row and of its column must cost at least ratio times as much.
std::vector<int> UnambiguousAssignment(const Eigen::MatrixXd& cost,
                                       double gate,
                                       double ratio,
                                       int* ambiguous) {
  std::vector<int> col_of = SolveAssignment(cost, gate);
  for (int r = 0; r < cost.rows(); ++r) {
    const int c = col_of[r];
    if (c < 0) continue;
    const double limit = ratio * std::max(cost(r, c), 1e-9);
    bool clear = true;
    for (int k = 0; k < cost.cols() && clear; ++k) clear = k == c || cost(r, k) >= limit;
    for (int k = 0; k < cost.rows() && clear; ++k) clear = k == r || cost(k, c) >= limit;
    if (!clear) {
      col_of[r] = -1;
      ++*ambiguous;
    }
  }
  return col_of;
}

using PoseProblem = GeneralizedCamera::PoseProblem;

// Minimal samples only from landmarks that do not repeat along the road (not dash corners),
// each of another landmark and keypoint. Dash corners a dash period off fit the frames nearly
// as well as the true ones, and there are many: a pose sampled from them wins the count. They
// still vote, in the score over every candidate. A pose its own sample's fourth point does not
// fit (GP3P solves from three, the fourth only chooses among the solutions) is not scored:
// most samples mix candidates of other landmarks, and scoring every candidate is the cost.
class DistinctiveSampling : public PoseProblem {
 public:
  DistinctiveSampling(adapter_t& adapter,
                      std::vector<int> drawable,
                      std::vector<int> landmark_of,
                      std::vector<int> keypoint_of)
      : PoseProblem(adapter, PoseProblem::GP3P, /*randomSeed=*/false),
        drawable_(std::move(drawable)),
        landmark_of_(std::move(landmark_of)),
        keypoint_of_(std::move(keypoint_of)) {}

  void getSamples(int& /*iterations*/, std::vector<int>& samples) override {
    samples.resize(getSampleSize());
    // The caller saw to enough distinct landmarks: a draw of distinct ones comes quickly.
    while (true) {
      for (int& s : samples) s = drawable_[rnd() % drawable_.size()];
      bool distinct = true;
      for (size_t i = 0; i < samples.size() && distinct; ++i)
        for (size_t j = 0; j < i && distinct; ++j)
          distinct = landmark_of_[samples[i]] != landmark_of_[samples[j]] &&
                     keypoint_of_[samples[i]] != keypoint_of_[samples[j]];
      if (distinct) break;
    }
    sample_ = samples;
  }

  int countWithinDistance(const model_t& model, double threshold) override {
    sample_distances_.clear();
    getSelectedDistancesToModel(model, sample_, sample_distances_);
    for (double d : sample_distances_)
      if (!(d < threshold)) return 0;
    return PoseProblem::countWithinDistance(model, threshold);
  }

 private:
  std::vector<int> drawable_, landmark_of_, keypoint_of_;
  std::vector<int> sample_;
  std::vector<double> sample_distances_;
};

}  // namespace

MapMatcher::MapMatcher(SemanticMap map,
                       const PinholeRadtanCamera& camera,
                       const MatcherOptions& options)
    : LocalizationMap(map.observers, camera, options),
      map_(std::move(map)),
      landmark_grid_(LandmarkPoints(map_), options.max_range_m),
      spline_grid_({}, options.max_range_m) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  std::vector<Eigen::Vector2d> samples;
  for (size_t i = 0; i < map_.splines.size(); ++i) {
    splines_.emplace_back(map_.splines[i].control_points, map_.splines[i].tension);
    const CatmullRomSpline& spline = splines_.back();
    for (int k = spline.first_segment(); k <= spline.last_segment(); ++k) {
      const double length = (spline.Position(k + 1.0) - spline.Position(k)).norm();
      const int n = std::max(1, static_cast<int>(std::ceil(length / kSplineIndexStepM)));
      for (int j = 0; j < n; ++j) {
        samples.push_back(spline.Position(k + static_cast<double>(j) / n).head<2>());
        spline_of_sample_.push_back(static_cast<int>(i));
        segment_of_sample_.push_back(k);
      }
    }
  }
  spline_grid_ = PointGrid2d(std::move(samples), options.max_range_m);
  landmarks_of_observer_.resize(map_.observers.size());
  for (size_t l = 0; l < map_.landmarks.size(); ++l)
    for (int o : map_.landmarks[l].observers)
      if (o >= 0 && o < static_cast<int>(landmarks_of_observer_.size()))
        landmarks_of_observer_[o].push_back(static_cast<int>(l));
}

std::vector<MapMatcher::Keypoint> MapMatcher::KeypointsOf(const FrameDetections& detections) {
  std::vector<Keypoint> out;
  for (const ObjectDetection& o : detections.objects)
    for (const KeypointDetection& k : o.keypoints)
      out.push_back({o.semantic_class, k.index, k.pixel, k.sigma_px});
  for (const LaneCornerPair& pair : detections.corner_pairs)
    for (const KeypointDetection& k : pair.corners)
      out.push_back({SemanticClass::kLaneDashed, k.index, k.pixel, k.sigma_px});
  return out;
}

void MapMatcher::AddPoint(int landmark, const Keypoint& k, MapMatches* out) const {
  const MapLandmark& l = map_.landmarks[landmark];
  out->observations.points.push_back({l.p_world, k.pixel, k.sigma_px});
  out->landmarks.push_back(landmark);
  ++out->points_by_class[static_cast<int>(l.semantic_class)];
}

LocalSearchResult MapMatcher::LocalSearch(const std::vector<SearchView>& views,
                                          const std::vector<int>& observers) const {
  SEMROAD_CHECK(!views.empty()) << "a local search needs a frame";
  LocalSearchResult result;
  std::map<std::pair<int, int>, std::vector<int>> by_kind;  // (class, index) -> landmarks
  std::set<int> seen;
  for (int o : observers)
    for (int l : landmarks_of_observer_[o]) {
      const MapLandmark& m = map_.landmarks[l];
      if (m.index == kClassicalPointIndex || !seen.insert(l).second) continue;
      by_kind[{static_cast<int>(m.semantic_class), m.index}].push_back(l);
    }
  GeneralizedCamera camera(views);
  struct Candidate {
    int view, keypoint, landmark;
  };
  std::vector<Candidate> candidates;
  std::vector<std::vector<Keypoint>> keypoints(views.size());
  for (size_t v = 0; v < views.size(); ++v) {
    const SE3 T_view_map = Inverse(views[v].T_map_cam);
    keypoints[v] = KeypointsOf(*views[v].detections);
    for (size_t k = 0; k < keypoints[v].size(); ++k) {
      const Keypoint& kp = keypoints[v][k];
      const auto it = by_kind.find({static_cast<int>(kp.semantic_class), kp.index});
      if (it == by_kind.end()) continue;
      std::vector<std::pair<double, int>> near;
      for (int l : it->second) {
        const std::optional<Eigen::Vector2d> px =
            camera_.Project(T_view_map * map_.landmarks[l].p_world, nullptr, options_.min_depth_m);
        if (!px) continue;
        const double d = (*px - kp.pixel).norm();
        if (d < options_.search_gate_px) near.emplace_back(d, l);
      }
      std::sort(near.begin(), near.end());
      if (static_cast<int>(near.size()) > options_.search_candidates_per_keypoint)
        near.resize(options_.search_candidates_per_keypoint);
      const Eigen::Vector3d ray = camera_.Unproject(kp.pixel).normalized();
      for (const auto& [d, l] : near) {
        camera.Add(static_cast<int>(v), ray, map_.landmarks[l].p_world);
        candidates.push_back({static_cast<int>(v), static_cast<int>(k), l});
      }
    }
  }
  result.candidates = static_cast<int>(candidates.size());
  if (result.candidates < options_.min_inliers) {
    result.reason = "too few class-and-index candidates (" + std::to_string(result.candidates) +
                    " of " + std::to_string(options_.min_inliers) + ")";
    return result;
  }
  std::vector<int> drawable, landmark_of, keypoint_of;
  std::map<int, std::set<int>> keypoints_of_landmark;  // of the drawable
  for (size_t i = 0; i < candidates.size(); ++i) {
    const Candidate& c = candidates[i];
    landmark_of.push_back(c.landmark);
    keypoint_of.push_back(c.view * 1000000 + c.keypoint);
    if (map_.landmarks[c.landmark].semantic_class == SemanticClass::kLaneDashed) continue;
    drawable.push_back(static_cast<int>(i));
    keypoints_of_landmark[c.landmark].insert(keypoint_of.back());
  }
  // Enough for a sample of distinct landmarks and keypoints (a sample is 4: P3P and a check).
  std::set<int> sample_keypoints;
  for (const auto& [l, ks] : keypoints_of_landmark) sample_keypoints.insert(*ks.begin());
  if (keypoints_of_landmark.size() < 4 || sample_keypoints.size() < 4) {
    result.reason = "too few candidates besides dash ends (" +
                    std::to_string(keypoints_of_landmark.size()) + " landmarks of 4)";
    return result;
  }
  // A fixed seed: the same frames give the same pose.
  const std::optional<opengv::transformation_t> found =
      camera.Ransac(std::make_shared<DistinctiveSampling>(camera.adapter(), std::move(drawable),
                                                          landmark_of, keypoint_of),
                    options_.ransac_reprojection_px, camera_.fx, options_.ransac_iterations);
  if (!found) {
    result.reason = "PnP-RANSAC found no pose";
    return result;
  }
  // Each keypoint keeps its best candidate under the pose, refined on those and counted again.
  const double max_angle = options_.ransac_reprojection_px / camera_.fx;
  const auto best_per_keypoint = [&](const opengv::transformation_t& model) {
    std::map<std::pair<int, int>, std::pair<double, int>> best;  // keypoint -> (angle, candidate)
    for (size_t i = 0; i < candidates.size(); ++i) {
      const std::optional<double> angle = camera.Angle(model, i, options_.min_depth_m);
      if (!angle || *angle > max_angle) continue;
      auto [it, inserted] = best.try_emplace({candidates[i].view, candidates[i].keypoint}, *angle,
                                             static_cast<int>(i));
      if (!inserted && *angle < it->second.first) it->second = {*angle, static_cast<int>(i)};
    }
    std::vector<int> chosen;
    for (const auto& [k, v] : best) chosen.push_back(v.second);
    return chosen;
  };
  opengv::transformation_t model = *found;
  std::vector<int> inliers = best_per_keypoint(model);
  if (static_cast<int>(inliers.size()) >= 4) {
    model = camera.Refine(model, inliers);
    inliers = best_per_keypoint(model);
  }
  // A landmark seen in several frames is one inlier: the acceptance counts what the map holds.
  std::set<int> landmarks, entities, others;
  for (int i : inliers) {
    const MapLandmark& m = map_.landmarks[candidates[i].landmark];
    landmarks.insert(candidates[i].landmark);
    entities.insert(m.entity);
    if (m.semantic_class != SemanticClass::kLaneDashed) others.insert(m.entity);
  }
  result.inliers = static_cast<int>(landmarks.size());
  result.entities = static_cast<int>(entities.size());
  result.T_map_cam = camera.NewestPose(model);
  if (result.inliers < options_.min_inliers || result.entities < options_.min_entities) {
    result.reason = "too few inliers (" + std::to_string(result.inliers) + " from " +
                    std::to_string(result.entities) + " entities; " +
                    std::to_string(options_.min_inliers) + " from " +
                    std::to_string(options_.min_entities) + " needed)";
    return result;
  }
  if (static_cast<int>(others.size()) < options_.min_other_entities) {
    result.reason = "inliers from " + std::to_string(others.size()) +
                    " entities besides dash ends (" + std::to_string(options_.min_other_entities) +
                    " needed: dashes repeat along the road)";
    return result;
  }
  const double offset = (result.T_map_cam.translation() - camera.prior_center()).norm();
  if (offset > options_.max_search_offset_m) {
    result.reason = "PnP pose " + std::to_string(static_cast<int>(offset)) + " m from the prior";
    return result;
  }
  result.found = true;
  const int now = static_cast<int>(views.size()) - 1;
  for (int i : inliers)
    if (candidates[i].view == now)
      AddPoint(candidates[i].landmark, keypoints[now][candidates[i].keypoint], &result.matches);
  return result;
}

MapMatches MapMatcher::Track(const FrameDetections& detections,
                             const SE3& T_map_cam,
                             const TrackGates& gates) const {
  const double gate_px = gates.deep_px;
  MapMatches out;
  const SE3 T_cam_map = Inverse(T_map_cam);
  std::map<std::pair<int, int>, std::vector<std::pair<int, Eigen::Vector2d>>> projected;
  // Dash ends by entity: the pixels of corners 0 and 1.
  DashEnds dash_ends;
  for (int l : landmark_grid_.Within(T_map_cam.translation().head<2>(), options_.max_range_m)) {
    const MapLandmark& m = map_.landmarks[l];
    if (m.index == kClassicalPointIndex) continue;
    const Eigen::Vector3d p_cam = T_cam_map * m.p_world;
    if (p_cam.z() > options_.max_range_m) continue;
    const std::optional<Eigen::Vector2d> px = camera_.Project(p_cam, nullptr, options_.min_depth_m);
    if (!px || !camera_.InImage(*px, -gate_px)) continue;
    if (m.semantic_class == SemanticClass::kLaneDashed)
      dash_ends[m.entity][m.index] = std::make_pair(l, *px);
    else
      projected[{static_cast<int>(m.semantic_class), m.index}].emplace_back(l, *px);
  }
  const std::vector<Keypoint> keypoints = KeypointsOf(detections);
  std::map<std::pair<int, int>, std::vector<int>> keypoints_of_kind;
  for (size_t k = 0; k < keypoints.size(); ++k)
    if (keypoints[k].semantic_class != SemanticClass::kLaneDashed)
      keypoints_of_kind[{static_cast<int>(keypoints[k].semantic_class), keypoints[k].index}]
          .push_back(static_cast<int>(k));
  for (const auto& [kind, ks] : keypoints_of_kind) {
    const auto it = projected.find(kind);
    if (it == projected.end()) continue;
    const auto& candidates = it->second;
    Eigen::MatrixXd cost(ks.size(), candidates.size());
    for (size_t r = 0; r < ks.size(); ++r)
      for (size_t c = 0; c < candidates.size(); ++c)
        cost(r, c) = (keypoints[ks[r]].pixel - candidates[c].second).norm();
    const std::vector<int> col_of =
        UnambiguousAssignment(cost, gate_px, options_.ambiguity_ratio, &out.ambiguous);
    for (size_t r = 0; r < ks.size(); ++r)
      if (col_of[r] >= 0) AddPoint(candidates[col_of[r]].first, keypoints[ks[r]], &out);
  }
  TrackDashEnds(detections, dash_ends, gate_px, &out);
  TrackLanes(detections, T_map_cam, gate_px, &out);
  return out;
}

void MapMatcher::TrackDashEnds(const FrameDetections& detections,
                               const DashEnds& ends,
                               double gate_px,
                               MapMatches* out) const {
  // The two ends of a dash share their corners' indices: an end is told from the other by how
  // it faces the camera. Corner 0 lies left of corner 1 in the image for the end nearer the
  // camera (seen from outside the dash), right of it for the far end.
  std::vector<int> entities;
  std::vector<bool> near;
  for (const auto& [entity, corners] : ends) {
    if (!corners[0] || !corners[1]) continue;
    entities.push_back(entity);
    near.push_back(corners[0]->second.x() < corners[1]->second.x());
  }
  const std::vector<LaneCornerPair>& pairs = detections.corner_pairs;
  if (entities.empty() || pairs.empty()) return;
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(pairs.size(), entities.size(), 1e6);
  for (size_t r = 0; r < pairs.size(); ++r) {
    for (size_t c = 0; c < entities.size(); ++c) {
      if (pairs[r].NearEnd() != near[c]) continue;
      const auto& corners = ends.at(entities[c]);
      double sum = 0.0;
      for (const KeypointDetection& k : pairs[r].corners)
        sum += (k.pixel - corners[k.index]->second).norm();
      cost(r, c) = 0.5 * sum;
    }
  }
  const std::vector<int> col_of =
      UnambiguousAssignment(cost, gate_px, options_.ambiguity_ratio, &out->ambiguous);
  for (size_t r = 0; r < pairs.size(); ++r) {
    if (col_of[r] < 0) continue;
    const auto& corners = ends.at(entities[col_of[r]]);
    for (const KeypointDetection& k : pairs[r].corners)
      AddPoint(corners[k.index]->first, {SemanticClass::kLaneDashed, k.index, k.pixel, k.sigma_px},
               out);
  }
}

void MapMatcher::TrackLanes(const FrameDetections& detections,
                            const SE3& T_map_cam,
                            double gate_px,
                            MapMatches* out) const {
  if (detections.lanes.empty()) return;
  const SE3 T_cam_map = Inverse(T_map_cam);
  // The near part of each spline: the segments with an indexed point in range.
  std::map<int, std::pair<int, int>> near;
  for (int i : spline_grid_.Within(T_map_cam.translation().head<2>(), options_.max_range_m)) {
    const auto [it, inserted] =
        near.try_emplace(spline_of_sample_[i], segment_of_sample_[i], segment_of_sample_[i]);
    it->second.first = std::min(it->second.first, segment_of_sample_[i]);
    it->second.second = std::max(it->second.second, segment_of_sample_[i]);
  }
  struct Candidate {
    int spline;
    ProjectedCurve curve;
    bool paint_right_in_image;
  };
  std::vector<Candidate> candidates;
  for (const auto& [b, segments] : near) {
    ProjectedCurve curve =
        Project(splines_[b], segments.first, segments.second, T_cam_map, camera_,
                options_.lane_step_m, options_.min_depth_m, options_.max_range_m);
    if (curve.t.size() < 2) continue;
    // Which side of the curve its paint lies on in the image: a point beside the curve's middle
    // visible point, on the paint's side, projected.
    const double t_mid = curve.t[curve.t.size() / 2];
    const Eigen::Vector3d p = splines_[b].Position(t_mid);
    Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(splines_[b].Derivative(t_mid));
    if (side.norm() < 1e-9) continue;
    side = side.normalized() * (map_.splines[b].paint_left ? 0.1 : -0.1);
    const auto a = camera_.Project(T_cam_map * p, nullptr, options_.min_depth_m);
    const auto c = camera_.Project(T_cam_map * (p + side), nullptr, options_.min_depth_m);
    if (!a || !c) continue;
    candidates.push_back({b, std::move(curve), (*c - *a).x() > 0.0});
  }
  if (candidates.empty()) return;
  const std::vector<LaneDetection>& lanes = detections.lanes;
  const double kUnmatched = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(lanes.size(), candidates.size(), kUnmatched);
  for (size_t r = 0; r < lanes.size(); ++r) {
    for (size_t c = 0; c < candidates.size(); ++c) {
      const MapSpline& s = map_.splines[candidates[c].spline];
      // The left edge has its paint on its right in the image.
      if (s.semantic_class != lanes[r].semantic_class ||
          candidates[c].paint_right_in_image != lanes[r].left_edge)
        continue;
      // The median over at most 8 samples spread along the detection judges it as well as all.
      const std::vector<Eigen::Vector2d>& samples = lanes[r].samples;
      const size_t step = std::max<size_t>(1, samples.size() / 8);
      std::vector<double> d;
      for (size_t i = step / 2; i < samples.size(); i += step)
        d.push_back(NearestOnCurve(samples[i], candidates[c].curve).first);
      cost(r, c) = Median(d);
    }
  }
  // Hungarian needs finite costs: the gate rejects what is beyond it.
  const Eigen::MatrixXd finite = cost.unaryExpr([&](double v) { return std::min(v, 1e6); });
  const std::vector<int> col_of =
      UnambiguousAssignment(finite, gate_px, options_.ambiguity_ratio, &out->ambiguous);
  for (size_t r = 0; r < lanes.size(); ++r) {
    if (col_of[r] < 0) continue;
    const Candidate& cand = candidates[col_of[r]];
    const CatmullRomSpline& spline = splines_[cand.spline];
    const MapSpline& s = map_.splines[cand.spline];
    const std::vector<Eigen::Vector2d>& samples = lanes[r].samples;
    const int n = static_cast<int>(samples.size());
    const int step =
        std::max(1, (n + options_.max_samples_per_lane - 1) / options_.max_samples_per_lane);
    int added = 0;
    for (int i = step / 2; i < n; i += step) {
      const auto [d, t] = NearestOnCurve(samples[i], cand.curve);
      if (!(d < gate_px)) continue;
      const int segment = std::clamp(static_cast<int>(std::floor(t)), spline.first_segment(),
                                     spline.last_segment());
      MapSplineObservation o;
      // The association's segment and one each side: t* may move across a boundary.
      const int first = std::max(spline.first_segment(), segment - 1);
      const int last = std::min(spline.last_segment(), segment + 1);
      o.control.assign(s.control_points.begin() + (first - 2),
                       s.control_points.begin() + (last + 2));
      o.tension = s.tension;
      o.pixel = samples[i];
      o.sigma_px = lanes[r].sigma_px;
      out->observations.spline_samples.push_back(o);
      ++added;
    }
    if (added > 0) {
      out->splines.push_back(cand.spline);
      ++out->lane_detections;
    }
  }
}

}  // namespace semroad
