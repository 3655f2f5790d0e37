#pragma once

#include <string>

#include "core/common/result.h"
#include "sim/world/world.h"

namespace semroad::sim {

/// The world as a binary glTF 2.0 (.glb) through tinygltf: one node per entity and painted line,
/// its semantic class, class id, instance id, subtype and road in the node's `extras`, one
/// material per class. Nodes hang below a root node that turns the ENU world (z up) into glTF's
/// y-up convention, so viewers show it the right way up; the scene's extras hold the
/// georeference origin.
std::string WorldToGlb(const World& world);

/// Writes WorldToGlb to `path` atomically.
Status WriteWorldGlb(const World& world, const std::string& path);

}  // namespace semroad::sim
