#include "core/localization/localization_run.h"

#include <chrono>
#include <functional>
#include <future>
#include <opencv2/imgcodecs.hpp>

#include "core/common/clock.h"
#include "core/estimation/gnss_track.h"
#include "core/localization/map_matcher.h"
#include "core/localization/point_map_matcher.h"

namespace semroad {

namespace {

bool SameOrigin(const GeodeticPosition& a, const GeodeticPosition& b) {
  return a.latitude_deg == b.latitude_deg && a.longitude_deg == b.longitude_deg &&
         a.altitude_m == b.altitude_m;
}

// The matcher of `map`, converted to the dataset's ENU frame when their origins differ.
template <typename Matcher, typename Map>
std::unique_ptr<LocalizationMap> InFrameOf(const Dataset& dataset,
                                           const Map& map,
                                           Map (*convert)(const Map&, const GeodeticPosition&),
                                           const MatcherOptions& options) {
  return std::make_unique<Matcher>(
      SameOrigin(map.origin, dataset.origin) ? map : convert(map, dataset.origin),
      dataset.camera_calibration.camera, options);
}

struct Detected {
  Result<FrameDetections> detections;
  double seconds = 0.0;
};

// Frame i's image; an empty one for a detector that needs none.
Result<cv::Mat> ReadFrame(const Dataset& dataset, size_t i, const Detector& detector) {
  if (!detector.NeedsImage()) return cv::Mat();
  const std::string path = dataset.dir + "/mav0/cam0/data/" + dataset.frames[i].filename;
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) return Error{path + ": cannot read the frame"};
  return image;
}

// Frame i read and detected, timed together (the live path's perception).
Detected DetectFrame(const Dataset& dataset, size_t i, Detector* detector) {
  const auto begin = std::chrono::steady_clock::now();
  Result<cv::Mat> image = ReadFrame(dataset, i, *detector);
  if (!image.ok()) return {image.error(), 0.0};
  Result<FrameDetections> d = detector->Detect(dataset.frames[i].t_ns, *image);
  return {std::move(d), SecondsSince(begin)};
}

// `detect(i)` gives frame i's detections; it is called in order of i.
Result<LocalizationRun> Run(const Dataset& dataset,
                            std::unique_ptr<LocalizationMap> map,
                            const std::function<Detected(size_t)>& detect,
                            const LocalizationRunOptions& options,
                            std::ostream& progress) {
  if (dataset.frames.empty()) return Error{dataset.dir + ": the dataset has no camera frames"};
  const auto start = std::chrono::steady_clock::now();
  LocalizationRun run;
  run.map_landmarks = map->landmark_count();
  run.map_splines = map->spline_count();
  run.map_observers = static_cast<int>(map->observers().size());
  Localizer localizer(std::move(map), dataset, options.localizer);
  const GnssTrack gnss(dataset);
  const std::vector<EnuFix>& fixes = gnss.fixes();
  if (!fixes.empty()) run.first_fix_ns = fixes.front().t_ns;
  const int64_t t0 = dataset.frames.front().t_ns;
  run.drive_seconds = SecondsFromNs(dataset.frames.back().t_ns - t0);

  // The next frame is detected while this one is localized: the detector still sees the frames
  // one at a time and in order.
  std::future<Detected> next = std::async(std::launch::async, detect, 0);
  size_t imu = 0, fix = 0;
  bool restarted = false;
  for (size_t i = 0; i < dataset.frames.size(); ++i) {
    const int64_t t = dataset.frames[i].t_ns;
    Detected d = next.get();
    if (i + 1 < dataset.frames.size()) next = std::async(std::launch::async, detect, i + 1);
    if (!d.detections.ok()) return d.detections.error();
    for (; imu < dataset.imu.size() && dataset.imu[imu].t_ns <= t; ++imu)
      localizer.AddImu(dataset.imu[imu]);
    for (; fix < fixes.size() && fixes[fix].t_ns <= t; ++fix) localizer.AddFix(fixes[fix]);
    if (options.restart_at_s && !restarted && SecondsFromNs(t - t0) >= *options.restart_at_s) {
      localizer.Restart();
      restarted = true;
      run.restart_ns = t;
    }
    Result<LocalizedFrame> frame = localizer.ProcessFrame(t, d.detections.value());
    if (!frame.ok()) return Error{dataset.dir + ": " + frame.error().message};
    run.frames.push_back(std::move(frame).value());
    run.perception_s.push_back(d.seconds);
    if ((i + 1) % 100 == 0 || i + 1 == dataset.frames.size()) {
      progress << "\r  localizing " << i + 1 << "/" << dataset.frames.size() << " frames ("
               << LocalizerStateName(run.frames.back().state) << ")   " << std::flush;
    }
  }
  progress << "\n";
  run.seconds = SecondsSince(start);
  return run;
}

}  // namespace

double LocalizationRun::ProcessingSeconds() const {
  double sum = 0.0;
  for (size_t i = 0; i < frames.size(); ++i)
    sum += perception_s[i] + frames[i].map_query_s + frames[i].local_search_s +
           frames[i].optimization_s;
  return sum;
}

Result<RecordedDetections> RecordDetections(const Dataset& dataset,
                                            Detector* detector,
                                            std::ostream& progress) {
  RecordedDetections out;
  // The next frame is read while this one is detected; the detection alone is timed.
  const auto read = [&](size_t i) { return ReadFrame(dataset, i, *detector); };
  std::future<Result<cv::Mat>> next;
  if (!dataset.frames.empty()) next = std::async(std::launch::async, read, 0);
  for (size_t i = 0; i < dataset.frames.size(); ++i) {
    Result<cv::Mat> image = next.get();
    if (i + 1 < dataset.frames.size()) next = std::async(std::launch::async, read, i + 1);
    if (!image.ok()) return image.error();
    const auto begin = std::chrono::steady_clock::now();
    Result<FrameDetections> d = detector->Detect(dataset.frames[i].t_ns, *image);
    if (!d.ok()) return d.error();
    out.seconds.push_back(SecondsSince(begin));
    out.frames.push_back(std::move(d).value());
    if ((i + 1) % 100 == 0 || i + 1 == dataset.frames.size())
      progress << "\r  detecting " << i + 1 << "/" << dataset.frames.size() << " frames"
               << std::flush;
  }
  progress << "\n";
  return out;
}

std::unique_ptr<LocalizationMap> MapForDataset(const Dataset& dataset,
                                               const SemanticMap& map,
                                               const MatcherOptions& options) {
  return InFrameOf<MapMatcher>(dataset, map, MapInFrameOf, options);
}

std::unique_ptr<LocalizationMap> MapForDataset(const Dataset& dataset,
                                               const PointMap& map,
                                               const MatcherOptions& options) {
  return InFrameOf<PointMapMatcher>(dataset, map, PointMapInFrameOf, options);
}

Result<LocalizationRun> RunLocalization(const Dataset& dataset,
                                        std::unique_ptr<LocalizationMap> map,
                                        Detector* detector,
                                        const LocalizationRunOptions& options,
                                        std::ostream& progress) {
  return Run(
      dataset, std::move(map), [&](size_t i) { return DetectFrame(dataset, i, detector); }, options,
      progress);
}

Result<LocalizationRun> RunLocalization(const Dataset& dataset,
                                        std::unique_ptr<LocalizationMap> map,
                                        const RecordedDetections& detections,
                                        const LocalizationRunOptions& options,
                                        std::ostream& progress) {
  if (detections.frames.size() != dataset.frames.size())
    return Error{dataset.dir + ": " + std::to_string(detections.frames.size()) +
                 " recorded detections for " + std::to_string(dataset.frames.size()) + " frames"};
  return Run(
      dataset, std::move(map),
      [&](size_t i) {
        return Detected{detections.frames[i], detections.seconds[i]};
      },
      options, progress);
}

}  // namespace semroad
