#pragma once

#include <string>

#include "core/common/result.h"

namespace semroad::sim {

/// Writes the assets the world generator places, for people and other tools, into `dir`:
///   textures/<name>.png  every texture of sim/assets/textures.h
///   catalog.glb          one object of each kind (sim/world/objects.h), textured
/// The repository keeps the result in scenes/ (`semroad scenes --out scenes`); a test checks
/// that it matches what the code draws.
Status WriteSceneAssets(const std::string& dir);

}  // namespace semroad::sim
