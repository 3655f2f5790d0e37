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

/// A mapping's keyframe trajectory against ground truth (the paper's Table V).
struct MappingTrajectoryError {
  std::string mapping;  // "semantic", "conventional", "GNSS-inertial"
  double rmse_m = 0.0, max_m = 0.0;
  int keyframes = 0;
};

struct RunMapEntry {
  std::string drive;
  size_t bytes = 0, landmarks = 0, splines = 0;
  double distance_m = 0.0;
  std::optional<MapErrors> errors;                   // against the world's ground truth
  std::vector<MappingTrajectoryError> trajectories;  // Table V, where known
};

struct RunDriveEntry {
  std::string drive;
  LocalizationRun run;
  std::optional<LocalizationErrors> errors;
};

/// Another map of the same drive, and the drives localized on it: the semantic map of box
/// objects alone (the paper's ablation: no lanes, no dash corners), or a conventional point map
/// (core/pointmap).
struct RunMapRow {
  enum class Kind { kSemanticObjects, kConventional };
  Kind kind = Kind::kConventional;
  int keep_per_keyframe = 0;        // conventional: the set cover's K; 0: every point
  bool binary_descriptors = false;  // conventional: BRISK's bits, not the 10-float projection
  size_t bytes = 0, points = 0;
  std::vector<RunDriveEntry> drives;  // in the order of the semantic map's
};

/// How the job went: each stage's wall time and the process's peak memory when it ended, and
/// what the datasets hold.
struct RunStages {
  struct Stage {
    std::string name;
    double seconds = 0.0;
    double peak_mib = 0.0;  // the process's peak resident memory so far
  };
  std::vector<Stage> stages;
  bool reused_datasets = false;  // the world and datasets of an earlier run of this scenario
  size_t dataset_bytes = 0, frame_bytes = 0;
  bool frames_kept = true;
};

/// Localization fails on a drive (Table II's "failed") when the localizer tracks the map for less
/// than 80 % of the drive's frames on the mapped roads (LocalizationErrors::on_map, where known)
/// after its first GPS fix, never locks tight, or is off by more than 5 m RMSE from its first
/// tight lock. A drive never on the map does not fail (Table II: "off the map").
bool LocalizationFailed(const RunDriveEntry& drive);

/// Writes DIR/report.md, DIR/results.json (the same from run to run) and DIR/timing.json (wall
/// times, latency, memory: the machine's): the map, every drive on it, and Table II (each map's
/// size against the semantic map's, and its RMSE per drive) with the other maps.
Status WriteRunReport(const std::string& scenario,
                      const RunMapEntry& map,
                      const std::vector<RunDriveEntry>& drives,
                      const std::vector<RunMapRow>& other_maps,
                      const RunStages& stages,
                      const std::string& dir);

}  // namespace semroad
