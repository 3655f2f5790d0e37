#include "core/eval/world_surfaces.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>
#include <limits>

namespace semroad {
namespace {

// The elements of a float VEC3 or uint32 SCALAR accessor, or an empty vector with `error` set.
template <typename T, int N>
std::vector<std::array<T, N>> ReadAccessor(const tinygltf::Model& model,
                                           int index,
                                           std::string* error) {
  std::vector<std::array<T, N>> out;
  if (index < 0 || index >= static_cast<int>(model.accessors.size())) {
    *error = "accessor " + std::to_string(index) + " does not exist";
    return out;
  }
  const tinygltf::Accessor& a = model.accessors[index];
  const int expected_type = N == 1 ? TINYGLTF_TYPE_SCALAR : TINYGLTF_TYPE_VEC3;
  const int expected_component = std::is_same<T, float>::value
                                     ? TINYGLTF_COMPONENT_TYPE_FLOAT
                                     : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  if (a.type != expected_type || a.componentType != expected_component || a.bufferView < 0 ||
      a.bufferView >= static_cast<int>(model.bufferViews.size())) {
    *error = "accessor " + std::to_string(index) + " is not of the expected type";
    return out;
  }
  const tinygltf::BufferView& v = model.bufferViews[a.bufferView];
  const size_t stride = v.byteStride > 0 ? v.byteStride : sizeof(T) * N;
  const size_t begin = v.byteOffset + a.byteOffset;
  if (v.buffer < 0 || v.buffer >= static_cast<int>(model.buffers.size()) ||
      (a.count > 0 &&
       begin + (a.count - 1) * stride + sizeof(T) * N > model.buffers[v.buffer].data.size())) {
    *error = "accessor " + std::to_string(index) + " runs past its buffer";
    return out;
  }
  out.resize(a.count);
  for (size_t i = 0; i < a.count; ++i)
    std::memcpy(out[i].data(), model.buffers[v.buffer].data.data() + begin + i * stride,
                sizeof(T) * N);
  return out;
}

}  // namespace

Result<std::vector<EntitySurface>> ReadPoleSurfaces(const std::string& glb_path) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  if (!loader.LoadBinaryFromFile(&model, &err, &warn, glb_path))
    return Error{glb_path + ": not a readable binary glTF: " + err};
  std::vector<EntitySurface> out;
  for (const tinygltf::Node& node : model.nodes) {
    if (!node.extras.Has("class") || !node.extras.Has("instance_id") || node.mesh < 0) continue;
    const std::optional<SemanticClass> c =
        SemanticClassFromName(node.extras.Get("class").Get<std::string>());
    if (!c || !IsPoleClass(*c)) continue;
    // Entity nodes hang below the root that turns ENU y-up; their translation is in ENU.
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    if (node.translation.size() == 3)
      center = Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]);
    if (node.mesh >= static_cast<int>(model.meshes.size()))
      return Error{glb_path + ": node " + node.name + " names a mesh that does not exist"};
    EntitySurface s;
    s.semantic_class = *c;
    s.instance_id = node.extras.Get("instance_id").Get<int>();
    for (const tinygltf::Primitive& primitive : model.meshes[node.mesh].primitives) {
      const auto position = primitive.attributes.find("POSITION");
      if (position == primitive.attributes.end() || primitive.mode != TINYGLTF_MODE_TRIANGLES)
        continue;
      std::string error;
      const auto positions = ReadAccessor<float, 3>(model, position->second, &error);
      const auto indices = ReadAccessor<uint32_t, 1>(model, primitive.indices, &error);
      if (!error.empty()) return Error{glb_path + ": node " + node.name + ": " + error};
      for (size_t i = 0; i + 2 < indices.size(); i += 3) {
        std::array<Eigen::Vector3d, 3> t;
        for (int k = 0; k < 3; ++k) {
          const uint32_t v = indices[i + k][0];
          if (v >= positions.size())
            return Error{glb_path + ": node " + node.name + ": a triangle index is out of range"};
          t[k] = center +
                 Eigen::Vector3f(positions[v][0], positions[v][1], positions[v][2]).cast<double>();
          s.bounds.extend(t[k]);
        }
        s.triangles.push_back(t);
      }
    }
    if (!s.triangles.empty()) out.push_back(std::move(s));
  }
  return out;
}

double DistanceToSurfaces(const std::vector<EntitySurface>& surfaces, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const EntitySurface& s : surfaces) {
    if (s.bounds.exteriorDistance(p) >= best) continue;
    for (const auto& t : s.triangles)
      best = std::min(best, DistanceToTriangle(p, t[0], t[1], t[2]));
  }
  return best;
}

}  // namespace semroad
