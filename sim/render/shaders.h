#pragma once

// GLSL 4.50 sources of the renderer's passes (sim/render/scene_renderer.cc).

#include <string>

namespace semroad::sim::shaders {

/// The colour pass: world geometry and traffic, lit by sun, sky, street lamps and headlights.
/// The fragment source is compiled once per material group after SceneFragmentHeader(group).
extern const char* const kSceneVertex;
extern const char* const kSceneFragment;
/// Value noise (Hash, Noise over vec3) that the scene and sky fragment shaders share.
extern const char* const kNoiseFunctions;
/// The version line, the group's define and kNoiseFunctions; every group but foliage (which
/// discards fragments of bare crowns) runs early depth tests, so hidden fragments are never shaded.
std::string SceneFragmentHeader(int group);
/// Depth from the sun for shadow mapping.
extern const char* const kShadowVertex;
extern const char* const kShadowFragment;
/// The sky behind everything, from each pixel's view ray (after "#version 450 core" and
/// kNoiseFunctions).
extern const char* const kSkyVertex;
extern const char* const kSkyFragment;

/// Most street lamps lit at once (the nearest).
inline constexpr int kMaxLamps = 24;

}  // namespace semroad::sim::shaders
