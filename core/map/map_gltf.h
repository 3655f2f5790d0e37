#pragma once

// The semantic map in 3D, to open beside the world's world.glb (same ENU frame, same y-up root,
// same class materials): landmarks as small markers, one node per class; each lane spline as a
// thin ribbon on its paint side; the observers as a chain of small boxes facing along the
// camera.

#include <string>

#include "core/common/result.h"
#include "core/map/semantic_map.h"

namespace semroad {

/// The map as binary glTF 2.0 (.glb).
std::string MapToGlb(const SemanticMap& map);

/// Writes MapToGlb to `path` atomically.
Status WriteMapGlb(const SemanticMap& map, const std::string& path);

}  // namespace semroad
