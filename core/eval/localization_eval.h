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
#include "core/io/dataset.h"
#include "core/localization/localization_run.h"

namespace semroad {

struct ErrorStats {
  int frames = 0;
  double rmse_m = std::nan("");
  double max_m = std::nan("");
};

struct LocalizationErrors {
  std::vector<double> error_m;  // per frame; NaN without a pose
  std::array<ErrorStats, kNumLocalizerStates> by_state;
  ErrorStats all;                              // every frame with a pose
  ErrorStats after_lock;                       // from the first tight lock to the end
  double first_tight_s = std::nan("");         // after the first GPS fix
  double false_lock_m = 1.0;                   // tight tracking this far off is a false lock
  int false_lock_frames = 0, false_locks = 0;  // frames, and runs of them
};

/// Fails when the dataset has no ground truth.
Result<LocalizationErrors> EvaluateLocalization(const Dataset& dataset, const LocalizationRun& run);

/// Root mean square of the finite values.
ErrorStats StatsOf(const std::vector<double>& errors);

/// DIR/trajectory.tum (the IMU pose of every frame with a pose, world ENU, as groundtruth.tum),
/// states.csv, stats.json, summary.md, and with errors, timeline.png and errors.png.
Status WriteLocalizationReport(const Dataset& dataset,
                               const LocalizationRun& run,
                               const LocalizationErrors* errors,
                               const std::string& dir);

}  // namespace semroad
