#include "core/pointmap/point_map_builder.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/common/check.h"
#include "core/common/file_io.h"
#include "core/estimation/gnss_track.h"
#include "core/io/messages.h"
#include "core/mapping/mapping_pipeline.h"

namespace semroad {
namespace {

double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// One followed corner: its observations (as a landmark, for the triangulation) and the
// descriptors of the keyframes that could describe it.
struct CornerTrack {
  SemanticLandmark landmark;
  std::vector<std::pair<int, BriskDescriptor>> descriptors;  // (keyframe, descriptor)
};

}  // namespace

std::string PointMapOptions::Check() const {
  if (const std::string t = tracker.Check(); !t.empty()) return "tracker: " + t;
  if (const std::string t = triangulation.Check(); !t.empty()) return "triangulation: " + t;
  if (!(descriptor_size_px > 0.0)) return "descriptor_size_px: expected > 0";
  if (min_observations < 2) return "min_observations: expected >= 2";
  if (!(observer_spacing_m > 0.0)) return "observer_spacing_m: expected > 0";
  if (threads < 1) return "threads: expected >= 1";
  if (const std::string b = bundle.Check(); !b.empty()) return "bundle: " + b;
  if (!bundle.classical_points) return "bundle: classical_points must be on";
  return "";
}

Result<std::vector<KeyframeState>> ReadKeyframeTrajectory(const std::string& path,
                                                          const Dataset& dataset) {
  Result<std::string> text = ReadFile(path);
  if (!text.ok()) return text.error();
  std::vector<KeyframeState> out;
  std::istringstream in(text.value());
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    const auto fail = [&](const std::string& why) {
      return Error{path + ":" + std::to_string(number) + ": " + why};
    };
    double v[8];
    const char* at = line.c_str();
    for (int i = 0; i < 8; ++i) {
      char* end = nullptr;
      v[i] = std::strtod(at, &end);
      if (end == at || !std::isfinite(v[i]))
        return fail("expected 8 numbers (t x y z qx qy qz qw), field " + std::to_string(i + 1) +
                    " is not one");
      at = end;
    }
    while (*at == ' ' || *at == '\t' || *at == '\r') ++at;
    if (*at != '\0') return fail("more than 8 fields");
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3) return fail("the quaternion is not of unit length");
    const int64_t t_ns = static_cast<int64_t>(std::llround(v[0] * 1e9));
    const auto frame = std::lower_bound(dataset.frames.begin(), dataset.frames.end(), t_ns,
                                        [](const CameraFrame& f, int64_t t) { return f.t_ns < t; });
    int64_t best = -1;
    for (auto it : {frame, frame == dataset.frames.begin() ? frame : frame - 1})
      if (it != dataset.frames.end() &&
          (best < 0 || std::llabs(it->t_ns - t_ns) < std::llabs(best - t_ns)))
        best = it->t_ns;
    if (best < 0 || std::llabs(best - t_ns) > 1000000)
      return fail("no frame of " + dataset.dir + " within 1 ms of " + std::to_string(v[0]) + " s");
    if (!out.empty() && best <= out.back().t_ns) return fail("times must increase");
    KeyframeState k;
    k.t_ns = best;
    k.q_world_cam = q.normalized();
    k.p_world_cam = {v[1], v[2], v[3]};
    out.push_back(k);
  }
  if (out.size() < 2) return Error{path + ": fewer than two poses"};
  return out;
}

Result<PointMapBuild> BuildPointMap(const Dataset& dataset,
                                    const std::vector<KeyframeState>& mapping_keyframes,
                                    const PointMapOptions& options,
                                    std::ostream& progress) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  const auto start = std::chrono::steady_clock::now();
  PointMapBuild build;
  std::vector<KeyframeState> keyframes = mapping_keyframes;
  if (options.adjust) {
    std::vector<int64_t> times;
    for (const KeyframeState& k : mapping_keyframes) times.push_back(k.t_ns);
    Result<std::vector<KeyframeState>> states =
        InitialStatesFromGnss(dataset, times, options.gnss_inertial);
    if (!states.ok()) return states.error();
    if (Result<GnssInertialSummary> gi =
            RefineGnssInertial(dataset, options.gnss_inertial, &states.value());
        !gi.ok())
      return gi.error();
    keyframes = build.gnss_inertial = std::move(states.value());
    build.stage_seconds.emplace_back("GNSS-inertial trajectory", Since(start));
  }
  build.keyframes = static_cast<int>(keyframes.size());
  for (size_t k = 1; k < keyframes.size(); ++k)
    build.distance_m += (keyframes[k].p_world_cam - keyframes[k - 1].p_world_cam).norm();
  std::map<int64_t, size_t> frame_at;
  for (size_t i = 0; i < dataset.frames.size(); ++i) frame_at[dataset.frames[i].t_ns] = i;
  for (const KeyframeState& k : keyframes)
    if (!frame_at.count(k.t_ns))
      return Error{dataset.dir + ": no frame at keyframe time " + std::to_string(k.t_ns) + " ns"};

  // Tracking: every keyframe's corners followed from the previous keyframe's.
  const PinholeRadtanCamera& camera = dataset.camera_calibration.camera;
  FrameTracker tracker(camera, GroundPlaneFromExtrinsics(dataset.camera_calibration.T_body_cam),
                       options.tracker);
  PointDescriber describer(options.descriptor_size_px);
  std::vector<CornerTrack> tracks;
  std::map<int, size_t> track_of_id;
  const auto read = [&](size_t k) -> cv::Mat {
    const CameraFrame& f = dataset.frames[frame_at.at(keyframes[k].t_ns)];
    return cv::imread(dataset.dir + "/mav0/cam0/data/" + f.filename, cv::IMREAD_COLOR);
  };
  std::future<cv::Mat> next = std::async(std::launch::async, read, 0);
  int reported = 0;
  for (size_t k = 0; k < keyframes.size(); ++k) {
    cv::Mat image = next.get();
    if (k + 1 < keyframes.size()) next = std::async(std::launch::async, read, k + 1);
    if (image.empty()) {
      return Error{dataset.dir + "/mav0/cam0/data/" +
                   dataset.frames[frame_at.at(keyframes[k].t_ns)].filename +
                   ": cannot read the frame"};
    }
    const SE3 T_cam_prevcam =
        k == 0 ? SE3::Identity()
               : Inverse(keyframes[k].T_world_cam()) * keyframes[k - 1].T_world_cam();
    const TrackedFrame tracked = tracker.Track(image, FrameDetections{}, T_cam_prevcam);
    cv::Mat gray;
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
    std::vector<Eigen::Vector2d> pixels;
    for (const TrackedPoint& p : tracked.points) pixels.push_back(p.pixel);
    const std::vector<std::optional<BriskDescriptor>> described = describer.Describe(gray, pixels);
    for (size_t i = 0; i < tracked.points.size(); ++i) {
      const auto [it, added] = track_of_id.try_emplace(tracked.points[i].track_id, tracks.size());
      if (added) {
        tracks.emplace_back();
        tracks.back().landmark.track_id = tracked.points[i].track_id;
        tracks.back().landmark.index = kClassicalPointIndex;
        tracks.back().landmark.corner_id = tracked.points[i].track_id;
      }
      CornerTrack& t = tracks[it->second];
      t.landmark.observations.push_back({static_cast<int>(k), pixels[i], 1.0});  // GFTT sigma
      ++build.observations;
      if (described[i]) {
        t.descriptors.emplace_back(static_cast<int>(k), *described[i]);
        ++build.described;
      }
    }
    const int percent = static_cast<int>(100 * (k + 1) / keyframes.size());
    if (percent >= reported + 10 || k + 1 == keyframes.size()) {
      reported = percent;
      progress << "  point map: tracked " << (k + 1) << "/" << keyframes.size() << " keyframes, "
               << tracks.size() << " corners\n";
    }
  }
  build.tracks = static_cast<int>(tracks.size());
  build.stage_seconds.emplace_back("track and describe", Since(start));

  // Triangulation against the trajectory, refined by the reprojections (poses held).
  const auto triangulate_start = std::chrono::steady_clock::now();
  tracks.erase(std::remove_if(tracks.begin(), tracks.end(),
                              [&](const CornerTrack& t) {
                                return static_cast<int>(t.landmark.observations.size()) <
                                       options.min_observations;
                              }),
               tracks.end());
  std::vector<SemanticLandmark> landmarks;
  for (const CornerTrack& t : tracks) landmarks.push_back(t.landmark);
  TriangulateLandmarks(keyframes, camera, options.triangulation, &landmarks, options.threads);
  build.stage_seconds.emplace_back("triangulate", Since(triangulate_start));
  if (options.adjust) {
    // The conventional mapping's adjustment: poses and corners together, with GNSS and IMU;
    // then the corners again on the adjusted poses (observations beyond 2 px dropped anew).
    const auto adjust_start = std::chrono::steady_clock::now();
    for (SemanticLandmark& l : landmarks) l.semantic_class = SemanticClass::kRoad;  // no priors
    // No corner is a ground point, so no plane takes part; the adjustment wants them all the same.
    std::vector<Eigen::Vector4d> ground_planes(keyframes.size(), Eigen::Vector4d(0, -1, 0, 1.5));
    std::vector<VerticalPlane> no_poles;
    Result<SemanticBundleSummary> adjusted = AdjustSemanticBundle(
        dataset, options.bundle, &keyframes, &landmarks, nullptr, &ground_planes, &no_poles);
    if (!adjusted.ok()) return adjusted.error();
    build.adjustment = adjusted.value();
    progress << "  point map: adjusted " << adjusted->keyframes << " keyframes with "
             << adjusted->classical_points << " corners: " << adjusted->solve.report << "\n";
    TriangulateLandmarks(keyframes, camera, options.triangulation, &landmarks, options.threads);
    build.stage_seconds.emplace_back("adjust", Since(adjust_start));
  }
  build.keyframe_states = keyframes;

  // Descriptors of the observations the triangulation kept, the projection fitted on them.
  const auto describe_start = std::chrono::steady_clock::now();
  std::vector<int> kept;
  std::vector<std::vector<BriskDescriptor>> descriptors_of(tracks.size());
  std::vector<std::vector<std::pair<int, BriskDescriptor>>> described_of(tracks.size());
  for (size_t i = 0; i < tracks.size(); ++i) {
    const SemanticLandmark& l = landmarks[i];
    if (!l.triangulated || static_cast<int>(l.observations.size()) < options.min_observations)
      continue;
    for (const auto& [k, d] : tracks[i].descriptors) {
      const bool observed =
          std::any_of(l.observations.begin(), l.observations.end(),
                      [&](const KeypointObservation& o) { return o.keyframe == k; });
      if (!observed) continue;
      descriptors_of[i].push_back(d);
      described_of[i].emplace_back(k, d);
    }
    if (descriptors_of[i].empty()) continue;
    kept.push_back(static_cast<int>(i));
  }
  if (kept.empty()) return Error{dataset.dir + ": no corner could be triangulated"};
  PointMap& map = build.map;
  map.origin = dataset.origin;
  std::vector<std::vector<BriskDescriptor>> fit;
  for (int i : kept) fit.push_back(descriptors_of[i]);
  map.projection = DescriptorProjection::Fit(fit);
  std::vector<int> observer_of;
  map.observers = SelectObservers(keyframes, GnssTrack(dataset).fixes(), options.observer_spacing_m,
                                  &observer_of);
  struct Built {
    MapPoint point;
    std::vector<int> keyframes;
  };
  std::vector<Built> built;
  for (int i : kept) {
    Built b;
    const SemanticLandmark& l = landmarks[i];
    b.point.p_world = l.PointInWorld(keyframes);
    for (const KeypointObservation& o : l.observations) {
      b.keyframes.push_back(o.keyframe);
      b.point.observers.push_back(observer_of[o.keyframe]);
    }
    std::sort(b.keyframes.begin(), b.keyframes.end());
    std::sort(b.point.observers.begin(), b.point.observers.end());
    b.point.observers.erase(std::unique(b.point.observers.begin(), b.point.observers.end()),
                            b.point.observers.end());
    // Per observer, the mean of the projected descriptors of the keyframes it stands for; an
    // observer whose keyframes described none takes the point's mean.
    std::map<int, std::pair<PointDescriptor, int>> sums;
    PointDescriptor overall{};
    for (const auto& [k, d] : described_of[i]) {
      const PointDescriptor y = map.projection.Project(d);
      auto& [sum, count] = sums[observer_of[k]];
      for (int j = 0; j < kPointDescriptorDims; ++j) {
        sum[j] += y[j];
        overall[j] += y[j] / static_cast<float>(described_of[i].size());
      }
      ++count;
    }
    // The binary descriptors alike, each bit the majority of the observations' (ties set).
    std::map<int, std::vector<BriskDescriptor>> bits_of;
    for (const auto& [k, d] : described_of[i]) bits_of[observer_of[k]].push_back(d);
    const BriskDescriptor overall_bits = MajorityBits(descriptors_of[i]);
    for (int o : b.point.observers) {
      const auto it = sums.find(o);
      PointDescriptor d = overall;
      if (it != sums.end())
        for (int j = 0; j < kPointDescriptorDims; ++j)
          d[j] = it->second.first[j] / static_cast<float>(it->second.second);
      b.point.descriptors.push_back(d);
      const auto bits = bits_of.find(o);
      b.point.binary.push_back(bits == bits_of.end() ? overall_bits : MajorityBits(bits->second));
    }
    built.push_back(std::move(b));
  }
  // In the order they were first seen: neighbours in the file are neighbours on the road.
  std::stable_sort(built.begin(), built.end(), [](const Built& a, const Built& b) {
    return a.keyframes.front() < b.keyframes.front();
  });
  for (Built& b : built) {
    map.points.push_back(std::move(b.point));
    build.keyframes_of_point.push_back(std::move(b.keyframes));
  }
  build.triangulated = static_cast<int>(map.points.size());
  build.stage_seconds.emplace_back("describe and store", Since(describe_start));
  build.seconds = Since(start);
  return build;
}

std::vector<int> SetCover(const std::vector<std::vector<int>>& keyframes_of_point,
                          int keyframes,
                          int keep_per_keyframe) {
  std::vector<int> order(keyframes_of_point.size());
  std::iota(order.begin(), order.end(), 0);
  if (keep_per_keyframe <= 0) return order;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return keyframes_of_point[a].size() > keyframes_of_point[b].size();
  });
  std::vector<int> covered(keyframes, 0), kept;
  for (int p : order) {
    const std::vector<int>& ks = keyframes_of_point[p];
    if (std::none_of(ks.begin(), ks.end(), [&](int k) { return covered[k] < keep_per_keyframe; }))
      continue;
    kept.push_back(p);
    for (int k : ks) ++covered[k];
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

PointMap SparsifyPointMap(const PointMapBuild& build, const PointMapVariant& variant) {
  PointMap out = build.map;
  out.descriptor_kind = variant.descriptors;
  const bool binary = variant.descriptors == PointDescriptorKind::kBinary;
  if (binary) out.projection = DescriptorProjection{};
  out.points.clear();
  for (int p : SetCover(build.keyframes_of_point, build.keyframes, variant.keep_per_keyframe)) {
    out.points.push_back(build.map.points[p]);
    if (binary) {
      out.points.back().descriptors.clear();
    } else {
      out.points.back().binary.clear();
    }
  }
  return out;
}

std::string PointMapVariant::Name() const {
  return (keep_per_keyframe > 0 ? "k" + std::to_string(keep_per_keyframe) : std::string("all")) +
         (descriptors == PointDescriptorKind::kBinary ? "_binary" : "");
}

std::string PointMapFileName(const PointMapVariant& variant) {
  return "points_" + variant.Name() + ".pmap";
}

Result<std::vector<WrittenPointMap>> WritePointMaps(const Dataset& dataset,
                                                    const PointMapBuild& build,
                                                    const std::vector<PointMapVariant>& variants,
                                                    const std::string& dir) {
  std::vector<WrittenPointMap> written;
  const double km = std::max(build.distance_m, 1.0) / 1000.0;
  nlohmann::json report;
  report["keyframes"] = build.keyframes;
  report["distance_m"] = build.distance_m;
  report["corners_tracked"] = build.tracks;
  report["observations"] = build.observations;
  report["described"] = build.described;
  report["triangulated"] = build.triangulated;
  report["seconds"] = build.seconds;
  for (const auto& [stage, seconds] : build.stage_seconds) report["stage_seconds"][stage] = seconds;
  char line[256];
  std::string md = "# Conventional point maps\n\n";
  std::snprintf(line, sizeof(line),
                "%d keyframes over %.0f m; %d GFTT corners tracked (%d observations, %d with a "
                "BRISK descriptor), %d triangulated; built in %.1f s.\n\n",
                build.keyframes, build.distance_m, build.tracks, build.observations,
                build.described, build.triangulated, build.seconds);
  md += line;
  md +=
      "| keep per keyframe | kind | points | bytes | KB per km | descriptors | positions | "
      "covisibility | descriptor projection |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const PointMapVariant& variant : variants) {
    WrittenPointMap w;
    w.variant = variant;
    w.variant.keep_per_keyframe = std::max(variant.keep_per_keyframe, 0);
    w.path = dir + "/" + PointMapFileName(w.variant);
    const PointMap map = SparsifyPointMap(build, w.variant);
    w.points = map.points.size();
    if (Status s = WritePointMap(map, w.path, &w.sizes); !s.ok()) return s.error();
    const int k = w.variant.keep_per_keyframe;
    std::snprintf(line, sizeof(line), "| %s | %s | %zu | %zu | %.1f | %zu | %zu | %zu | %zu |\n",
                  k > 0 ? std::to_string(k).c_str() : "all", ToString(w.variant.descriptors),
                  w.points, w.sizes.total, w.sizes.total / 1024.0 / km, w.sizes.descriptors,
                  w.sizes.points, w.sizes.covisibility, w.sizes.projection);
    md += line;
    report["maps"].push_back({{"keep_per_keyframe", k},
                              {"descriptors", ToString(w.variant.descriptors)},
                              {"file", PointMapFileName(w.variant)},
                              {"points", w.points},
                              {"bytes", w.sizes.total},
                              {"kb_per_km", w.sizes.total / 1024.0 / km},
                              {"sections",
                               {{"header", w.sizes.header},
                                {"observers", w.sizes.observers},
                                {"projection", w.sizes.projection},
                                {"points", w.sizes.points},
                                {"descriptors", w.sizes.descriptors},
                                {"covisibility", w.sizes.covisibility}}}});
    written.push_back(std::move(w));
  }
  // The conventional mapping's trajectory against ground truth (the paper's Table V).
  const nlohmann::json built_on = TrajectoryErrors(dataset, build.keyframe_states);
  if (!built_on.is_null()) {
    report["trajectory"] = built_on;
    md +=
        "\n| keyframe trajectory against ground truth | RMSE | max | keyframes "
        "|\n|---|---|---|---|\n";
    const auto row = [&](const char* name, const nlohmann::json& e) {
      std::snprintf(line, sizeof(line), "| %s | %.4f m | %.4f m | %d |\n", name,
                    e["rmse_m"].get<double>(), e["max_m"].get<double>(), e["keyframes"].get<int>());
      md += line;
    };
    if (!build.gnss_inertial.empty()) {
      report["trajectory_gnss_inertial"] = TrajectoryErrors(dataset, build.gnss_inertial);
      row("GNSS-inertial", report["trajectory_gnss_inertial"]);
      row("adjusted with the corners (the map's)", built_on);
    } else {
      row("given (the map's)", built_on);
    }
  }
  md +=
      "\nSet cover (Lynen et al. 2015): every keyframe keeps at least K of the points it saw, "
      "points seen by more keyframes first. Descriptors: BRISK (the paper's FREAK is not in "
      "Debian's OpenCV) projected to 10 floats (40 bytes) by discriminant axes fitted on the "
      "drive, or in the binary maps its 512 bits as they are (64 bytes, the majority of each "
      "bit), one per observer that saw the point.\n";
  if (Status s = WriteFileAtomic(dir + "/summary.md", md); !s.ok()) return s.error();
  if (Status s = WriteFileAtomic(dir + "/report.json", report.dump(2) + "\n"); !s.ok())
    return s.error();
  return written;
}

}  // namespace semroad
