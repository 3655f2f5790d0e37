#pragma once

// Judging a localization run (the paper's Tables III and IV, Sec. III): the absolute error of
// each reported pose against the dataset's ground truth, without alignment (the map is
// georeferenced), overall and per state, false locks, time to the first tight lock; and the
// run's report folder.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/eval/map_eval.h"
#include "core/io/dataset.h"
#include "core/localization/localization_run.h"
#include "core/map/semantic_map.h"

namespace semroad {

/// The kinds of associated points Table IV counts: the map point classes in four (poles, signs,
/// ground signs, dash corners), the lane samples, and a point map's corners.
inline constexpr int kPointKinds = 6;
extern const char* const kPointKindNames[kPointKinds];  // "poles", ..., "feature_points"
std::array<int, kPointKinds> PointKindsOf(const LocalizedFrame& f);

struct ErrorStats {
  int frames = 0;
  double rmse_m = std::nan("");
  double max_m = std::nan("");
};

struct LocalizationErrors {
  std::vector<double> error_m;  // per frame; NaN without a pose
  std::array<ErrorStats, kNumLocalizerStates> by_state;
  ErrorStats all;                       // every frame with a pose
  ErrorStats after_lock;                // from the first tight lock to the end
  ErrorStats after_lock_on_map;         // of those, the frames on_map (with it)
  double first_tight_s = std::nan("");  // after the first GPS fix
  // Per frame, whether the car drives where the mapping drive did: the true camera within
  // `OnMapOptions` of one of the map's observers (empty when the map was not given).
  std::vector<char> on_map;
  double false_lock_m = 1.0;                   // tight tracking this far off is a false lock
  int false_lock_frames = 0, false_locks = 0;  // frames, and runs of them
  // With the world's truth (JudgeAssociations), per state, the map point associations judged
  // and how many were right; `unjudged`: of a landmark with no true point within
  // MapErrors::kMatchedM (what the map holds of nothing, or too far off to name), or with two
  // true points of its kind about as near the detection.
  struct Associations {
    int judged = 0, right = 0, unjudged = 0;
  };
  std::optional<std::array<Associations, kNumLocalizerStates>> associations;
};

/// Where the mapping drive drove: within `radius_m` of an observer, horizontally (the road's
/// width about the mapped lane), heading within `max_heading_deg` of its (the same way).
struct OnMapOptions {
  double radius_m = 10.0;
  double max_heading_deg = 45.0;
};

/// Fails when the dataset has no ground truth. With the map's observers (in the dataset's
/// frame), marks the frames on the mapped roads (LocalizationErrors::on_map).
Result<LocalizationErrors> EvaluateLocalization(const Dataset& dataset,
                                                const LocalizationRun& run,
                                                const std::vector<MapObserver>* observers = nullptr,
                                                const OnMapOptions& on_map = {});

/// Judges every map point association of the run against the world: right when, from the true
/// camera pose, the landmark's true point (the world's keypoint of its class and index nearest
/// it) projects nearer the detection's pixel than any other true keypoint of that class and
/// index, and within the loose gate (30 px); unjudged where the runner-up lies within
/// PerceptionEvalOptions::match_px as near. `map` as the run was given it.
void JudgeAssociations(const Dataset& dataset,
                       const LocalizationRun& run,
                       const SemanticMap& map,
                       const WorldTruth& truth,
                       LocalizationErrors* errors);

/// Root mean square of the finite values.
ErrorStats RmseOf(const std::vector<double>& errors);

/// DIR/trajectory.tum (the IMU pose of every frame with a pose, world ENU, as groundtruth.tum),
/// states.csv, stats.json, summary.md, and with errors, timeline.png and errors.png.
Status WriteLocalizationReport(const Dataset& dataset,
                               const LocalizationRun& run,
                               const LocalizationErrors* errors,
                               const std::string& dir);

}  // namespace semroad
