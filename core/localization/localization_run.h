#pragma once

// The `semroad localize` job: a dataset's streams replayed in time order through a detector and
// the localizer, as a car would feed them. It returns what the localizer reported; judging it
// against ground truth is core/eval/localization_eval.h's.

#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/io/dataset.h"
#include "core/localization/localization_map.h"
#include "core/localization/localizer.h"
#include "core/map/semantic_map.h"
#include "core/perception/detector.h"
#include "core/pointmap/point_map.h"

namespace semroad {

struct LocalizationRunOptions {
  LocalizerOptions localizer;
  std::optional<double> restart_at_s;  // a restart fault, seconds after the first frame
};

struct LocalizationRun {
  std::vector<LocalizedFrame> frames;  // one per camera frame, in time order
  std::vector<double> perception_s;    // per frame, the detector's wall time
  int64_t first_fix_ns = -1;           // the first GPS fix with a position (-1: none)
  int64_t restart_ns = -1;             // when the restart fault struck (-1: none)
  double seconds = 0.0;        // wall time of the whole run (on recorded detections: without them)
  double drive_seconds = 0.0;  // from the first to the last frame
  int map_landmarks = 0, map_splines = 0, map_observers = 0;
  /// The frames' latencies summed (perception, map query, search, optimization, one after the
  /// other): the time on one core, whether the detections were made live or recorded.
  double ProcessingSeconds() const;
};

/// A drive's detections, made once and replayed into the localizer on several maps: a
/// detector sees the frames one at a time and in order, whichever map they go to.
struct RecordedDetections {
  std::vector<FrameDetections> frames;  // one per camera frame of the dataset
  std::vector<double> seconds;          // the detector's wall time of each
};
Result<RecordedDetections> RecordDetections(const Dataset& dataset,
                                            Detector* detector,
                                            std::ostream& progress);

/// The localizer's view of a map, converted to the dataset's ENU frame when their origins
/// differ. A point map needs point features (PointFeatureDetector).
std::unique_ptr<LocalizationMap> MapForDataset(const Dataset& dataset,
                                               const SemanticMap& map,
                                               const MatcherOptions& options);
std::unique_ptr<LocalizationMap> MapForDataset(const Dataset& dataset,
                                               const PointMap& map,
                                               const MatcherOptions& options);

/// Runs the localizer over the dataset on `map`, detecting each frame as it comes. Fails on a
/// dataset without frames, or when the IMU does not cover one.
Result<LocalizationRun> RunLocalization(const Dataset& dataset,
                                        std::unique_ptr<LocalizationMap> map,
                                        Detector* detector,
                                        const LocalizationRunOptions& options,
                                        std::ostream& progress);
/// The same on detections recorded from the dataset (their wall time counted as perception).
Result<LocalizationRun> RunLocalization(const Dataset& dataset,
                                        std::unique_ptr<LocalizationMap> map,
                                        const RecordedDetections& detections,
                                        const LocalizationRunOptions& options,
                                        std::ostream& progress);

}  // namespace semroad
