#pragma once

#include <ostream>
#include <string>

#include "core/common/result.h"
#include "sim/scenario/scenario.h"

namespace semroad::sim {

/// What `semroad world` wrote, for its report.
struct WorldJobSummary {
  double road_length_m = 0.0;
  int entities = 0;
  int lanes = 0;
  int junctions = 0;
  int drives = 0;
  double drive_length_m = 0.0;
  double drive_duration_s = 0.0;
};

/// Writes the scenario's generated world (GenerateWorld(scenario.world)), under `out_dir`:
///   world.glb                      the world (sim/world/gltf_export.h)
///   ground_truth/*.json            roads, entities, lanes (sim/world/ground_truth_io.h)
///   ground_truth/<drive>.tum       each drive's body trajectory at 20 Hz, TUM format, ENU
///   topview.png                    the world from above with every route drawn
/// Progress goes to `progress` (one line per stage).
Result<WorldJobSummary> RunWorldJob(const Scenario& scenario,
                                    const World& world,
                                    const std::string& out_dir,
                                    std::ostream& progress);

/// The trajectory of a drive of the scenario in a generated world, or why it cannot be laid.
Result<Trajectory> DriveTrajectory(const Scenario& scenario,
                                   const World& world,
                                   const DriveOptions& drive);

}  // namespace semroad::sim
