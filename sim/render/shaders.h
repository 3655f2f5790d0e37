#pragma once

// GLSL 4.50 sources of the renderer's passes (sim/render/scene_renderer.cc).

#include <string>

namespace semroad::sim::shaders {

/// The colour pass: world geometry and traffic, lit by sun, sky, street lamps and headlights.
/// The fragment source is compiled once per material group after SceneFragmentHeader(group).
extern const char* const kSceneVertex;
extern const char* const kSceneFragment;
/// The version line and the group's define; every group but foliage (which discards fragments
/// of bare crowns) runs early depth tests, so hidden fragments are never shaded.
std::string SceneFragmentHeader(int group);
/// Depth from the sun for shadow mapping.
extern const char* const kShadowVertex;
extern const char* const kShadowFragment;
/// The sky behind everything, from each pixel's view ray.
extern const char* const kSkyVertex;
extern const char* const kSkyFragment;

/// Most street lamps lit at once (the nearest).
inline constexpr int kMaxLamps = 24;

}  // namespace semroad::sim::shaders
