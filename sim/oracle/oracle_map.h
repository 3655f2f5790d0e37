#pragma once

// The map a perfect mapping drive would make of a world (the oracle detector's counterpart for
// localization): every keypoint and dash corner exactly where the world has it, the lane
// contours as splines, observers along a drive's true trajectory. It lets the localizer be
// judged apart from the mapping's errors.

#include <cstdint>
#include <utility>
#include <vector>

#include "core/io/dataset.h"
#include "core/map/semantic_map.h"
#include "sim/world/world.h"

namespace semroad::sim {

// What a map landmark truly is: (instance, keypoint index) for objects, (dash end code, index)
// for dash corners, in the perception evaluation's code (2 (lane * 100000 + dash) + end).
using TruthKey = std::pair<int64_t, int>;

struct OracleMap {
  SemanticMap map;
  std::vector<TruthKey> truth;  // per landmark
};

/// Observers every 5 m of the drive's true trajectory (its ground truth), each landmark seen by
/// the observers that have it in view within 60 m; the lane contours as splines through points
/// 4 m apart.
OracleMap MakeOracleMap(const World& world, const Dataset& mapping_drive);

}  // namespace semroad::sim
