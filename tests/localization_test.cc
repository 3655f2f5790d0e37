// Online localization (core/localization) on the oracle map (the world's exact keypoints, dash
// corners and lane contours), driven by a rendered window of a localization drive with oracle
// detections: the localizer alone, apart from the mapping's errors.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/common/file_io.h"
#include "core/eval/localization_eval.h"
#include "core/eval/perception_eval.h"
#include "core/geometry/geodesy.h"
#include "core/localization/localizer.h"
#include "sim/oracle/oracle_detector.h"
#include "sim/oracle/oracle_map.h"
#include "sim/world/ground_truth_io.h"
#include "tests/rendered_window.h"
#include "tests/simulated_dataset.h"

namespace semroad::sim {
namespace {

// Twelve seconds of loc_summer (consumer GPS, another lane and speed than the mapping drive)
// rendered once, from its third second, when it has the speed to give a heading.
struct Window {
  Scenario scenario;
  World world;
  testing::SimulatedDataset streams;
  OracleMap map;
  std::vector<int64_t> times_ns;
  std::vector<RenderedFrame> frames;
};

const Window& TheWindow() {
  static const Window* window = [] {
    auto* w = new Window;
    w->scenario = LoadScenario(testing::SourcePath("scenarios/town_loop.yaml")).value();
    w->world = GenerateWorld(w->scenario.world);
    w->streams = testing::SimulateStreams(w->scenario, "loc_summer");
    w->map = MakeOracleMap(w->world, testing::SimulateStreams(w->scenario, "map_summer").dataset);
    testing::RenderedFrames rendered =
        testing::RenderFrames(w->scenario, w->world, "loc_summer", w->streams.dataset, 30, 120);
    w->times_ns = std::move(rendered.times_ns);
    w->frames = std::move(rendered.frames);
    return w;
  }();
  return *window;
}

// Feeds the localizer the streams up to each frame, as RunLocalization does; `detect` gives a
// frame's detections (index into the window).
template <typename Detect>
std::vector<LocalizedFrame> Replay(
    Localizer* localizer, const Dataset& d, Detect detect, size_t first = 0, size_t count = 0) {
  const Window& w = TheWindow();
  std::vector<LocalizedFrame> out;
  const GnssTrack gnss(d);
  size_t imu = 0, fix = 0;
  if (count == 0) count = w.frames.size() - first;
  // A replay goes on where the last stopped; the first starts with 4 s of streams before it.
  const int64_t after = first == 0 ? w.times_ns[0] - 4000000000LL : w.times_ns[first - 1];
  for (size_t k = first; k < first + count; ++k) {
    const int64_t t = w.times_ns[k];
    for (; imu < d.imu.size() && d.imu[imu].t_ns <= t; ++imu)
      if (d.imu[imu].t_ns > after) localizer->AddImu(d.imu[imu]);
    for (; fix < gnss.fixes().size() && gnss.fixes()[fix].t_ns <= t; ++fix)
      if (gnss.fixes()[fix].t_ns > after) localizer->AddFix(gnss.fixes()[fix]);
    Result<LocalizedFrame> f = localizer->ProcessFrame(t, detect(k));
    SEMROAD_CHECK(f.ok()) << f.error().message;
    out.push_back(f.value());
  }
  return out;
}

FrameDetections Oracle(size_t k) {
  static const OracleDetector oracle("", OracleOptions{});
  return oracle.FromLabels(TheWindow().frames[k].labels);
}

LocalizationRun AsRun(const std::vector<LocalizedFrame>& frames) {
  LocalizationRun run;
  run.frames = frames;
  run.perception_s.assign(frames.size(), 0.0);
  run.first_fix_ns = frames.front().t_ns;
  run.drive_seconds = SecondsFromNs(frames.back().t_ns - frames.front().t_ns);
  return run;
}

// The report's RMSE recomputed from the TUM file it writes and the dataset's ground truth, with
// this test's own code.
void ExpectReportedRmseIsTheTumFile(const Dataset& d,
                                    const LocalizationRun& r,
                                    const LocalizationErrors& e,
                                    const std::string& dir) {
  ASSERT_TRUE(WriteLocalizationReport(d, r, &e, dir).ok());
  std::map<int64_t, Eigen::Vector3d> truth;
  for (const GroundTruthState& s : d.ground_truth) truth[s.t_ns] = s.p_world_imu;
  std::istringstream lines(ReadFile(dir + "/trajectory.tum").value());
  std::string line;
  double sum = 0.0;
  int n = 0;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    double t, x, y, z;
    std::istringstream(line) >> t >> x >> y >> z;
    // Seconds in a double: the stamp comes back to within a microsecond of the frame's.
    const auto it = truth.lower_bound(std::llround(t * 1e9) - 1000);
    ASSERT_NE(it, truth.end());
    sum += (Eigen::Vector3d(x, y, z) - it->second).squaredNorm();
    ++n;
  }
  const nlohmann::json stats = nlohmann::json::parse(ReadFile(dir + "/stats.json").value());
  ASSERT_EQ(stats["error"]["all"]["frames"].get<int>(), n);
  // The file's positions are rounded to the nanometre: the RMSE agrees to a micrometre.
  EXPECT_NEAR(stats["error"]["all"]["rmse_m"].get<double>(), std::sqrt(sum / n), 1e-6);
}

// The localizer on an exact map with the paper's pixel noise: tight within 3 s of its first
// frame (the issue asks 5 s from the first fix), then within 5 cm RMSE (the oracle
// target) and never a metre off, most frames tight. The report says so, and a second run
// gives the same poses to the bit.
TEST(LocalizationTest, LocksAndTracksWithinCentimetresOfTheTruth) {
  const Window& w = TheWindow();
  Localizer localizer(w.map.map, w.streams.dataset);
  const std::vector<LocalizedFrame> frames = Replay(&localizer, w.streams.dataset, Oracle);
  const LocalizationErrors e = EvaluateLocalization(w.streams.dataset, AsRun(frames)).value();
  const std::string dir =
      ::testing::TempDir() + "/semroad_localization_" + std::to_string(getpid());
  ExpectReportedRmseIsTheTumFile(w.streams.dataset, AsRun(frames), e, dir);
  std::filesystem::remove_all(dir);
  Localizer again(w.map.map, w.streams.dataset);
  const std::vector<LocalizedFrame> repeated = Replay(&again, w.streams.dataset, Oracle);
  ASSERT_EQ(repeated.size(), frames.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(repeated[k].state, frames[k].state);
    EXPECT_TRUE(repeated[k].T_world_imu.matrix() == frames[k].T_world_imu.matrix()) << k;
  }
  const int tight = e.by_state[static_cast<int>(LocalizerState::kTightTracking)].frames;
  printf(
      "first tight lock %.1f s into the window; %d of %zu frames tight; RMSE after it %.3f m "
      "(max %.3f m), in tight tracking %.3f m; %d false locks\n",
      e.first_tight_s, tight, frames.size(), e.after_lock.rmse_m, e.after_lock.max_m,
      e.by_state[3].rmse_m, e.false_locks);
  EXPECT_LE(e.first_tight_s, 3.0);
  EXPECT_GE(tight, 0.8 * frames.size());
  EXPECT_LE(e.after_lock.rmse_m, 0.05);
  EXPECT_LE(e.after_lock.max_m, 0.25);
  EXPECT_EQ(e.false_locks, 0);
}

// In tight tracking every association must be the true entity: the issue asks 99 % against
// the ground-truth ids. A point association is judged by the detection its pixel came from.
TEST(LocalizationTest, TightTrackingAssociatesTheTrueEntities) {
  const Window& w = TheWindow();
  Localizer localizer(w.map.map, w.streams.dataset);
  const std::vector<LocalizedFrame> frames = Replay(&localizer, w.streams.dataset, Oracle);
  int judged = 0, right = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    if (frames[k].state != LocalizerState::kTightTracking) continue;
    const FrameDetections detections = Oracle(k);
    const DetectionTruthIds ids = TruthIdsOf(w.frames[k].labels, detections, {});
    // Where the frame was associated from: the pose the localizer reported, as the camera.
    const SE3 T_map_cam = frames[k].T_world_imu *
                          Inverse(w.streams.dataset.imu_calibration.T_body_imu) *
                          w.streams.dataset.camera_calibration.T_body_cam;
    const MapMatches m = localizer.map().Track(detections, T_map_cam, TrackGates{});
    for (size_t i = 0; i < m.landmarks.size(); ++i) {
      const Eigen::Vector2d& px = m.observations.points[i].pixel;
      int64_t truth = -1;
      for (size_t o = 0; o < detections.objects.size(); ++o)
        for (const KeypointDetection& kp : detections.objects[o].keypoints)
          if (kp.pixel == px) truth = ids.objects[o];
      for (size_t p = 0; p < detections.corner_pairs.size(); ++p)
        for (const KeypointDetection& kp : detections.corner_pairs[p].corners)
          if (kp.pixel == px) truth = ids.corner_pairs[p];
      if (truth < 0) continue;  // too crowded to judge
      ++judged;
      right += w.map.truth[m.landmarks[i]].first == truth;
    }
  }
  printf("%d of %d associations in tight tracking of the true entity\n", right, judged);
  EXPECT_GT(judged, 500);
  EXPECT_GE(right, 0.99 * judged);

  // The report's judge (JudgeAssociations: the world's keypoints projected from the true pose,
  // no ids) agrees, and calls every association with another landmark of its kind wrong.
  const std::string truth_dir =
      ::testing::TempDir() + "/semroad_localization_truth_" + std::to_string(getpid());
  ASSERT_TRUE(WriteWorldGroundTruth(w.world, truth_dir).ok());
  const WorldTruth truth = ReadWorldTruth(truth_dir).value();
  std::filesystem::remove_all(truth_dir);
  const auto judge = [&](const std::vector<LocalizedFrame>& run) {
    LocalizationErrors e = EvaluateLocalization(w.streams.dataset, AsRun(run)).value();
    JudgeAssociations(w.streams.dataset, AsRun(run), w.map.map, truth, &e);
    return (*e.associations)[static_cast<int>(LocalizerState::kTightTracking)];
  };
  const LocalizationErrors::Associations a = judge(frames);
  printf("the report's judge: %d of %d right, %d unjudged\n", a.right, a.judged, a.unjudged);
  EXPECT_GT(a.judged, 500);
  // The oracle map's landmarks are the world's keypoints: what is unjudged is crowded, mostly
  // far dashes whose two ends project a pixel or two apart (measured 1035 of 6122).
  EXPECT_LT(a.unjudged, a.judged / 4);
  EXPECT_GE(a.right, 0.99 * a.judged);
  std::map<std::pair<int, int>, std::vector<int>> of_kind;
  for (size_t l = 0; l < w.map.map.landmarks.size(); ++l) {
    const MapLandmark& m = w.map.map.landmarks[l];
    of_kind[{static_cast<int>(m.semantic_class), m.index}].push_back(static_cast<int>(l));
  }
  std::vector<LocalizedFrame> swapped = frames;
  for (LocalizedFrame& f : swapped)
    for (PointAssociation& p : f.point_associations) {
      const MapLandmark& m = w.map.map.landmarks[p.landmark];
      const std::vector<int>& kind = of_kind[{static_cast<int>(m.semantic_class), m.index}];
      const size_t at = std::find(kind.begin(), kind.end(), p.landmark) - kind.begin();
      p.landmark = kind[(at + 1) % kind.size()];
    }
  EXPECT_LT(judge(swapped).right, 0.02 * a.judged);
}

// Each transition, forced: no fix, no map near the fix, detections gone, a restart.
TEST(LocalizationTest, StatesChangeForTheirReasons) {
  const Window& w = TheWindow();
  const Dataset& d = w.streams.dataset;
  const auto none = [](size_t) { return FrameDetections{}; };
  {
    // Without fixes nothing starts.
    Dataset no_gnss = d;
    no_gnss.gnss.clear();
    Localizer localizer(w.map.map, no_gnss);
    const auto frames = Replay(&localizer, no_gnss, Oracle, 0, 5);
    EXPECT_EQ(frames.back().state, LocalizerState::kUninitialized);
    EXPECT_FALSE(frames.back().has_pose);
    EXPECT_NE(frames.back().reason.find("waiting for GPS"), std::string::npos);
  }
  {
    // A map of another place, 10 km away: uninitialized, saying why, on a GPS-inertial pose.
    SemanticMap elsewhere = w.map.map;
    for (MapObserver& o : elsewhere.observers) o.p_world_cam.x() += 10000.0;
    for (MapLandmark& l : elsewhere.landmarks) l.p_world.x() += 10000.0;
    Localizer localizer(elsewhere, d);
    const auto frames = Replay(&localizer, d, Oracle, 0, 20);
    EXPECT_EQ(frames.back().state, LocalizerState::kUninitialized);
    EXPECT_TRUE(frames.back().has_pose);
    EXPECT_NE(frames.back().reason.find("no map observers within 30 m"), std::string::npos)
        << frames.back().reason;
  }
  {
    // Fixes the gate takes one by one (each 1.2 m on from the last, as a drifting pose would see a
    // good receiver) but 4 sigma of the receiver's spread away: the pose, not the fix, is judged
    // off, and the window starts again from the GPS.
    Dataset drifting = d;
    const int64_t from = w.times_ns[10];
    for (GnssMeasurement& m : drifting.gnss)
      if (m.t_ns > from) m.position.latitude_deg += 1.2 * SecondsFromNs(m.t_ns - from) / 111000.0;
    Localizer localizer(w.map.map, drifting);
    const auto frames = Replay(&localizer, drifting, Oracle, 0, 110);
    const auto drifted = std::find_if(frames.begin(), frames.end(), [](const LocalizedFrame& f) {
      return f.reason.find("sigma from the pose (drifted); restarted from the GPS") !=
             std::string::npos;
    });
    ASSERT_NE(drifted, frames.end());
    EXPECT_EQ(drifted->state, LocalizerState::kUninitialized);
    // Tight until then: the fixes were taken, not refused.
    EXPECT_EQ(std::prev(drifted)->state, LocalizerState::kTightTracking);
  }
  {
    // Every fix 8 m further ahead along the road than the receiver has it (its own error here
    // is 2-3 m behind: 5-6 m ahead, under 3 sigma of its spread, so each fix passes the gate and
    // the one-fix check) while the map holds the pose: the mean of the fixes over the
    // window (4 s here, 60 s by default, to fit the 12 s drive) lies beyond 2 sigma of its own
    // spread, ahead of the pose, and the window starts again from the GPS. So a pose locked a
    // dash period off is caught, with the fixes the only judge of which is off.
    Dataset ahead = d;
    const LocalEnu enu(d.origin);
    const Eigen::Vector3d v =
        std::lower_bound(d.ground_truth.begin(), d.ground_truth.end(), w.times_ns[60],
                         [](const GroundTruthState& s, int64_t t) { return s.t_ns < t; })
            ->v_world_imu;
    const Eigen::Vector3d shift = 8.0 * Eigen::Vector3d(v.x(), v.y(), 0.0).normalized();
    for (GnssMeasurement& m : ahead.gnss)
      m.position = enu.ToGeodetic(enu.ToEnu(m.position) + shift);
    LocalizerOptions options;
    options.gps_mean_window_s = 4.0;
    options.gps_mean_restart_sigma = 2.0;
    Localizer localizer(w.map.map, ahead, options);
    const auto frames = Replay(&localizer, ahead, Oracle, 0, 110);
    const auto off = std::find_if(frames.begin(), frames.end(), [](const LocalizedFrame& f) {
      return f.reason.find("m ahead of the pose along the road") != std::string::npos;
    });
    ASSERT_NE(off, frames.end());
    EXPECT_EQ(off->state, LocalizerState::kUninitialized);
    EXPECT_EQ(std::prev(off)->state, LocalizerState::kTightTracking);
    // Not before a window of fixes was in.
    const auto first_tracked = std::find_if(
        frames.begin(), frames.end(), [](const LocalizedFrame& f) { return IsTracking(f.state); });
    EXPECT_GE(SecondsFromNs(off->t_ns - first_tracked->t_ns), options.gps_mean_window_s - 2.0);
  }
  {
    // Nothing to find (the camera dark): a search on every frame until a pool of them has been
    // searched in vain, then on every third.
    LocalizerOptions options;
    Localizer localizer(w.map.map, d, options);
    const auto frames = Replay(&localizer, d, none, 0, 50);
    std::vector<size_t> searched;
    for (size_t k = 0; k < frames.size(); ++k)
      if (frames[k].searched) searched.push_back(k);
    ASSERT_GT(searched.size(), static_cast<size_t>(options.search_frames + 3));
    for (int i = 1; i < options.search_frames; ++i)
      EXPECT_EQ(searched[i] - searched[i - 1], 1u) << i;
    for (size_t i = options.search_frames; i < searched.size(); ++i)
      EXPECT_EQ(searched[i] - searched[i - 1], static_cast<size_t>(options.search_every_frames))
          << i;
  }
  Localizer localizer(w.map.map, d);
  std::vector<LocalizedFrame> frames = Replay(&localizer, d, Oracle, 0, 60);
  const auto first_of = [&](LocalizerState s) {
    return std::find_if(frames.begin(), frames.end(),
                        [&](const LocalizedFrame& f) { return f.state == s; });
  };
  // The local search that found the pose names its inliers (entered and left in one frame).
  ASSERT_NE(first_of(LocalizerState::kLooseTracking), frames.end());
  EXPECT_NE(first_of(LocalizerState::kLooseTracking)->reason.find("local search: "),
            std::string::npos);
  ASSERT_NE(first_of(LocalizerState::kTightTracking), frames.end());
  EXPECT_NE(first_of(LocalizerState::kTightTracking)->reason.find("stable and settled for"),
            std::string::npos);
  EXPECT_EQ(frames.back().state, LocalizerState::kTightTracking);
  // The camera goes dark: loose after two frames, lost after thirty.
  frames = Replay(&localizer, d, none, 60, 35);
  EXPECT_EQ(frames[1].state, LocalizerState::kLooseTracking);
  EXPECT_NE(frames[1].reason.find("unstable"), std::string::npos);
  EXPECT_EQ(frames.back().state, LocalizerState::kLocalSearch);
  EXPECT_TRUE(std::any_of(frames.begin(), frames.end(), [](const LocalizedFrame& f) {
    return f.reason.find("lost") != std::string::npos;
  }));
  // A restart forgets everything; the next frames start from the GPS and lock again.
  localizer.Restart();
  frames = Replay(&localizer, d, Oracle, 95, 25);
  EXPECT_TRUE(frames.front().transition);
  EXPECT_NE(frames.front().reason.find("started from the GPS"), std::string::npos)
      << frames.front().reason;
  EXPECT_EQ(frames.back().state, LocalizerState::kTightTracking);
}

// Dark for 2.5 s under an accelerometer bias, the pose drifts a metre along the road; when the
// camera is back, the associations pull it onto the map at 0.1-0.2 m a frame. Stable from the
// first of those frames, it is not tight until the updates have settled: never more than
// 0.25 m off in tight tracking (the bound of tracking on this map, above). Tightening after
// three stable frames whose last update moved the pose less than 0.2 m, it was 0.86 m off.
TEST(LocalizationTest, APosePulledBackOntoTheMapIsNotTightUntilItSettles) {
  const Window& w = TheWindow();
  Dataset d = w.streams.dataset;
  const int64_t from = w.times_ns[40], to = w.times_ns[65];
  const Eigen::Vector3d bias =
      d.imu_calibration.T_body_imu.linear().transpose() * Eigen::Vector3d(0.4, 0.0, 0.0);
  for (ImuMeasurement& m : d.imu)
    if (m.t_ns > from && m.t_ns <= to) m.accel_mps2 += bias;
  Localizer localizer(w.map.map, d);
  std::vector<LocalizedFrame> frames = Replay(&localizer, d, Oracle, 0, 40);
  ASSERT_EQ(frames.back().state, LocalizerState::kTightTracking);
  const auto none = [](size_t) { return FrameDetections{}; };
  for (const auto& part :
       {Replay(&localizer, d, none, 40, 25), Replay(&localizer, d, Oracle, 65, 40)})
    frames.insert(frames.end(), part.begin(), part.end());
  const LocalizationErrors e = EvaluateLocalization(d, AsRun(frames)).value();
  EXPECT_GT(e.error_m[64], 1.0);  // drifted
  EXPECT_EQ(frames[64].state, LocalizerState::kLooseTracking);
  EXPECT_EQ(frames.back().state, LocalizerState::kTightTracking);
  for (size_t k = 65; k < frames.size(); ++k)
    if (frames[k].state == LocalizerState::kTightTracking) {
      EXPECT_LT(e.error_m[k], 0.25) << k;
    }
}

}  // namespace
}  // namespace semroad::sim
