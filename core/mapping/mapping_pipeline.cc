#include "core/mapping/mapping_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/check.h"
#include "core/common/file_io.h"
#include "core/estimation/manifolds.h"
#include "core/eval/map_error_view.h"
#include "core/io/tum.h"
#include "core/mapping/plane_eval.h"
#include "core/mapping/reidentification_eval.h"
#include "core/tracking/frame_motion.h"

namespace semroad {

std::string MappingOptions::Check() const {
  if (!(keyframe_distance_m >= 0.0)) return "keyframe_distance_m must be >= 0";
  if (!(observer_spacing_m >= 0.0)) return "observer_spacing_m must be >= 0";
  if (const std::string s = tracker.Check(); !s.empty()) return "tracker: " + s;
  if (const std::string s = gnss_inertial.Check(); !s.empty()) return "gnss_inertial: " + s;
  if (const std::string s = ground_init.Check(); !s.empty()) return "ground_init: " + s;
  if (const std::string s = triangulation.Check(); !s.empty()) return "triangulation: " + s;
  if (threads < 1) return "threads must be >= 1";
  if (first_adjustment_iterations < 1) return "first_adjustment_iterations must be >= 1";
  if (second_adjustment_iterations < 1) return "second_adjustment_iterations must be >= 1";
  if (!(classical_outside_m >= 0.0)) return "classical_outside_m must be >= 0";
  if (!(candidate_max_sigma_m >= triangulation.max_sigma_m))
    return "candidate_max_sigma_m must be >= triangulation.max_sigma_m";
  if (const std::string s = lanes.Check(); !s.empty()) return "lanes: " + s;
  if (const std::string s = bundle.Check(); !s.empty()) return "bundle: " + s;
  if (const std::string s = reidentification.Check(); !s.empty()) return "reidentification: " + s;
  return "";
}

Result<MappingResult> RunMapping(const Dataset& dataset,
                                 Detector* detector,
                                 const MappingOptions& options,
                                 std::ostream& progress) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  const auto start = std::chrono::steady_clock::now();
  MappingResult result;
  auto stage_start = start;
  const auto end_stage = [&](const char* name) {
    const auto now = std::chrono::steady_clock::now();
    result.stage_seconds.emplace_back(name,
                                      std::chrono::duration<double>(now - stage_start).count());
    stage_start = now;
  };
  const std::vector<int64_t> keyframe_times =
      SelectKeyframes(dataset, options.keyframe_distance_m, options.gnss_inertial.gnss);
  if (keyframe_times.size() < 2)
    return Error{dataset.dir + ": fewer than two keyframes (no GNSS or IMU over the frames?)"};

  // Detection and tracking over every frame; keyframes keep their tracked detections.
  const CameraCalibration& calibration = dataset.camera_calibration;
  const FrameMotion motion(dataset, options.gnss_inertial.gnss);
  FrameTracker tracker(calibration.camera, GroundPlaneFromExtrinsics(calibration.T_body_cam),
                       options.tracker);
  std::vector<FrameDetections> by_keyframe(keyframe_times.size());
  std::vector<std::vector<ObjectCorner>> corners_by_keyframe(keyframe_times.size());
  // Road corners of each keyframe matched into the next (for its initial ground plane).
  std::vector<RoadMatches> road_matches(keyframe_times.size());
  cv::Mat previous_keyframe_gray;
  PointDescriber describer;
  int64_t previous = -1;
  // The next frame is decoded and detected while this one is tracked. The detector still sees
  // the frames one at a time and in order, so what it finds does not depend on the threads.
  const auto frame_path = [&](size_t i) {
    return dataset.dir + "/mav0/cam0/data/" + dataset.frames[i].filename;
  };
  struct DetectedFrame {
    cv::Mat image;
    Result<FrameDetections> detections;
  };
  const auto detect_frame = [&](size_t i) -> DetectedFrame {
    cv::Mat image = cv::imread(frame_path(i), cv::IMREAD_COLOR);
    if (image.empty())
      return {image, Error{frame_path(i) + ": cannot read the frame (mapping needs the images)"}};
    Result<FrameDetections> detections = detector->Detect(dataset.frames[i].t_ns, image);
    return {std::move(image), std::move(detections)};
  };
  const std::launch policy = options.threads > 1 ? std::launch::async : std::launch::deferred;
  std::future<DetectedFrame> next_frame;
  if (!dataset.frames.empty()) next_frame = std::async(policy, detect_frame, 0);
  for (size_t i = 0; i < dataset.frames.size(); ++i) {
    const CameraFrame& f = dataset.frames[i];
    DetectedFrame frame = next_frame.get();
    if (i + 1 < dataset.frames.size()) next_frame = std::async(policy, detect_frame, i + 1);
    if (!frame.detections.ok()) return frame.detections.error();
    const cv::Mat& image = frame.image;
    SE3 T_cam_prevcam = SE3::Identity();
    if (previous >= 0) {
      const Result<SE3> T = motion.CameraMotion(previous, f.t_ns);
      if (T.ok()) T_cam_prevcam = T.value();
    }
    previous = f.t_ns;
    TrackedFrame tracked = tracker.Track(image, std::move(frame.detections).value(), T_cam_prevcam);
    const auto k = std::lower_bound(keyframe_times.begin(), keyframe_times.end(), f.t_ns);
    if (k != keyframe_times.end() && *k == f.t_ns) {
      cv::Mat gray;
      cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
      const size_t kf = k - keyframe_times.begin();
      corners_by_keyframe[kf] = CornersInObjects(tracked, gray, &describer);
      if (options.ground_init.from_road_corners && kf > 0) {
        const Result<SE3> T_k_previous = motion.CameraMotion(keyframe_times[kf - 1], f.t_ns);
        if (T_k_previous.ok()) {
          road_matches[kf - 1] = MatchRoadCorners(previous_keyframe_gray, by_keyframe[kf - 1], gray,
                                                  T_k_previous.value(), calibration.camera,
                                                  calibration.T_body_cam, options.ground_init);
        }
      }
      previous_keyframe_gray = gray;
      by_keyframe[kf] = std::move(tracked.detections);
    }
    if ((i + 1) % 100 == 0 || i + 1 == dataset.frames.size()) {
      progress << "\r  detecting and tracking " << i + 1 << "/" << dataset.frames.size()
               << " frames" << std::flush;
    }
  }
  result.frames = static_cast<int>(dataset.frames.size());
  progress << "\n";
  end_stage("detection and tracking");

  progress << "  GNSS-inertial trajectory of " << keyframe_times.size() << " keyframes"
           << std::flush;
  Result<std::vector<KeyframeState>> states =
      InitialStatesFromGnss(dataset, keyframe_times, options.gnss_inertial);
  if (!states.ok()) return states.error();
  result.keyframes = std::move(states.value());
  Result<GnssInertialSummary> gi =
      RefineGnssInertial(dataset, options.gnss_inertial, &result.keyframes);
  if (!gi.ok()) return gi.error();
  result.gnss_inertial = gi.value();
  progress << ": " << gi->solve.report << "\n";
  end_stage("GNSS-inertial trajectory");

  std::vector<SemanticLandmark> landmarks = CollectLandmarks(by_keyframe);
  result.landmark_candidates = static_cast<int>(landmarks.size());
  std::vector<SemanticLandmark> classical = CollectClassicalLandmarks(corners_by_keyframe);
  result.classical_candidates = static_cast<int>(classical.size());
  landmarks.insert(landmarks.end(), std::make_move_iterator(classical.begin()),
                   std::make_move_iterator(classical.end()));
  corners_by_keyframe.clear();
  TriangulationOptions candidates = options.triangulation;
  candidates.max_sigma_m = options.candidate_max_sigma_m;
  const int triangulated = TriangulateLandmarks(result.keyframes, calibration.camera, candidates,
                                                &landmarks, options.threads);
  const size_t candidate_count = landmarks.size();
  result.classical_triangulated = static_cast<int>(
      std::count_if(landmarks.begin(), landmarks.end(),
                    [](const SemanticLandmark& l) { return l.Classical() && l.triangulated; }));
  // Untriangulated classical points are dropped too; off_object counts the others.
  result.classical_off_object =
      DropClassicalOffObjects(result.keyframes, options.bundle.vertical_reject_m,
                              options.classical_outside_m, &landmarks) -
      (result.classical_candidates - result.classical_triangulated);
  result.initial_ground_planes =
      InitializeGroundPlanes(result.keyframes, calibration.camera, calibration.T_body_cam,
                             landmarks, road_matches, options.ground_init);
  road_matches.clear();
  result.ground_planes = result.initial_ground_planes.planes;
  const std::vector<LaneTrack> lane_tracks = CollectLaneTracks(by_keyframe);
  result.lanes = BuildLanes(lane_tracks, result.keyframes, result.ground_planes, calibration.camera,
                            options.lanes, &result.lane_summary, options.threads);
  progress << "  " << triangulated << " of " << candidate_count
           << " landmark candidates triangulated (" << result.classical_triangulated << " of "
           << result.classical_candidates << " classical points, "
           << result.classical_triangulated - result.classical_off_object << " on their object), "
           << result.lanes.size() << " lanes from " << lane_tracks.size() << " lane tracks\n  "
           << "initial ground planes:";
  for (const auto& [source, count] : result.initial_ground_planes.CountBySource())
    progress << " " << count << " " << source;
  progress << "\n  bundle adjustment" << std::flush;
  end_stage("triangulation and lanes");
  SemanticBundleOptions first_bundle = options.bundle;
  first_bundle.max_iterations = options.first_adjustment_iterations;
  Result<SemanticBundleSummary> ba =
      AdjustSemanticBundle(dataset, first_bundle, &result.keyframes, &landmarks, &result.lanes,
                           &result.ground_planes, &result.poles);
  if (!ba.ok()) return ba.error();
  result.bundle = ba.value();
  progress << ": " << ba->solve.report << "\n";
  end_stage("bundle adjustment");

  // Sec. II-G: what was followed twice is one; merged landmarks are triangulated from all their
  // observations, the lanes rebuilt from the adjusted poses and planes (joining the tracks of
  // one contour again), and everything adjusted again.
  result.reidentification =
      MergeReidentified(result.keyframes, calibration.camera, options.reidentification, &landmarks);
  TriangulateLandmarks(result.keyframes, calibration.camera, options.triangulation, &landmarks,
                       options.threads);
  DropClassicalOffObjects(result.keyframes, options.bundle.vertical_reject_m,
                          options.classical_outside_m, &landmarks);
  result.lanes = BuildLanes(lane_tracks, result.keyframes, result.ground_planes, calibration.camera,
                            options.lanes, &result.lane_summary, options.threads);
  progress << "  re-identification: " << result.reidentification.entities_before
           << " entities into " << result.reidentification.entities_after << ", "
           << result.lanes.size() << " lanes of " << result.lane_summary.samples
           << " samples\n  second adjustment" << std::flush;
  end_stage("re-identification, triangulation and lanes");
  SemanticBundleOptions second_bundle = options.bundle;
  second_bundle.max_iterations = options.second_adjustment_iterations;
  Result<SemanticBundleSummary> merged =
      AdjustSemanticBundle(dataset, second_bundle, &result.keyframes, &landmarks, &result.lanes,
                           &result.ground_planes, &result.poles);
  if (!merged.ok()) return merged.error();
  result.merged_bundle = merged.value();
  if (!options.bundle.classical_points) {
    // The adjustments held the classical points apart: they follow the final trajectory.
    std::vector<SemanticLandmark> classical, others;
    for (SemanticLandmark& l : landmarks)
      (l.Classical() ? classical : others).push_back(std::move(l));
    TriangulateLandmarks(result.keyframes, calibration.camera, options.triangulation, &classical,
                         options.threads);
    others.insert(others.end(), std::make_move_iterator(classical.begin()),
                  std::make_move_iterator(classical.end()));
    landmarks = std::move(others);
    DropClassicalOffObjects(result.keyframes, options.bundle.vertical_reject_m,
                            options.classical_outside_m, &landmarks);
  }
  progress << ": " << merged->solve.report << "\n";
  end_stage("second adjustment");
  result.lanes = CutToObserved(std::move(result.lanes), result.keyframes, calibration.camera,
                               options.lanes, &result.lane_summary.segments_cut);
  for (SemanticLandmark& l : landmarks) {
    if (l.triangulated) result.landmarks.push_back(std::move(l));
  }
  result.keyframe_detections = std::move(by_keyframe);
  for (size_t k = 1; k < result.keyframes.size(); ++k) {
    result.distance_m +=
        (result.keyframes[k].p_world_cam - result.keyframes[k - 1].p_world_cam).norm();
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::vector<MapObserver> SelectObservers(const std::vector<KeyframeState>& keyframes,
                                         const std::vector<EnuFix>& fixes,
                                         double spacing_m,
                                         std::vector<int>* observer_of) {
  std::vector<MapObserver> observers;
  observer_of->assign(keyframes.size(), 0);
  Eigen::Vector3d last = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < keyframes.size(); ++k) {
    const KeyframeState& s = keyframes[k];
    if (observers.empty() || (s.p_world_cam - last).norm() >= spacing_m) {
      MapObserver o;
      o.t_ns = s.t_ns;
      o.p_world_cam = s.p_world_cam;
      const Eigen::AngleAxisd aa(s.q_world_cam);
      o.rotvec_world_cam = aa.angle() * aa.axis();
      o.p_world_fix = s.p_world_cam;
      const auto near =
          std::min_element(fixes.begin(), fixes.end(), [&](const EnuFix& a, const EnuFix& b) {
            return std::llabs(a.t_ns - s.t_ns) < std::llabs(b.t_ns - s.t_ns);
          });
      if (near != fixes.end()) o.p_world_fix = near->p_world;
      observers.push_back(o);
      last = s.p_world_cam;
    }
    (*observer_of)[k] = static_cast<int>(observers.size()) - 1;
  }
  return observers;
}

SemanticMap BuildSemanticMap(const Dataset& dataset,
                             const MappingResult& result,
                             double observer_spacing_m) {
  SemanticMap map;
  map.origin = dataset.origin;
  const GnssTrack gnss(dataset);
  std::vector<int> observer_of;
  map.observers = SelectObservers(result.keyframes, gnss.fixes(), observer_spacing_m, &observer_of);
  for (const SemanticLandmark& l : result.landmarks) {
    MapLandmark m;
    m.semantic_class = l.semantic_class;
    m.index = l.index;
    m.entity = l.track_id;  // numbered below
    m.p_world = l.PointInWorld(result.keyframes);
    for (const KeypointObservation& o : l.observations)
      m.observers.push_back(observer_of[o.keyframe]);
    std::sort(m.observers.begin(), m.observers.end());
    m.observers.erase(std::unique(m.observers.begin(), m.observers.end()), m.observers.end());
    map.landmarks.push_back(std::move(m));
  }
  for (const LaneLandmark& lane : result.lanes) {
    MapSpline m;
    m.semantic_class = lane.semantic_class;
    m.paint_left = lane.paint_left;
    m.tension = lane.spline.tension();
    m.control_points = lane.spline.control();
    for (const LaneSampleObservation& s : lane.samples)
      m.observers.push_back(observer_of[s.keyframe]);
    std::sort(m.observers.begin(), m.observers.end());
    m.observers.erase(std::unique(m.observers.begin(), m.observers.end()), m.observers.end());
    map.splines.push_back(std::move(m));
  }
  // In the order they were first seen: neighbours in the file are neighbours on the road, which
  // keeps the position and covisibility deltas short.
  const auto first_seen = [](const auto& a, const auto& b) {
    return a.observers.front() < b.observers.front();
  };
  std::stable_sort(map.landmarks.begin(), map.landmarks.end(), first_seen);
  std::stable_sort(map.splines.begin(), map.splines.end(), first_seen);
  // Entities numbered in the same order (merged tracks carry their group's track id).
  std::map<std::pair<int, int>, int> entity_of;
  for (MapLandmark& m : map.landmarks) {
    const auto key = std::make_pair(static_cast<int>(m.semantic_class), m.entity);
    m.entity = entity_of.emplace(key, static_cast<int>(entity_of.size())).first->second;
  }
  return map;
}

namespace {

// The true IMU position at t, linearly between the ground-truth states around it.
std::optional<Eigen::Vector3d> TrueImuPosition(const Dataset& d, int64_t t_ns) {
  const auto it = std::lower_bound(d.ground_truth.begin(), d.ground_truth.end(), t_ns,
                                   [](const GroundTruthState& s, int64_t t) { return s.t_ns < t; });
  if (it == d.ground_truth.end()) return std::nullopt;
  if (it->t_ns == t_ns || it == d.ground_truth.begin()) return it->p_world_imu;
  const auto before = std::prev(it);
  const double a =
      static_cast<double>(t_ns - before->t_ns) / static_cast<double>(it->t_ns - before->t_ns);
  return (1.0 - a) * before->p_world_imu + a * it->p_world_imu;
}

// Whether the receiver's solution at t was float: the last fix at or before t.
bool InFloat(const Dataset& d, int64_t t_ns) {
  const auto it = std::upper_bound(d.gnss.begin(), d.gnss.end(), t_ns,
                                   [](int64_t t, const GnssMeasurement& g) { return t < g.t_ns; });
  return it != d.gnss.begin() && std::prev(it)->fix == FixType::kFloat;
}

struct ErrorStats {
  double sum2 = 0.0, max = 0.0;
  int n = 0;
  void Add(double e) {
    sum2 += e * e;
    max = std::max(max, e);
    ++n;
  }
  nlohmann::json Json() const {
    return {{"rmse_m", n > 0 ? std::sqrt(sum2 / n) : 0.0}, {"max_m", max}, {"keyframes", n}};
  }
};

// The keyframe trajectory (of the IMU) against the truth: over the drive, where RTK was float
// and where it was not, and the worst mean over `window_s` (of ten keyframes at least: a car
// waiting at a light takes none).
}  // namespace

nlohmann::json TrajectoryErrors(const Dataset& dataset,
                                const std::vector<KeyframeState>& keyframes,
                                double window_s) {
  const SE3 T_cam_imu =
      Inverse(dataset.camera_calibration.T_body_cam) * dataset.imu_calibration.T_body_imu;
  ErrorStats all, in_float, outside;
  std::vector<std::pair<int64_t, double>> errors;
  for (const KeyframeState& k : keyframes) {
    const std::optional<Eigen::Vector3d> truth = TrueImuPosition(dataset, k.t_ns);
    if (!truth) continue;
    const double e = ((k.T_world_cam() * T_cam_imu).translation() - *truth).norm();
    all.Add(e);
    (InFloat(dataset, k.t_ns) ? in_float : outside).Add(e);
    errors.emplace_back(k.t_ns, e);
  }
  if (all.n == 0) return nullptr;
  double worst = 0.0, sum = 0.0;
  const int64_t window_ns = static_cast<int64_t>(window_s * 1e9);
  for (size_t first = 0, last = 0; last < errors.size(); ++last) {
    sum += errors[last].second;
    while (errors[last].first - errors[first].first > window_ns) sum -= errors[first++].second;
    if (last - first + 1 >= 10)
      worst = std::max(worst, sum / static_cast<double>(last - first + 1));
  }
  nlohmann::json j = all.Json();
  j["in_float"] = in_float.Json();
  j["outside_float"] = outside.Json();
  j["worst_window_mean_m"] = worst;
  j["window_s"] = window_s;
  return j;
}

Status WriteMappingReport(const Dataset& dataset,
                          const MappingResult& result,
                          const std::string& dir,
                          const MapSizes* map_sizes,
                          const MapErrors* map_errors,
                          const PlaneErrors* plane_errors,
                          const ReidentificationErrors* reidentification_errors) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{dir + ": cannot create folder: " + ec.message()};
  std::vector<std::pair<int64_t, SE3>> poses;
  for (const KeyframeState& k : result.keyframes) poses.emplace_back(k.t_ns, k.T_world_cam());
  if (Status s = WriteFileAtomic(dir + "/trajectory.tum", TumTrajectory(poses)); !s.ok()) return s;

  std::string csv = "track_id,index,class,x_m,y_m,z_m,observations\n";
  std::map<std::string, int> by_class;  // deep keypoints
  int classical_in_map = 0;
  for (const SemanticLandmark& l : result.landmarks) {
    const Eigen::Vector3d p = l.PointInWorld(result.keyframes);
    char line[160];
    std::snprintf(line, sizeof(line), "%d,%d,%s,%.4f,%.4f,%.4f,%zu\n", l.track_id, l.index,
                  SemanticClassName(l.semantic_class), p.x(), p.y(), p.z(), l.observations.size());
    csv += line;
    if (l.Classical()) {
      ++classical_in_map;
    } else {
      by_class[SemanticClassName(l.semantic_class)] += 1;
    }
  }
  if (Status s = WriteFileAtomic(dir + "/landmarks.csv", csv); !s.ok()) return s;

  nlohmann::json j;
  j["dataset"] = dataset.dir;
  j["frames"] = result.frames;
  j["keyframes"] = result.keyframes.size();
  j["landmark_candidates"] = result.landmark_candidates;
  j["landmarks"] = result.landmarks.size() - classical_in_map;
  j["landmarks_by_class"] = by_class;
  j["classical_points"] = {{"candidates", result.classical_candidates},
                           {"triangulated", result.classical_triangulated},
                           {"off_object", result.classical_off_object},
                           {"before_merging", result.reidentification.classical_before},
                           {"after_merging", result.reidentification.classical_after},
                           {"in_map", classical_in_map}};
  const std::map<std::string, int> plane_sources = result.initial_ground_planes.CountBySource();
  j["initial_ground_planes"] = plane_sources;
  j["seconds"] = result.seconds;
  for (const auto& [stage, seconds] : result.stage_seconds)
    j["stage_seconds"].push_back({{"stage", stage}, {"seconds", seconds}});
  j["distance_m"] = result.distance_m;
  const auto solve = [](const BatchSolveStats& s) {
    return nlohmann::json{{"iterations", s.iterations},
                          {"initial_cost", s.initial_cost},
                          {"final_cost", s.final_cost},
                          {"seconds", s.solve_time_s}};
  };
  j["gnss_inertial"] = solve(result.gnss_inertial.solve);
  j["bundle"] = solve(result.bundle.solve);
  j["bundle"]["reprojection_factors"] = result.bundle.reprojection_factors;
  j["bundle"]["ground_factors"] = result.bundle.ground_factors;
  j["bundle"]["vertical_factors"] = result.bundle.vertical_factors;
  j["bundle"]["panel_facing_factors"] = result.bundle.panel_facing_factors;
  j["bundle"]["upright_factors"] = result.bundle.upright_factors;
  j["bundle"]["road_contact_factors"] = result.bundle.road_contact_factors;
  j["bundle"]["level_across_factors"] = result.bundle.level_across_factors;
  j["bundle"]["lane_samples"] = result.bundle.lane_samples;
  j["lanes"] = {{"tracks", result.lane_summary.tracks},
                {"lanes", result.lane_summary.lanes},
                {"samples", result.lane_summary.samples},
                {"ambiguous", result.lane_summary.ambiguous},
                {"unassociated", result.lane_summary.unassociated},
                {"segments_cut", result.lane_summary.segments_cut},
                {"splines", result.lanes.size()}};
  j["reidentification"] = {{"entities_before", result.reidentification.entities_before},
                           {"entities_after", result.reidentification.entities_after}};
  j["merged_bundle"] = solve(result.merged_bundle.solve);
  std::string summary = "# Mapping " + dataset.dir + "\n\n";
  char line[256];
  std::snprintf(line, sizeof(line),
                "%d frames, %zu keyframes, %zu landmarks (of %d candidates) and %d classical "
                "points, %.1f s\n\n",
                result.frames, result.keyframes.size(), result.landmarks.size() - classical_in_map,
                result.landmark_candidates, classical_in_map, result.seconds);
  summary += line;
  summary += "| stage | seconds |\n|---|---|\n";
  for (const auto& [stage, seconds] : result.stage_seconds) {
    std::snprintf(line, sizeof(line), "| %s | %.1f |\n", stage.c_str(), seconds);
    summary += line;
  }
  summary += "\n";
  if (!dataset.ground_truth.empty()) {
    const nlohmann::json e = TrajectoryErrors(dataset, result.keyframes, 10.0);
    if (!e.is_null()) {
      j["trajectory_error"] = e;
      std::snprintf(
          line, sizeof(line),
          "| trajectory against ground truth | RMSE | max | keyframes |\n|---|---|---|---|"
          "\n| whole drive | %.4f m | %.4f m | %d |\n",
          e["rmse_m"].get<double>(), e["max_m"].get<double>(), e["keyframes"].get<int>());
      summary += line;
      for (const auto& [key, name] :
           {std::pair<const char*, const char*>{"outside_float", "RTK fixed"},
            {"in_float", "RTK float"}}) {
        if (e[key]["keyframes"].get<int>() == 0) continue;
        std::snprintf(line, sizeof(line), "| %s | %.4f m | %.4f m | %d |\n", name,
                      e[key]["rmse_m"].get<double>(), e[key]["max_m"].get<double>(),
                      e[key]["keyframes"].get<int>());
        summary += line;
      }
      std::snprintf(line, sizeof(line), "\nWorst mean error over 10 s: %.4f m\n\n",
                    e["worst_window_mean_m"].get<double>());
      summary += line;
    }
  }
  if (map_sizes != nullptr) {
    const double km = std::max(result.distance_m, 1.0) / 1000.0;
    j["map_bytes"] = {{"header", map_sizes->header},
                      {"observers", map_sizes->observers},
                      {"landmarks", map_sizes->landmarks},
                      {"splines", map_sizes->splines},
                      {"covisibility", map_sizes->covisibility},
                      {"total", map_sizes->total},
                      {"kb_per_km", map_sizes->total / 1024.0 / km}};
    std::snprintf(line, sizeof(line),
                  "| map section | header | observers | landmarks | splines | covisibility | "
                  "total | per km |\n|---|---|---|---|---|---|---|---|\n| bytes | %zu | %zu | "
                  "%zu | %zu | %zu | %zu | %.1f KB |\n\n",
                  map_sizes->header, map_sizes->observers, map_sizes->landmarks, map_sizes->splines,
                  map_sizes->covisibility, map_sizes->total, map_sizes->total / 1024.0 / km);
    summary += line;
  }
  if (map_errors != nullptr) {
    std::vector<Eigen::Vector2d> drive;
    for (const KeyframeState& k : result.keyframes) drive.push_back(k.p_world_cam.head<2>());
    std::vector<uchar> png;
    cv::imencode(".png", DrawMapErrors(*map_errors, drive), png);
    if (Status s = WriteFileAtomic(dir + "/errors.png", std::string(png.begin(), png.end()));
        !s.ok())
      return s;
    // The same points as a table, for a spreadsheet or a plot of one's own.
    std::string points = "kind,x_m,y_m,error_m\n";
    for (const auto& [kind, list] : {std::pair{"landmark", &map_errors->landmark_points},
                                     std::pair{"lane", &map_errors->lane_points}}) {
      for (const MapErrors::PointError& p : *list) {
        char row[96];
        std::snprintf(row, sizeof(row), "%s,%.3f,%.3f,%.4f\n", kind, p.xy.x(), p.xy.y(), p.error_m);
        points += row;
      }
    }
    if (Status s = WriteFileAtomic(dir + "/errors.csv", points); !s.ok()) return s;
    const auto stats = [](const MapErrors::Stats& s) {
      return nlohmann::json{
          {"count", s.count}, {"median_m", s.median_m}, {"rms_m", s.rms_m}, {"max_m", s.max_m}};
    };
    nlohmann::json& e = j["map_errors"];
    e["landmarks"] = stats(map_errors->landmarks);
    for (const auto& [name, s] : map_errors->landmarks_by_class)
      e["landmarks_by_class"][name] = stats(s);
    e["duplicated_keypoints"] = map_errors->duplicated_keypoints;
    e["classical_points_to_surface"] = stats(map_errors->classical);
    e["lanes"] = stats(map_errors->lanes);
    e["lanes_near_drive"] = stats(map_errors->lanes_near_drive);
    e["lanes_off_drive"] = stats(map_errors->lanes_off_drive);
    e["lane_length_m"] = map_errors->lane_length_m;
    e["lanes_within_20cm"] = map_errors->lanes_within_20cm;
    summary += "Where the errors lie: `errors.png`.\n\n";
    summary += "| map against the world | count | median | RMS | max |\n|---|---|---|---|---|\n";
    const auto row = [&](const std::string& what, const MapErrors::Stats& s) {
      std::snprintf(line, sizeof(line), "| %s | %d | %.3f m | %.3f m | %.3f m |\n", what.c_str(),
                    s.count, s.median_m, s.rms_m, s.max_m);
      summary += line;
    };
    row("landmarks", map_errors->landmarks);
    for (const auto& [name, s] : map_errors->landmarks_by_class) row("  " + name, s);
    if (map_errors->classical.count > 0)
      row("classical points, to their object's surface", map_errors->classical);
    row("lane splines, every 0.5 m", map_errors->lanes);
    row("  within " + std::to_string(static_cast<int>(MapErrors::kNearDriveM)) + " m of the drive",
        map_errors->lanes_near_drive);
    row("  farther (the next lane's far line)", map_errors->lanes_off_drive);
    std::snprintf(line, sizeof(line),
                  "\n%.0f m of lane splines, %.1f %% within 0.2 m of a contour; %d true keypoints "
                  "mapped twice (within 0.5 m)\n\n",
                  map_errors->lane_length_m, 100.0 * map_errors->lanes_within_20cm,
                  map_errors->duplicated_keypoints);
    summary += line;
  }
  if (plane_errors != nullptr) {
    const PlaneErrors& p = *plane_errors;
    j["plane_errors"] = {{"ground_keyframes", p.ground.keyframes},
                         {"ground_normal_median_deg", p.ground.normal_median_deg},
                         {"ground_normal_max_deg", p.ground.normal_max_deg},
                         {"ground_offset_median_m", p.ground.offset.median_m},
                         {"ground_offset_rms_m", p.ground.offset.rms_m},
                         {"ground_offset_max_m", p.ground.offset.max_m},
                         {"poles", p.poles.to_keypoints.count},
                         {"pole_distance_median_m", p.poles.to_keypoints.median_m},
                         {"pole_distance_max_m", p.poles.to_keypoints.max_m},
                         {"pole_to_true_plane_median_m", p.poles.to_true_plane.median_m},
                         {"pole_to_true_plane_max_m", p.poles.to_true_plane.max_m},
                         {"pole_true_off_plane_median_m", p.poles.true_off_plane.median_m}};
    summary += "| planes against the world | count | median | max |\n|---|---|---|---|\n";
    const auto ground_rows = [&](const std::string& what, const GroundPlaneErrors& g) {
      std::snprintf(line, sizeof(line), "| %s normal | %d keyframes | %.2f deg | %.2f deg |\n",
                    what.c_str(), g.keyframes, g.normal_median_deg, g.normal_max_deg);
      summary += line;
      std::snprintf(line, sizeof(line), "| %s offset | %d keyframes | %.3f m | %.3f m |\n",
                    what.c_str(), g.keyframes, g.offset.median_m, g.offset.max_m);
      summary += line;
    };
    ground_rows("ground", p.ground);
    nlohmann::json initial = nlohmann::json::object();
    for (const auto& [source, g] : p.initial_ground) {
      initial[GroundPlaneSourceName(source)] = {{"keyframes", g.keyframes},
                                                {"normal_median_deg", g.normal_median_deg},
                                                {"normal_max_deg", g.normal_max_deg},
                                                {"offset_median_m", g.offset.median_m},
                                                {"offset_max_m", g.offset.max_m}};
      if (g.keyframes > 0)
        ground_rows(std::string("initial ground (") + GroundPlaneSourceName(source) + ")", g);
    }
    j["plane_errors"]["initial_ground"] = initial;
    const auto pole_rows = [&](const std::string& what, const PlaneErrors::PoleErrors& e) {
      for (const auto& [row, stats] : {std::pair<const char*, const MapErrors::Stats&>{
                                           "farthest keypoint from the plane", e.to_keypoints},
                                       {"plane to the true plane, over the pole", e.to_true_plane},
                                       {"the true pole off its own plane", e.true_off_plane}}) {
        std::snprintf(line, sizeof(line), "| %s: %s | %d poles | %.3f m | %.3f m |\n", what.c_str(),
                      row, stats.count, stats.median_m, stats.max_m);
        summary += line;
      }
    };
    pole_rows("poles", p.poles);
    nlohmann::json by_class = nlohmann::json::object();
    for (const auto& [semantic_class, e] : p.poles_by_class) {
      by_class[SemanticClassName(semantic_class)] = {
          {"poles", e.to_keypoints.count},
          {"distance_median_m", e.to_keypoints.median_m},
          {"to_true_plane_median_m", e.to_true_plane.median_m},
          {"to_true_plane_max_m", e.to_true_plane.max_m},
          {"true_off_plane_median_m", e.true_off_plane.median_m}};
      pole_rows(std::string("  ") + SemanticClassName(semantic_class), e);
    }
    j["plane_errors"]["poles_by_class"] = by_class;
    summary += "\n";
  }
  if (reidentification_errors != nullptr) {
    const ReidentificationErrors& r = *reidentification_errors;
    j["reidentification_errors"] = {{"tracks", r.tracks},
                                    {"merged_pairs", r.merged_pairs},
                                    {"merged_right", r.merged_right},
                                    {"same_pairs", r.same_pairs},
                                    {"same_merged", r.same_merged},
                                    {"mapped_same_pairs", r.mapped_same_pairs},
                                    {"mapped_same_merged", r.mapped_same_merged},
                                    {"precision", r.Precision()},
                                    {"recall", r.Recall()},
                                    {"mapped_recall", r.MappedRecall()}};
    summary += "| re-identification against the truth | pairs of tracks | share |\n|---|---|---|\n";
    std::snprintf(line, sizeof(line),
                  "| precision: merged pairs of one entity | %d of %d | %.2f %% |\n",
                  r.merged_right, r.merged_pairs, 100.0 * r.Precision());
    summary += line;
    std::snprintf(line, sizeof(line),
                  "| recall: pairs of one entity merged | %d of %d | %.2f %% |\n", r.same_merged,
                  r.same_pairs, 100.0 * r.Recall());
    summary += line;
    std::snprintf(line, sizeof(line),
                  "| recall, both tracks in the map (else one entity mapped twice) | %d of %d | "
                  "%.2f %% |\n",
                  r.mapped_same_merged, r.mapped_same_pairs, 100.0 * r.MappedRecall());
    summary += line;
    std::snprintf(line, sizeof(line),
                  "\n%d entity tracks judged, each by the true entity its detections matched in "
                  "most keyframes\n\n",
                  r.tracks);
    summary += line;
  }
  summary += "| class | landmarks |\n|---|---|\n";
  for (const auto& [name, count] : by_class)
    summary += "| " + name + " | " + std::to_string(count) + " |\n";
  std::snprintf(line, sizeof(line),
                "\n%d classical points (GFTT corners inside pole objects, kept descriptor-less): "
                "%d tracked, %d triangulated, %d off their object, %d after merging\n",
                classical_in_map, result.classical_candidates, result.classical_triangulated,
                result.classical_off_object, result.reidentification.classical_after);
  summary += line;
  summary += "\nInitial ground planes (Sec. II-F) by source:";
  for (const auto& [source, count] : plane_sources)
    summary += " " + std::to_string(count) + " " + source;
  summary += "\n";
  if (Status s = WriteFileAtomic(dir + "/report.json", j.dump(2) + "\n"); !s.ok()) return s;
  return WriteFileAtomic(dir + "/summary.md", summary);
}

}  // namespace semroad
