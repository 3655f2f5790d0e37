#include "core/io/glb_builder.h"

#include <cstring>
#include <sstream>

namespace semroad {
namespace {

using tinygltf::Value;

// Base colour (linear RGB) and roughness of each class's material.
struct Look {
  double r, g, b, roughness;
};
Look LookOf(SemanticClass c, bool yellow) {
  switch (c) {
    case SemanticClass::kRoad:
      return {0.08, 0.08, 0.09, 0.9};
    case SemanticClass::kTerrain:
      return {0.20, 0.32, 0.12, 1.0};
    case SemanticClass::kLaneSolid:
    case SemanticClass::kLaneDashed:
      return yellow ? Look{0.85, 0.62, 0.05, 0.6} : Look{0.85, 0.85, 0.85, 0.6};
    case SemanticClass::kStreetLamp:
      return {0.35, 0.36, 0.38, 0.4};
    case SemanticClass::kSignPole:
      return {0.75, 0.08, 0.06, 0.5};
    case SemanticClass::kTrafficLight:
      return {0.10, 0.10, 0.10, 0.5};
    case SemanticClass::kBuilding:
      return {0.55, 0.50, 0.45, 0.9};
    case SemanticClass::kTree:
      return {0.12, 0.35, 0.08, 1.0};
    case SemanticClass::kFence:
      return {0.40, 0.28, 0.15, 0.9};
    case SemanticClass::kParkedCar:
      return {0.15, 0.25, 0.55, 0.3};
    default:
      return {0.85, 0.85, 0.85, 0.6};  // ground signs: white paint
  }
}

}  // namespace

GlbBuilder::GlbBuilder(const std::string& generator) {
  model_.asset.version = "2.0";
  model_.asset.generator = generator;
  model_.buffers.emplace_back();
}

int GlbBuilder::Material(SemanticClass c, bool yellow) {
  const std::pair<int, bool> key(static_cast<int>(c), yellow);
  const auto it = materials_.find(key);
  if (it != materials_.end()) return it->second;
  const Look look = LookOf(c, yellow);
  return materials_[key] =
             ColorMaterial(std::string(SemanticClassName(c)) + (yellow ? "_yellow" : ""), look.r,
                           look.g, look.b, look.roughness);
}

int GlbBuilder::ColorMaterial(
    const std::string& name, double r, double g, double b, double roughness) {
  tinygltf::Material m;
  m.name = name;
  m.pbrMetallicRoughness.baseColorFactor = {r, g, b, 1.0};
  m.pbrMetallicRoughness.metallicFactor = 0.0;
  m.pbrMetallicRoughness.roughnessFactor = roughness;
  model_.materials.push_back(m);
  return static_cast<int>(model_.materials.size()) - 1;
}

int GlbBuilder::TexturedMaterial(const std::string& texture,
                                 const std::function<std::string()>& png_of) {
  const auto it = textured_materials_.find(texture);
  if (it != textured_materials_.end()) return it->second;
  const std::string png = png_of();
  tinygltf::Image image;
  image.name = texture;
  image.mimeType = "image/png";
  image.bufferView = View(png.data(), png.size(), 0);
  model_.images.push_back(image);
  if (model_.samplers.empty()) {
    tinygltf::Sampler sampler;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
    sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
    model_.samplers.push_back(sampler);
  }
  tinygltf::Texture t;
  t.name = texture;
  t.sampler = 0;
  t.source = static_cast<int>(model_.images.size()) - 1;
  model_.textures.push_back(t);
  tinygltf::Material m;
  m.name = texture;
  m.pbrMetallicRoughness.baseColorTexture.index = static_cast<int>(model_.textures.size()) - 1;
  m.pbrMetallicRoughness.metallicFactor = 0.0;
  m.pbrMetallicRoughness.roughnessFactor = 0.8;
  model_.materials.push_back(m);
  return textured_materials_[texture] = static_cast<int>(model_.materials.size()) - 1;
}

int GlbBuilder::Node(const std::string& name,
                     const std::vector<std::pair<const Mesh*, int>>& parts,
                     Value::Object extras) {
  tinygltf::Node node;
  node.name = name;
  node.extras = Value(std::move(extras));
  Eigen::AlignedBox3d bounds;
  for (const auto& [mesh, material] : parts) {
    if (!mesh->empty()) bounds.extend(mesh->Bounds());
  }
  if (!bounds.isEmpty()) {
    const Eigen::Vector3d center = bounds.center();
    node.translation = {center.x(), center.y(), center.z()};
    tinygltf::Mesh m;
    m.name = name;
    for (const auto& [mesh, material] : parts) {
      if (!mesh->empty()) m.primitives.push_back(Primitive(*mesh, center, material));
    }
    model_.meshes.push_back(m);
    node.mesh = static_cast<int>(model_.meshes.size()) - 1;
  }
  model_.nodes.push_back(node);
  return static_cast<int>(model_.nodes.size()) - 1;
}

std::string GlbBuilder::Finish(const std::vector<int>& children,
                               const std::string& scene_name,
                               Value::Object scene_extras) {
  tinygltf::Node root;
  root.name = scene_name + "_enu";
  // glTF is y-up: rotate ENU (z up) by -90 deg about x, so that (x, y, z) -> (x, z, -y).
  root.rotation = {-0.70710678118654752, 0.0, 0.0, 0.70710678118654752};
  root.children = children;
  model_.nodes.push_back(root);
  tinygltf::Scene scene;
  scene.name = scene_name;
  scene.nodes = {static_cast<int>(model_.nodes.size()) - 1};
  scene.extras = Value(std::move(scene_extras));
  model_.scenes.push_back(scene);
  model_.defaultScene = 0;
  std::ostringstream out;
  tinygltf::TinyGLTF gltf;
  gltf.WriteGltfSceneToStream(&model_, out, /*prettyPrint=*/false, /*writeBinary=*/true);
  return out.str();
}

int GlbBuilder::View(const void* data, size_t bytes, int target) {
  std::vector<unsigned char>& buffer = model_.buffers[0].data;
  const size_t offset = buffer.size();
  buffer.resize(offset + bytes);
  std::memcpy(buffer.data() + offset, data, bytes);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = bytes;
  view.target = target;  // 0 (none) for images
  // Keep every view 4-byte aligned.
  buffer.resize((buffer.size() + 3) / 4 * 4, 0);
  model_.bufferViews.push_back(view);
  return static_cast<int>(model_.bufferViews.size()) - 1;
}

int GlbBuilder::Accessor(int view,
                         int component,
                         int type,
                         size_t count,
                         std::vector<double> min,
                         std::vector<double> max) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = component;
  a.type = type;
  a.count = count;
  a.minValues = std::move(min);
  a.maxValues = std::move(max);
  model_.accessors.push_back(a);
  return static_cast<int>(model_.accessors.size()) - 1;
}

tinygltf::Primitive GlbBuilder::Primitive(const Mesh& mesh,
                                          const Eigen::Vector3d& center,
                                          int material) {
  std::vector<float> positions, normals;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = Eigen::Vector3f::Constant(-1e30f);
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const Eigen::Vector3f p = (mesh.positions[i] - center).cast<float>();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    positions.insert(positions.end(), {p.x(), p.y(), p.z()});
    const Eigen::Vector3f n = mesh.normals[i].normalized();
    normals.insert(normals.end(), {n.x(), n.y(), n.z()});
  }
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.material = material;
  primitive.attributes["POSITION"] = Accessor(
      View(positions.data(), positions.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, mesh.positions.size(),
      {lo.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), hi.z()});
  primitive.attributes["NORMAL"] =
      Accessor(View(normals.data(), normals.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER),
               TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, mesh.positions.size());
  primitive.indices =
      Accessor(View(mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t),
                    TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
               TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, mesh.indices.size());
  if (!mesh.uvs.empty()) {
    primitive.attributes["TEXCOORD_0"] =
        Accessor(View(mesh.uvs.data(), mesh.uvs.size() * sizeof(Eigen::Vector2f),
                      TINYGLTF_TARGET_ARRAY_BUFFER),
                 TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, mesh.uvs.size());
  }
  return primitive;
}

Value::Object EntityExtras(SemanticClass c, int instance_id, const std::string& subtype, int road) {
  Value::Object extras;
  extras["class"] = Value(std::string(SemanticClassName(c)));
  extras["class_id"] = Value(static_cast<int>(c));
  extras["instance_id"] = Value(instance_id);
  if (!subtype.empty()) extras["subtype"] = Value(subtype);
  if (road >= 0) extras["road"] = Value(road);
  return extras;
}

Value::Object GeoreferenceExtras(const GeodeticPosition& origin) {
  Value::Object o;
  o["latitude_deg"] = Value(origin.latitude_deg);
  o["longitude_deg"] = Value(origin.longitude_deg);
  o["altitude_m"] = Value(origin.altitude_m);
  Value::Object extras;
  extras["origin"] = Value(std::move(o));
  extras["frame"] = Value(std::string("ENU about origin; the root node turns it y-up"));
  return extras;
}

}  // namespace semroad
