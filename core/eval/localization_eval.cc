#include "core/eval/localization_eval.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/file_io.h"
#include "core/eval/perception_eval.h"
#include "core/geometry/point_grid.h"
#include "core/io/tum.h"
#include "core/plot/png.h"
#include "core/plot/top_view_canvas.h"

namespace semroad {
namespace {

// The true IMU pose at t, between the ground truth's states; empty outside them.
std::optional<SE3> TruthPoseAt(const std::vector<GroundTruthState>& truth, int64_t t) {
  const auto it = std::lower_bound(truth.begin(), truth.end(), t,
                                   [](const GroundTruthState& s, int64_t v) { return s.t_ns < v; });
  if (it == truth.end() || (it == truth.begin() && it->t_ns != t)) return std::nullopt;
  const SE3 b = MakeSE3(it->q_world_imu, it->p_world_imu);
  if (it->t_ns == t) return b;
  const GroundTruthState& a = *(it - 1);
  return Interpolate(MakeSE3(a.q_world_imu, a.p_world_imu), b,
                     static_cast<double>(t - a.t_ns) / static_cast<double>(it->t_ns - a.t_ns));
}

// The horizontal direction a camera looks in.
Eigen::Vector2d Heading(const Eigen::Matrix3d& R_world_cam) {
  return R_world_cam.col(2).head<2>().normalized();
}

bool OnMapAt(const MapObserver& o, const SE3& T_world_cam, const OnMapOptions& options) {
  if ((o.p_world_cam - T_world_cam.translation()).head<2>().norm() > options.radius_m) return false;
  const double angle = o.rotvec_world_cam.norm();
  const Eigen::Matrix3d R_observer =
      angle > 0 ? Eigen::AngleAxisd(angle, o.rotvec_world_cam / angle).toRotationMatrix()
                : Eigen::Matrix3d::Identity();
  return Heading(R_observer).dot(Heading(T_world_cam.linear())) >=
         std::cos(options.max_heading_deg * M_PI / 180.0);
}

double Seconds(const LocalizationRun& run, int64_t t) {
  return SecondsFromNs(t - run.frames.front().t_ns);
}

const cv::Scalar kStateColor[kNumLocalizerStates] = {
    {160, 160, 160}, {0, 140, 255}, {230, 180, 60}, {60, 170, 40}};  // BGR

cv::Scalar ErrorColor(double e) {
  if (!(e < 0.1)) {
    if (e < 0.3) return {0, 200, 230};
    if (e < 1.0) return {0, 120, 255};
    return {30, 30, 220};
  }
  return {60, 170, 40};
}

int PointKindOf(SemanticClass c) {
  if (c == SemanticClass::kLaneDashed) return 3;
  switch (GroupOfClass(c)) {
    case PerceptionGroup::kPoles:
      return 0;
    case PerceptionGroup::kSigns:
      return 1;
    default:
      return 2;
  }
}

nlohmann::json StatsJson(const ErrorStats& s) {
  return {{"frames", s.frames},
          {"rmse_m", std::isfinite(s.rmse_m) ? nlohmann::json(s.rmse_m) : nlohmann::json()},
          {"max_m", std::isfinite(s.max_m) ? nlohmann::json(s.max_m) : nlohmann::json()}};
}

std::string Format(const char* format, double v) {
  if (!std::isfinite(v)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, v);
  return buffer;
}

cv::Mat DrawTimeline(const LocalizationRun& run, const LocalizationErrors& errors) {
  const int width = 1200, band = 40, plot = 300, margin = 50;
  cv::Mat image(band + plot + 2 * margin, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const double span = std::max(Seconds(run, run.frames.back().t_ns), 1e-3);
  const auto x_of = [&](double s) {
    return margin + static_cast<int>((width - 2 * margin) * s / span);
  };
  for (size_t i = 0; i < run.frames.size(); ++i) {
    const int x0 = x_of(Seconds(run, run.frames[i].t_ns));
    const int x1 = i + 1 < run.frames.size() ? x_of(Seconds(run, run.frames[i + 1].t_ns)) : x0 + 1;
    cv::rectangle(image, cv::Point(x0, margin), cv::Point(std::max(x1, x0 + 1), margin + band),
                  kStateColor[static_cast<int>(run.frames[i].state)], cv::FILLED);
  }
  // The error on a log scale from 1 cm to 100 m.
  const int top = margin + band + 10, bottom = margin + band + plot;
  const auto y_of = [&](double e) {
    const double u = (std::log10(std::clamp(e, 0.01, 100.0)) + 2.0) / 4.0;
    return bottom - static_cast<int>(u * (bottom - top));
  };
  for (double e : {0.01, 0.1, 1.0, 10.0, 100.0}) {
    cv::line(image, cv::Point(margin, y_of(e)), cv::Point(width - margin, y_of(e)),
             cv::Scalar(220, 220, 220), 1);
    cv::putText(image,
                Format(e < 0.1 ? "%.2f m"
                       : e < 1 ? "%.1f m"
                               : "%.0f m",
                       e),
                cv::Point(2, y_of(e) + 4), cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0), 1);
  }
  cv::Point previous(-1, -1);
  for (size_t i = 0; i < run.frames.size(); ++i) {
    const double e = errors.error_m[i];
    if (!std::isfinite(e)) {
      previous = cv::Point(-1, -1);
      continue;
    }
    const cv::Point p(x_of(Seconds(run, run.frames[i].t_ns)), y_of(e));
    if (previous.x >= 0) cv::line(image, previous, p, ErrorColor(e), 1, cv::LINE_AA);
    previous = p;
  }
  for (int s = 0; s < kNumLocalizerStates; ++s) {
    const cv::Point at(margin + 200 * s, 30);
    cv::rectangle(image, at + cv::Point(0, -10), at + cv::Point(12, 2), kStateColor[s], cv::FILLED);
    cv::putText(image, LocalizerStateName(static_cast<LocalizerState>(s)), at + cv::Point(16, 0),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1);
  }
  cv::putText(image, "absolute error (log) over " + Format("%.0f", span) + " s",
              cv::Point(margin, bottom + 30), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0),
              1);
  return image;
}

cv::Mat DrawErrorMap(const Dataset& dataset,
                     const LocalizationRun& run,
                     const LocalizationErrors& errors) {
  Eigen::AlignedBox2d box;
  for (const GroundTruthState& s : dataset.ground_truth) box.extend(s.p_world_imu.head<2>());
  TopViewCanvas canvas = TopViewCanvas::Around(box, 20.0, 2.0, 1600);
  std::vector<Eigen::Vector2d> path;
  for (size_t i = 0; i < dataset.ground_truth.size(); i += 20)
    path.push_back(dataset.ground_truth[i].p_world_imu.head<2>());
  canvas.Polyline(path, cv::Scalar(200, 200, 200), 5);
  for (size_t i = 0; i < run.frames.size(); ++i) {
    if (!run.frames[i].has_pose || !std::isfinite(errors.error_m[i])) continue;
    canvas.Dot(run.frames[i].T_world_imu.translation().head<2>(), 2.0,
               ErrorColor(errors.error_m[i]));
  }
  DrawLegend(canvas.image(),
             {{"error < 0.1 m", ErrorColor(0.0)},
              {"0.1 - 0.3 m", ErrorColor(0.2)},
              {"0.3 - 1 m", ErrorColor(0.5)},
              {">= 1 m", ErrorColor(2.0)},
              {"true path", cv::Scalar(200, 200, 200)}},
             canvas.scale());
  return canvas.image();
}

}  // namespace

const char* const kPointKindNames[kPointKinds] = {"poles",        "signs",        "ground_signs",
                                                  "dash_corners", "lane_samples", "feature_points"};

std::array<int, kPointKinds> PointKindsOf(const LocalizedFrame& f) {
  std::array<int, kPointKinds> kinds{};
  for (int c = 0; c < kNumSemanticClasses; ++c)
    kinds[PointKindOf(static_cast<SemanticClass>(c))] += f.points_by_class[c];
  kinds[4] = f.spline_samples;
  kinds[5] = f.feature_points;
  return kinds;
}

ErrorStats RmseOf(const std::vector<double>& errors) {
  ErrorStats s;
  double sum = 0.0, max = 0.0;
  for (double e : errors) {
    if (!std::isfinite(e)) continue;
    ++s.frames;
    sum += e * e;
    max = std::max(max, e);
  }
  if (s.frames > 0) {
    s.rmse_m = std::sqrt(sum / s.frames);
    s.max_m = max;
  }
  return s;
}

Result<LocalizationErrors> EvaluateLocalization(const Dataset& dataset,
                                                const LocalizationRun& run,
                                                const std::vector<MapObserver>* observers,
                                                const OnMapOptions& on_map) {
  if (dataset.ground_truth.empty())
    return Error{dataset.dir + ": no ground truth (mav0/state_groundtruth_estimate0) to judge by"};
  LocalizationErrors out;
  const SE3 T_imu_cam =
      Inverse(dataset.imu_calibration.T_body_imu) * dataset.camera_calibration.T_body_cam;
  std::array<std::vector<double>, kNumLocalizerStates> by_state;
  std::vector<double> after, after_on_map;
  bool locked = false, in_false_lock = false;
  for (const LocalizedFrame& f : run.frames) {
    double e = std::nan("");
    if (f.has_pose) {
      if (const auto truth = TruthPoseAt(dataset.ground_truth, f.t_ns))
        e = (f.T_world_imu.translation() - truth->translation()).norm();
    }
    out.error_m.push_back(e);
    if (observers != nullptr) {
      const std::optional<SE3> truth = TruthPoseAt(dataset.ground_truth, f.t_ns);
      out.on_map.push_back(
          truth && std::any_of(observers->begin(), observers->end(), [&](const MapObserver& o) {
            return OnMapAt(o, *truth * T_imu_cam, on_map);
          }));
    }
    by_state[static_cast<int>(f.state)].push_back(e);
    const bool tight = f.state == LocalizerState::kTightTracking;
    if (tight && !locked) {
      locked = true;
      if (run.first_fix_ns >= 0) out.first_tight_s = SecondsFromNs(f.t_ns - run.first_fix_ns);
    }
    if (locked) after.push_back(e);
    if (locked && !out.on_map.empty() && out.on_map.back()) after_on_map.push_back(e);
    const bool false_lock = tight && std::isfinite(e) && e > out.false_lock_m;
    out.false_lock_frames += false_lock;
    out.false_locks += false_lock && !in_false_lock;
    in_false_lock = false_lock;
  }
  for (int s = 0; s < kNumLocalizerStates; ++s) {
    out.by_state[s] = RmseOf(by_state[s]);
    out.by_state[s].frames = static_cast<int>(by_state[s].size());
  }
  out.all = RmseOf(out.error_m);
  out.after_lock = RmseOf(after);
  out.after_lock_on_map = RmseOf(after_on_map);
  return out;
}

void JudgeAssociations(const Dataset& dataset,
                       const LocalizationRun& run,
                       const SemanticMap& given_map,
                       const WorldTruth& truth,
                       LocalizationErrors* errors) {
  constexpr double kLooseGatePx = 30.0, kRangeM = 100.0;
  const double kCrowdedPx = PerceptionEvalOptions{}.match_px;
  const SemanticMap map = MapInFrameOf(given_map, dataset.origin);  // as RunLocalization has it
  std::vector<Eigen::Vector2d> xy;
  for (const WorldTruth::Keypoint& k : truth.keypoints) xy.push_back(k.p_world.head<2>());
  const PointGrid2d grid(std::move(xy), kRangeM);
  // Each landmark's true point: the nearest keypoint of its kind, within kMatchedM.
  std::vector<const WorldTruth::Keypoint*> true_point(map.landmarks.size(), nullptr);
  for (size_t l = 0; l < map.landmarks.size(); ++l) {
    const MapLandmark& m = map.landmarks[l];
    const WorldTruth::Keypoint* k = NearestKeypoint(truth, m.semantic_class, m.index, m.p_world);
    if (k != nullptr && (k->p_world - m.p_world).norm() <= MapErrors::kMatchedM) true_point[l] = k;
  }
  const PinholeRadtanCamera& camera = dataset.camera_calibration.camera;
  const SE3 T_imu_cam =
      Inverse(dataset.imu_calibration.T_body_imu) * dataset.camera_calibration.T_body_cam;
  std::array<LocalizationErrors::Associations, kNumLocalizerStates> counts{};
  for (const LocalizedFrame& f : run.frames) {
    if (f.point_associations.empty()) continue;
    const std::optional<SE3> T_world_imu = TruthPoseAt(dataset.ground_truth, f.t_ns);
    if (!T_world_imu) continue;
    const SE3 T_cam_world = Inverse(*T_world_imu * T_imu_cam);
    const std::vector<int> near = grid.Within(T_world_imu->translation().head<2>(), kRangeM);
    LocalizationErrors::Associations& c = counts[static_cast<int>(f.state)];
    for (const PointAssociation& a : f.point_associations) {
      const WorldTruth::Keypoint* own = true_point[a.landmark];
      if (own == nullptr) {
        ++c.unjudged;
        continue;
      }
      // The true keypoint of the landmark's kind whose projection lies nearest the detection,
      // and the runner-up's distance.
      const WorldTruth::Keypoint* nearest = nullptr;
      double best = kLooseGatePx, second = std::numeric_limits<double>::infinity();
      for (int i : near) {
        const WorldTruth::Keypoint& k = truth.keypoints[i];
        if (k.semantic_class != own->semantic_class || k.index != own->index) continue;
        const std::optional<Eigen::Vector2d> px = camera.Project(T_cam_world * k.p_world);
        if (!px) continue;
        const double d = (*px - a.pixel).norm();
        if (d < best) {
          second = best;
          best = d;
          nearest = &k;
        } else {
          second = std::min(second, d);
        }
      }
      // Two true points nearly as near (a far dash's two ends, each with a corner of the index)
      // name neither.
      if (nearest != nullptr && second - best < kCrowdedPx) {
        ++c.unjudged;
        continue;
      }
      ++c.judged;
      c.right += nearest == own;
    }
  }
  errors->associations = counts;
}

Status WriteLocalizationReport(const Dataset& dataset,
                               const LocalizationRun& run,
                               const LocalizationErrors* errors,
                               const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{dir + ": cannot create folder: " + ec.message()};

  std::vector<std::pair<int64_t, SE3>> poses;
  for (const LocalizedFrame& f : run.frames)
    if (f.has_pose) poses.emplace_back(f.t_ns, f.T_world_imu);
  if (Status s = WriteFileAtomic(dir + "/trajectory.tum", TumTrajectory(poses)); !s.ok()) return s;

  // Per frame: what the localizer did, and where the time went.
  std::string csv =
      "t_s,timestamp_ns,state,poles,signs,ground,dash_corners,lanes,spline_samples,feature_points,"
      "ambiguous,"
      "point_sigmas,correction_m,gps_used,gps_gated,perception_ms,map_query_ms,local_search_ms,"
      "optimization_ms,latency_ms,error_m,reason\n";
  std::array<std::array<int64_t, kPointKinds>, kNumLocalizerStates> points{};
  std::array<int, kNumLocalizerStates> frames_in{};
  double sum_perception = 0, sum_query[kNumLocalizerStates] = {0}, sum_search = 0, sum_opt = 0;
  int searches = 0;
  double max_latency = 0.0;
  for (size_t i = 0; i < run.frames.size(); ++i) {
    const LocalizedFrame& f = run.frames[i];
    const int s = static_cast<int>(f.state);
    ++frames_in[s];
    const std::array<int, kPointKinds> kinds = PointKindsOf(f);
    for (int k = 0; k < kPointKinds; ++k) points[s][k] += kinds[k];
    const double latency =
        run.perception_s[i] + f.map_query_s + f.local_search_s + f.optimization_s;
    max_latency = std::max(max_latency, latency);
    sum_perception += run.perception_s[i];
    sum_query[s] += f.map_query_s;
    sum_search += f.local_search_s;
    searches += f.searched;
    sum_opt += f.optimization_s;
    std::string reason = f.reason;
    std::replace(reason.begin(), reason.end(), ',', ';');
    // The fixed-width fields, then the reason, of any length.
    char line[320];
    std::snprintf(line, sizeof(line),
                  "%.3f,%lld,%s,%d,%d,%d,%d,%d,%d,%d,%d,%s,%.4f,%d,%d,%.2f,%.3f,%.2f,%.2f,%.2f,%s,",
                  Seconds(run, f.t_ns), static_cast<long long>(f.t_ns), LocalizerStateName(f.state),
                  kinds[0], kinds[1], kinds[2], kinds[3], f.lane_detections, f.spline_samples,
                  f.feature_points, f.ambiguous,
                  f.point_sigmas ? Format("%.2f", *f.point_sigmas).c_str() : "", f.correction_m,
                  f.gps_used, f.gps_gated, 1e3 * run.perception_s[i], 1e3 * f.map_query_s,
                  1e3 * f.local_search_s, 1e3 * f.optimization_s, 1e3 * latency,
                  errors ? Format("%.4f", errors->error_m[i]).c_str() : "");
    csv += line + reason + "\n";
  }
  if (Status s = WriteFileAtomic(dir + "/states.csv", csv); !s.ok()) return s;

  const int n = static_cast<int>(run.frames.size());
  nlohmann::json stats;
  stats["dataset"] = dataset.dir;
  stats["frames"] = n;
  stats["drive_s"] = run.drive_seconds;
  stats["wall_s"] = run.seconds;
  stats["processing_s"] = run.ProcessingSeconds();
  stats["real_time_factor"] = run.drive_seconds / std::max(run.ProcessingSeconds(), 1e-9);
  stats["map"] = {{"observers", run.map_observers},
                  {"landmarks", run.map_landmarks},
                  {"splines", run.map_splines}};
  for (int s = 0; s < kNumLocalizerStates; ++s) {
    nlohmann::json state = {{"frames", frames_in[s]},
                            {"share", n > 0 ? static_cast<double>(frames_in[s]) / n : 0.0}};
    nlohmann::json used;
    for (int k = 0; k < kPointKinds; ++k) used[kPointKindNames[k]] = points[s][k];
    state["points_used"] = used;
    state["map_query_ms_mean"] = frames_in[s] > 0 ? 1e3 * sum_query[s] / frames_in[s] : 0.0;
    if (errors) state["error"] = StatsJson(errors->by_state[s]);
    if (errors && errors->associations) {
      const LocalizationErrors::Associations& a = (*errors->associations)[s];
      state["associations"] = {{"judged", a.judged},
                               {"right", a.right},
                               {"unjudged", a.unjudged},
                               {"precision", a.judged > 0 ? nlohmann::json(1.0 * a.right / a.judged)
                                                          : nlohmann::json()}};
    }
    stats["states"][LocalizerStateName(static_cast<LocalizerState>(s))] = state;
  }
  stats["time_ms"] = {{"perception_mean", n > 0 ? 1e3 * sum_perception / n : 0.0},
                      {"local_search_mean", searches > 0 ? 1e3 * sum_search / searches : 0.0},
                      {"local_searches", searches},
                      {"optimization_mean", n > 0 ? 1e3 * sum_opt / n : 0.0},
                      {"latency_max", 1e3 * max_latency}};
  if (errors) {
    stats["error"] = {{"all", StatsJson(errors->all)},
                      {"after_first_tight_lock", StatsJson(errors->after_lock)},
                      {"first_tight_lock_after_first_fix_s",
                       std::isfinite(errors->first_tight_s) ? nlohmann::json(errors->first_tight_s)
                                                            : nlohmann::json()},
                      {"false_lock_m", errors->false_lock_m},
                      {"false_locks", errors->false_locks},
                      {"false_lock_frames", errors->false_lock_frames}};
  }
  if (run.restart_ns >= 0) stats["restart_s"] = Seconds(run, run.restart_ns);
  if (Status s = WriteFileAtomic(dir + "/stats.json", stats.dump(2) + "\n"); !s.ok()) return s;

  // The paper's Tables III and IV for this drive.
  std::string md = "# Localization of " + dataset.dir + "\n\n";
  md += Format("%.0f", run.drive_seconds) + " s of driving, " + std::to_string(n) +
        " frames, localized in " + Format("%.1f", run.ProcessingSeconds()) + " s of processing (" +
        Format("%.1f", run.drive_seconds / std::max(run.ProcessingSeconds(), 1e-9)) +
        "x real time on one core).\n\n";
  md +=
      "| state | frames | share | RMSE | max | poles | signs | ground signs | dash corners | "
      "lane samples | feature points |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (int s = 0; s < kNumLocalizerStates; ++s) {
    const auto& p = points[s];
    md += std::string("| ") + LocalizerStateName(static_cast<LocalizerState>(s)) + " | " +
          std::to_string(frames_in[s]) + " | " +
          Format("%.1f %%", n > 0 ? 100.0 * frames_in[s] / n : 0.0) + " | " +
          (errors ? Format("%.3f m", errors->by_state[s].rmse_m) : "-") + " | " +
          (errors ? Format("%.3f m", errors->by_state[s].max_m) : "-") + " | " +
          std::to_string(p[0]) + " | " + std::to_string(p[1]) + " | " + std::to_string(p[2]) +
          " | " + std::to_string(p[3]) + " | " + std::to_string(p[4]) + " | " +
          std::to_string(p[5]) + " |\n";
  }
  if (errors) {
    md += "\nAbsolute error (no alignment): all frames with a pose " +
          Format("%.3f m", errors->all.rmse_m) + " RMSE (max " +
          Format("%.3f m", errors->all.max_m) + "); from the first tight lock (" +
          Format("%.1f s", errors->first_tight_s) + " after the first GPS fix) " +
          Format("%.3f m", errors->after_lock.rmse_m) + " (max " +
          Format("%.3f m", errors->after_lock.max_m) + "); " + std::to_string(errors->false_locks) +
          " false locks (" + std::to_string(errors->false_lock_frames) +
          " tight frames more than " + Format("%.1f m", errors->false_lock_m) + " off).\n";
  }
  if (errors && errors->associations) {
    md +=
        "\nMap point associations against the world (right: the landmark's true point projects "
        "from the true pose nearest the detection of all of its kind; unjudged: a landmark with "
        "no true point within 0.5 m, or two true points about as near the detection):";
    for (const LocalizerState s :
         {LocalizerState::kTightTracking, LocalizerState::kLooseTracking}) {
      const LocalizationErrors::Associations& a = (*errors->associations)[static_cast<int>(s)];
      md += std::string(" ") + LocalizerStateName(s) + " " + std::to_string(a.right) + " of " +
            std::to_string(a.judged) + " right (" +
            Format("%.2f %%", a.judged > 0 ? 100.0 * a.right / a.judged : std::nan("")) + "), " +
            std::to_string(a.unjudged) + " unjudged" +
            (s == LocalizerState::kTightTracking ? ";" : ".\n");
    }
  }
  md += "\nTime per frame: perception " + Format("%.1f ms", n > 0 ? 1e3 * sum_perception / n : 0) +
        ", map query in tight tracking " +
        Format("%.3f ms", frames_in[3] > 0 ? 1e3 * sum_query[3] / frames_in[3] : 0) +
        ", local search " + Format("%.1f ms", searches > 0 ? 1e3 * sum_search / searches : 0) +
        " (" + std::to_string(searches) + " searches), optimization " +
        Format("%.1f ms", n > 0 ? 1e3 * sum_opt / n : 0) + ".\n";
  if (Status s = WriteFileAtomic(dir + "/summary.md", md); !s.ok()) return s;
  if (errors == nullptr) return OkStatus();
  if (Status s = WritePng(DrawTimeline(run, *errors), dir + "/timeline.png"); !s.ok()) return s;
  return WritePng(DrawErrorMap(dataset, run, *errors), dir + "/errors.png");
}

}  // namespace semroad
