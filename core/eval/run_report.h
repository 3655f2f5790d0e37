#pragma once

// The main job's report (`semroad run`): the map of the scenario's mapping drive and every
// localization drive on it, in one table (DIR/report.md) and one file (DIR/results.json).

#include <optional>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/eval/localization_eval.h"
#include "core/eval/map_eval.h"

namespace semroad {

struct RunMapEntry {
  std::string drive;
  size_t bytes = 0, landmarks = 0, splines = 0;
  double distance_m = 0.0;
  std::optional<MapErrors> errors;  // against the world's ground truth
};

struct RunDriveEntry {
  std::string drive;
  LocalizationRun run;
  std::optional<LocalizationErrors> errors;
};

/// Writes DIR/report.md and DIR/results.json.
Status WriteRunReport(const std::string& scenario,
                      const RunMapEntry& map,
                      const std::vector<RunDriveEntry>& drives,
                      const std::string& dir);

}  // namespace semroad
