#include "sim/world/gltf_export.h"

#include "core/common/file_io.h"
#include "core/io/glb_builder.h"
#include "sim/assets/textures.h"

namespace semroad::sim {

using tinygltf::Value;

std::string WorldToGlb(const World& world) {
  GlbBuilder builder("semroad world generator");
  std::vector<int> children;
  for (const Entity& e : world.entities) {
    const std::string name =
        std::string(SemanticClassName(e.semantic_class)) + "_" + std::to_string(e.instance_id);
    std::vector<std::pair<const Mesh*, int>> parts = {
        {&e.mesh, builder.Material(e.semantic_class, false)}};
    if (!e.textured_mesh.empty())
      parts.push_back({&e.textured_mesh, builder.TexturedMaterial(e.texture, [&] {
                         return EncodePng(MakeTexture(e.texture));
                       })});
    children.push_back(builder.Node(
        name, parts, EntityExtras(e.semantic_class, e.instance_id, e.subtype, e.road_id)));
  }
  for (const LaneMarking& m : world.lanes) {
    const std::string name =
        std::string(SemanticClassName(m.semantic_class)) + "_" + std::to_string(m.instance_id);
    Value::Object extras =
        EntityExtras(m.semantic_class, m.instance_id, m.yellow ? "yellow" : "white", m.road_id);
    extras["lateral_m"] = Value(m.lateral_m);
    extras["width_m"] = Value(m.width_m);
    children.push_back(builder.Node(name, {{&m.mesh, builder.Material(m.semantic_class, m.yellow)}},
                                    std::move(extras)));
  }
  Value::Object scene_extras = GeoreferenceExtras(world.options.origin);
  scene_extras["seed"] = Value(std::to_string(world.options.seed));  // 64 bits: not a JSON number
  return builder.Finish(children, "world", std::move(scene_extras));
}

Status WriteWorldGlb(const World& world, const std::string& path) {
  return WriteFileAtomic(path, WorldToGlb(world));
}

}  // namespace semroad::sim
