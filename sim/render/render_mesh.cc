#include "sim/render/render_mesh.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "core/common/check.h"
#include "core/geometry/random.h"
#include "sim/assets/textures.h"

namespace semroad::sim {
namespace {

// Albedos (linear RGB) of the untextured materials; per-instance variation is added on top.
Eigen::Vector3f BaseAlbedo(Material m) {
  switch (m) {
    case Material::kAsphalt:
      return {0.09f, 0.09f, 0.095f};
    case Material::kTerrain:
      return {0.10f, 0.20f, 0.05f};
    case Material::kPaintWhite:
      return {0.78f, 0.78f, 0.76f};
    case Material::kPaintYellow:
      return {0.72f, 0.48f, 0.05f};
    case Material::kMetal:
      return {0.32f, 0.33f, 0.35f};
    case Material::kSignBack:
      return {0.45f, 0.46f, 0.48f};
    case Material::kRoof:
      return {0.28f, 0.22f, 0.20f};
    case Material::kTrunk:
      return {0.16f, 0.10f, 0.06f};
    case Material::kFoliage:
      return {0.07f, 0.20f, 0.04f};
    case Material::kConifer:
      return {0.04f, 0.12f, 0.05f};
    case Material::kFence:
      return {0.30f, 0.20f, 0.11f};
    case Material::kCarBody:
      return {0.20f, 0.20f, 0.22f};
    case Material::kCarGlass:
      return {0.03f, 0.035f, 0.04f};
    case Material::kLampHead:
      return {0.55f, 0.55f, 0.50f};
    case Material::kSignalHead:
      return {0.02f, 0.02f, 0.02f};
    default:
      return {1.0f, 1.0f, 1.0f};
  }
}

// Per-instance variety for roofs and parked cars.
Eigen::Vector3f InstanceAlbedo(Material m, int instance_id) {
  Random random(MixSeed(0x5e3a11, static_cast<uint64_t>(instance_id)));
  if (m == Material::kCarBody) {
    static const Eigen::Vector3f kPaints[] = {{0.60f, 0.60f, 0.62f}, {0.03f, 0.03f, 0.035f},
                                              {0.45f, 0.04f, 0.03f}, {0.05f, 0.12f, 0.40f},
                                              {0.30f, 0.30f, 0.32f}, {0.70f, 0.68f, 0.62f}};
    return kPaints[random.UniformInt(0, 5)];
  }
  const float scale = static_cast<float>(random.Uniform(0.75, 1.25));
  return BaseAlbedo(m) * scale;
}

// The material of one triangle of an entity's untextured mesh, from where it lies on the object.
Material MaterialOf(const Entity& e, const Eigen::Vector3d& centroid, double base_z) {
  const auto near_keypoint = [&](int index, double radius_m) {
    for (const Keypoint& k : e.keypoints) {
      if (k.index == index) return (centroid - k.p_world).norm() < radius_m;
    }
    return false;
  };
  switch (e.semantic_class) {
    case SemanticClass::kRoad:
      return Material::kAsphalt;
    case SemanticClass::kTerrain:
      return Material::kTerrain;
    case SemanticClass::kStreetLamp:
      return near_keypoint(2, 0.5) ? Material::kLampHead : Material::kMetal;
    case SemanticClass::kTrafficLight:
      return near_keypoint(2, 0.7) ? Material::kSignalHead : Material::kMetal;
    case SemanticClass::kSignPole: {
      // The pole stands at keypoint 0; the rest is the panel's back and rim.
      const Eigen::Vector2d axis = e.keypoints.at(0).p_world.head<2>();
      return (centroid.head<2>() - axis).norm() < 0.1 ? Material::kMetal : Material::kSignBack;
    }
    case SemanticClass::kBuilding:
      return Material::kRoof;
    case SemanticClass::kTree: {
      // The trunk is a cylinder of radius 0.18 m about the footprint's centre (MakeTree).
      const Eigen::Vector2d axis = e.footprints.at(0).center_m;
      const bool trunk = (centroid.head<2>() - axis).norm() < 0.19;
      if (trunk) return Material::kTrunk;
      return e.subtype == "conifer" ? Material::kConifer : Material::kFoliage;
    }
    case SemanticClass::kFence:
      return Material::kFence;
    case SemanticClass::kParkedCar:
      // The cabin sits above the body's top at 1.05 m (MakeParkedCar).
      return centroid.z() > base_z + 1.06 ? Material::kCarGlass : Material::kCarBody;
    default:
      return Material::kPaintWhite;  // ground signs
  }
}

void GroupTriangles(RenderChunk* chunk);

class ChunkBuilder {
 public:
  explicit ChunkBuilder(double size_m) : size_m_(size_m) {}

  // Adds a mesh whose triangles get materials from `material_of(centroid)`.
  template <typename MaterialFn, typename AlbedoFn>
  void Add(const Mesh& mesh, int layer, MaterialFn material_of, AlbedoFn albedo_of) {
    const uint64_t mesh_serial = next_mesh_++;
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      const uint32_t* tri = &mesh.indices[3 * t];
      const Eigen::Vector3d centroid =
          (mesh.positions[tri[0]] + mesh.positions[tri[1]] + mesh.positions[tri[2]]) / 3.0;
      const Material material = material_of(centroid);
      const Eigen::Vector3f albedo = albedo_of(material);
      const std::pair<int64_t, int64_t> cell{
          static_cast<int64_t>(std::floor(centroid.x() / size_m_)),
          static_cast<int64_t>(std::floor(centroid.y() / size_m_))};
      auto [it, inserted] = cells_.try_emplace(cell);
      Cell& c = it->second;
      if (inserted) {
        c.chunk.origin =
            Eigen::Vector3d((cell.first + 0.5) * size_m_, (cell.second + 0.5) * size_m_, 0.0);
      }
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = tri[k];
        // Vertices are shared within a mesh and material (materials are per triangle).
        const uint64_t key =
            (mesh_serial << 40) | (static_cast<uint64_t>(v) << 5) | static_cast<uint64_t>(material);
        auto [slot, fresh] = c.vertex_of.try_emplace(key, 0u);
        if (fresh) {
          slot->second = static_cast<uint32_t>(c.chunk.vertices.size());
          c.chunk.vertices.push_back(MakeVertex(mesh, v, c.chunk.origin, material, albedo, layer));
          c.chunk.bounds.extend(mesh.positions[v]);
        }
        c.chunk.indices.push_back(slot->second);
      }
    }
  }

  std::vector<RenderChunk> Finish() {
    std::vector<RenderChunk> out;
    for (auto& [cell, c] : cells_) {
      GroupTriangles(&c.chunk);
      out.push_back(std::move(c.chunk));
    }
    return out;
  }

  static RenderVertex MakeVertex(const Mesh& mesh,
                                 uint32_t v,
                                 const Eigen::Vector3d& origin,
                                 Material material,
                                 const Eigen::Vector3f& albedo,
                                 int layer) {
    RenderVertex r;
    const Eigen::Vector3d p = mesh.positions[v] - origin;
    for (int i = 0; i < 3; ++i) {
      r.position[i] = static_cast<float>(p[i]);
      r.normal[i] = mesh.normals[v][i];
      r.color[i] = albedo[i];
    }
    r.uv[0] = mesh.uvs.empty() ? 0.0f : mesh.uvs[v].x();
    r.uv[1] = mesh.uvs.empty() ? 0.0f : mesh.uvs[v].y();
    r.material = static_cast<float>(material);
    r.layer = static_cast<float>(layer);
    return r;
  }

 private:
  struct Cell {
    RenderChunk chunk;
    std::unordered_map<uint64_t, uint32_t> vertex_of;
  };
  double size_m_;
  uint64_t next_mesh_ = 0;
  std::map<std::pair<int64_t, int64_t>, Cell> cells_;  // ordered: a fixed chunk order
};

// Orders the triangles by material group (a material is the same on all three vertices).
void GroupTriangles(RenderChunk* chunk) {
  std::array<std::vector<uint32_t>, kMaterialGroups> groups;
  for (size_t t = 0; t < chunk->indices.size(); t += 3) {
    const auto m =
        static_cast<Material>(static_cast<int>(chunk->vertices[chunk->indices[t]].material));
    std::vector<uint32_t>& to = groups[MaterialGroup(m)];
    to.insert(to.end(), chunk->indices.begin() + t, chunk->indices.begin() + t + 3);
  }
  chunk->indices.clear();
  for (int g = 0; g < kMaterialGroups; ++g) {
    chunk->group_first[g] = chunk->indices.size();
    chunk->indices.insert(chunk->indices.end(), groups[g].begin(), groups[g].end());
  }
  chunk->group_first[kMaterialGroups] = chunk->indices.size();
}

}  // namespace

int MaterialGroup(Material m) {
  switch (m) {
    case Material::kAsphalt:
      return 0;
    case Material::kPaintWhite:
    case Material::kPaintYellow:
      return 1;
    case Material::kTerrain:
      return 2;
    case Material::kSignFace:
    case Material::kFacade:
      return 3;
    case Material::kFoliage:
      return kFoliageGroup;
    default:
      return kPlainGroup;
  }
}

int TextureLayer(const std::string& texture) {
  const std::vector<std::string> names = TextureNames();
  const auto it = std::find(names.begin(), names.end(), texture);
  SEMROAD_CHECK(it != names.end()) << "unknown texture '" << texture << "'";
  return 1 + static_cast<int>(it - names.begin());
}

std::vector<RenderChunk> BuildRenderChunks(const World& world, double chunk_size_m) {
  SEMROAD_CHECK(chunk_size_m > 1.0) << "chunk size too small";
  ChunkBuilder builder(chunk_size_m);
  for (const Entity& e : world.entities) {
    const double base_z = e.footprints.empty() ? 0.0 : e.footprints.front().z_min_m + 0.01;
    builder.Add(
        e.mesh, 0, [&](const Eigen::Vector3d& c) { return MaterialOf(e, c, base_z); },
        [&](Material m) {
          const bool varied = m == Material::kRoof || m == Material::kCarBody;
          return varied ? InstanceAlbedo(m, e.instance_id) : BaseAlbedo(m);
        });
    if (!e.textured_mesh.empty()) {
      const Material m =
          e.semantic_class == SemanticClass::kBuilding ? Material::kFacade : Material::kSignFace;
      builder.Add(
          e.textured_mesh, TextureLayer(e.texture), [m](const Eigen::Vector3d&) { return m; },
          [](Material) { return Eigen::Vector3f(1.0f, 1.0f, 1.0f); });
    }
  }
  for (const LaneMarking& lane : world.lanes) {
    const Material m = lane.yellow ? Material::kPaintYellow : Material::kPaintWhite;
    builder.Add(
        lane.mesh, 0, [m](const Eigen::Vector3d&) { return m; },
        [](Material m) { return BaseAlbedo(m); });
  }
  return builder.Finish();
}

RenderChunk BuildPrototypeChunk(const Mesh& body, const Mesh& glass) {
  RenderChunk chunk;
  const auto add = [&](const Mesh& mesh, Material material) {
    const uint32_t first = static_cast<uint32_t>(chunk.vertices.size());
    for (uint32_t v = 0; v < mesh.positions.size(); ++v) {
      chunk.vertices.push_back(ChunkBuilder::MakeVertex(mesh, v, Eigen::Vector3d::Zero(), material,
                                                        BaseAlbedo(material), 0));
      chunk.bounds.extend(mesh.positions[v]);
    }
    for (uint32_t i : mesh.indices) chunk.indices.push_back(first + i);
  };
  add(body, Material::kCarBody);
  add(glass, Material::kCarGlass);
  GroupTriangles(&chunk);
  return chunk;
}

}  // namespace semroad::sim
