#pragma once

// Binary glTF 2.0 (.glb) through tinygltf, for the world (sim/world/gltf_export) and the map
// (core/map/map_gltf): triangle meshes as nodes with JSON extras, one material per semantic
// class, all below a root node that turns the ENU frame (z up) into glTF's y-up.

#include <tiny_gltf.h>

#include <Eigen/Core>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/common/semantic_class.h"
#include "core/geometry/geodesy.h"
#include "core/geometry/mesh.h"

namespace semroad {

class GlbBuilder {
 public:
  explicit GlbBuilder(const std::string& generator);

  /// The material of a class (created once): its base colour and roughness; yellow for yellow
  /// paint.
  int Material(SemanticClass c, bool yellow);
  /// A new plain material of that base colour (linear RGB) and roughness.
  int ColorMaterial(const std::string& name, double r, double g, double b, double roughness);
  /// A material that draws a texture, embedded once as the PNG `png_of` makes, white-lit.
  int TexturedMaterial(const std::string& texture, const std::function<std::string()>& png_of);
  /// Adds the parts (mesh, material) as one glTF mesh relative to their bounds' centre (floats
  /// keep millimetres that way) and returns the node holding it.
  int Node(const std::string& name,
           const std::vector<std::pair<const Mesh*, int>>& parts,
           tinygltf::Value::Object extras);
  /// The file's bytes: the nodes `children` below the ENU root, in one scene.
  std::string Finish(const std::vector<int>& children,
                     const std::string& scene_name,
                     tinygltf::Value::Object scene_extras);

 private:
  int View(const void* data, size_t bytes, int target);
  int Accessor(int view,
               int component,
               int type,
               size_t count,
               std::vector<double> min = {},
               std::vector<double> max = {});
  tinygltf::Primitive Primitive(const Mesh& mesh, const Eigen::Vector3d& center, int material);

  tinygltf::Model model_;
  std::map<std::pair<int, bool>, int> materials_;
  std::map<std::string, int> textured_materials_;
};

/// A node's extras for a semantic entity: class, class id, instance id, and subtype and road
/// when given (empty, -1 otherwise).
tinygltf::Value::Object EntityExtras(SemanticClass c,
                                     int instance_id,
                                     const std::string& subtype = "",
                                     int road = -1);

/// A scene's extras for a georeferenced ENU frame: the origin and a note on the frame.
tinygltf::Value::Object GeoreferenceExtras(const GeodeticPosition& origin);

}  // namespace semroad
