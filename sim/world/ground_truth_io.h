#pragma once

#include <string>

#include "core/common/result.h"
#include "sim/world/world.h"

namespace semroad::sim {

/// Writes the world's exact ground truth as JSON into `dir` (created if needed), each file
/// atomically, coordinates in the local ENU frame in metres (rounded to 0.1 mm):
///   roads.json     roads (plan primitives, lanes, length) and junctions
///   entities.json  every ground sign, pole object and background object: class, instance id,
///                  subtype, road, indexed keypoints (sim/world/keypoints.h), bounds
///   lanes.json     every painted line: class, colour, lateral offset, width, dense left and
///                  right contours (every 0.5 m along its road) and the dashes' corners
/// Each file carries "format", "version" and the georeference "origin".
Status WriteWorldGroundTruth(const World& world, const std::string& dir);

}  // namespace semroad::sim
