// The map's glTF loads back with a node per landmark class, per spline and for the observers, at
// the map's positions.

#include "core/map/map_gltf.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

namespace semroad {
namespace {

TEST(MapGltfTest, NodesHoldTheMapsEntitiesWhereTheMapHasThem) {
  SemanticMap map;
  map.origin = {30.274, 120.155, 10.0};
  map.observers.push_back({0, {0.0, 0.0, 1.5}, Eigen::Vector3d::Zero(), {0.0, 0.0, 1.7}});
  map.observers.push_back({100, {5.0, 0.0, 1.5}, Eigen::Vector3d::Zero(), {5.0, 0.0, 1.7}});
  map.landmarks.push_back({SemanticClass::kStreetLamp, 1, {12.0, 4.0, 9.0}, {0, 1}});
  map.landmarks.push_back({SemanticClass::kArrowLeft, 0, {8.0, -1.0, 0.0}, {0}});
  map.splines.push_back({SemanticClass::kLaneSolid,
                         true,
                         0.5,
                         {{0.0, 1.8, 0.0}, {5.0, 1.8, 0.0}, {10.0, 1.8, 0.0}, {15.0, 1.8, 0.0}},
                         {0, 1}});
  const std::string glb = MapToGlb(map);
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromMemory(&model, &err, &warn,
                                          reinterpret_cast<const unsigned char*>(glb.data()),
                                          static_cast<unsigned int>(glb.size())))
      << err;
  std::map<std::string, const tinygltf::Node*> nodes;
  for (const tinygltf::Node& n : model.nodes) nodes[n.name] = &n;
  // Two landmark classes, one spline, the observers, and the root that turns ENU to y-up.
  EXPECT_EQ(model.nodes.size(), 5u);
  ASSERT_TRUE(nodes.count("landmarks_street_lamp") && nodes.count("landmarks_arrow_left"));
  ASSERT_TRUE(nodes.count("lane_solid_spline_0") && nodes.count("observers"));
  // A single marker is centred on its landmark: the node sits at its mesh's centre (float
  // vertices relative to it keep well under a millimetre).
  const tinygltf::Node& lamp = *nodes["landmarks_street_lamp"];
  ASSERT_EQ(lamp.translation.size(), 3u);
  EXPECT_NEAR(lamp.translation[0], 12.0, 1e-9);
  EXPECT_NEAR(lamp.translation[1], 4.0, 1e-9);
  EXPECT_NEAR(lamp.translation[2], 9.0, 1e-9);
  EXPECT_EQ(lamp.extras.Get("landmarks").Get<int>(), 1);
  // The ribbon lies on the paint side (left of +x: +y), from the curve at y = 1.8 to 1.9 m.
  const tinygltf::Node& ribbon = *nodes["lane_solid_spline_0"];
  EXPECT_NEAR(ribbon.translation[1], 1.85, 1e-6);
  EXPECT_TRUE(ribbon.extras.Get("paint_left").Get<bool>());
  EXPECT_NEAR(model.scenes[0].extras.Get("origin").Get("altitude_m").Get<double>(), 10.0, 1e-12);
}

}  // namespace
}  // namespace semroad
