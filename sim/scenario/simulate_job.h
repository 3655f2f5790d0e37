#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "sensors/dataset_writer.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace semroad::sim {

/// The first timestamp of every simulated drive: 2026-01-01T00:00:00Z in Unix nanoseconds.
inline constexpr int64_t kDriveEpochNs = 1767225600LL * 1000000000LL;

/// Samples every sensor of a drive along its trajectory: the BMI088 IMU (exact, then noise,
/// saturation and quantization), the drive's GNSS receiver, the camera's frame times, and the
/// ground truth, each sensor from its own stream of the drive's seed.
sensors::DatasetContent SimulateDrive(const Scenario& scenario,
                                      const World& world,
                                      const DriveOptions& drive,
                                      const sensors::BodyMotion& motion);

/// What `semroad simulate` does beyond the scenario.
struct SimulateOptions {
  bool render_frames = true;        // PNG frames, labels and instance images per camera frame
  double max_duration_s = 0.0;      // > 0: only the first seconds of each drive
  std::vector<std::string> drives;  // empty: every drive
};

struct SimulateSummary {
  int drives = 0;
  size_t imu_samples = 0, gnss_fixes = 0, frames = 0, rendered = 0;
  double render_seconds = 0.0;  // wall time spent rendering and labelling
  double duration_s = 0.0;
};

/// `semroad simulate`: one dataset per drive of the scenario's generated world in
/// `out_dir/<drive>/`, with progress per drive. Rendered frames go to mav0/cam0/data/<ns>.png,
/// their labels to mav0/cam0/labels/<ns>.json and instance ids to mav0/cam0/instances/<ns>.png
/// (sim/raycast/labeler.h).
Result<SimulateSummary> RunSimulateJob(const Scenario& scenario,
                                       const World& world,
                                       const std::string& out_dir,
                                       const SimulateOptions& options,
                                       std::ostream& progress);

}  // namespace semroad::sim
