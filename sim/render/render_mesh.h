#pragma once

// The world cut into square chunks of render vertices: each triangle of every mesh gets the
// material the shaders draw it with (sim/render/shaders.cc), the chunk of its centroid, and
// positions relative to the chunk's origin so that float precision holds far from the world's
// origin.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/world/world.h"

namespace semroad::sim {

/// Materials the fragment shader knows (the values are shared with the GLSL source).
enum class Material : int {
  kAsphalt = 0,
  kTerrain = 1,
  kPaintWhite = 2,
  kPaintYellow = 3,
  kMetal = 4,
  kSignBack = 5,
  kSignFace = 6,  // textured
  kFacade = 7,    // textured
  kRoof = 8,
  kTrunk = 9,
  kFoliage = 10,
  kConifer = 11,
  kFence = 12,
  kCarBody = 13,
  kCarGlass = 14,
  kLampHead = 15,
  kSignalHead = 16,
};

/// Materials are drawn in groups, each by its own shader program: 0 asphalt, 1 paint, 2 terrain,
/// 3 textured (sign faces, facades), 4 plain objects, 5 foliage (last: it may discard).
inline constexpr int kMaterialGroups = 6;
inline constexpr int kPlainGroup = 4;
inline constexpr int kFoliageGroup = 5;
/// Groups 0 to 2 are the ground: they receive shadows but cast none worth drawing.
inline constexpr int kFirstCasterGroup = 3;
int MaterialGroup(Material m);

/// One vertex as the GPU reads it.
struct RenderVertex {
  float position[3];  // relative to the chunk (or prototype) origin, metres
  float normal[3];
  float uv[2];
  float color[3];  // albedo, linear RGB (textured materials: a tint)
  float material;  // Material
  float layer;     // texture array layer (0: none)
};

struct RenderChunk {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // world position of the local origin
  Eigen::AlignedBox3d bounds;                        // world
  std::vector<RenderVertex> vertices;
  std::vector<uint32_t> indices;  // grouped by material group, in group order
  std::array<size_t, kMaterialGroups + 1> group_first{};  // index ranges of the groups
};

/// The textures as array layers: layer 0 is plain white, then TextureNames() in order.
int TextureLayer(const std::string& texture);

/// Every entity and lane of the world as chunks of `chunk_size_m` (empty chunks dropped), in a
/// fixed order.
std::vector<RenderChunk> BuildRenderChunks(const World& world, double chunk_size_m);

/// One mesh as a single chunk around its own origin with one material and albedo (traffic).
RenderChunk BuildPrototypeChunk(const Mesh& body, const Mesh& glass);

}  // namespace semroad::sim
