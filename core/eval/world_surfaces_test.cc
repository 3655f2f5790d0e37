#include "core/eval/world_surfaces.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/eval/map_eval.h"
#include "core/io/glb_builder.h"

namespace semroad {
namespace {

TEST(DistanceToTriangleTest, MatchesTheNearestOfDenselySampledPoints) {
  const Eigen::Vector3d a(0, 0, 0), b(2, 0, 0), c(0, 1, 0.5);
  // Above the face, beyond each edge and beyond each vertex.
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.5, 0.3, 1.0), Eigen::Vector3d(1.0, -1.0, 0.2),
        Eigen::Vector3d(1.5, 1.0, 0.0), Eigen::Vector3d(-1.0, 0.5, 0.3), Eigen::Vector3d(-1, -1, 0),
        Eigen::Vector3d(3, -0.5, 0), Eigen::Vector3d(0, 2, 1)}) {
    double best = 1e9;
    constexpr int n = 400;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        const Eigen::Vector3d q = a + (b - a) * i / n + (c - a) * j / n;
        best = std::min(best, (p - q).norm());
      }
    }
    // The samples are 5 mm apart along the longer edge: the nearest is within 4 mm of the truth.
    EXPECT_NEAR(DistanceToTriangle(p, a, b, c), best, 4e-3) << p.transpose();
    EXPECT_LE(DistanceToTriangle(p, a, b, c), best + 1e-12) << p.transpose();
  }
}

TEST(PoleSurfacesTest, ReadsThePoleObjectsOfAWorldGlbInEnu) {
  // A lamp's pole (a 0.2 m box, 6 m high, 500 m east of the origin) and a diamond on the road:
  // only the pole is read, where it stands.
  GlbBuilder builder("test");
  const Mesh pole = MakeBox({500.0, -20.0, 3.0}, {0.1, 0.1, 3.0}, 0.0);
  const Mesh diamond = MakeBox({480.0, -20.0, 0.0}, {1.5, 0.6, 0.005}, 0.0);
  const std::vector<int> nodes = {
      builder.Node("street_lamp_7", {{&pole, builder.Material(SemanticClass::kStreetLamp, false)}},
                   EntityExtras(SemanticClass::kStreetLamp, 7)),
      builder.Node("diamond_8", {{&diamond, builder.Material(SemanticClass::kDiamond, false)}},
                   EntityExtras(SemanticClass::kDiamond, 8))};
  const std::string path = ::testing::TempDir() + "/pole_surfaces.glb";
  std::ofstream(path, std::ios::binary) << builder.Finish(nodes, "world", {});
  const Result<std::vector<EntitySurface>> surfaces = ReadPoleSurfaces(path);
  ASSERT_TRUE(surfaces.ok()) << surfaces.error().message;
  ASSERT_EQ(surfaces->size(), 1u);
  EXPECT_EQ(surfaces->front().instance_id, 7);
  EXPECT_EQ(surfaces->front().triangles.size(), 12u);
  // 0.4 m in front of the pole's face at 4 m up; floats 500 m out hold 0.1 mm.
  EXPECT_NEAR(DistanceToSurfaces(*surfaces, {500.5, -20.0, 4.0}), 0.4, 1e-4);
  EXPECT_NEAR(DistanceToSurfaces(*surfaces, {500.0, -20.0, 6.5}), 0.5, 1e-4);

  // The map's classical points are judged against it, apart from the deep keypoints.
  WorldTruth truth;
  truth.pole_surfaces = surfaces.value();
  SemanticMap map;
  MapLandmark corner;
  corner.semantic_class = SemanticClass::kStreetLamp;
  corner.index = kClassicalPointIndex;
  corner.p_world = {500.0, -19.8, 2.0};  // 0.1 m beside the pole
  map.landmarks = {corner};
  const MapErrors errors = EvaluateMap(map, truth);
  EXPECT_EQ(errors.classical.count, 1);
  EXPECT_NEAR(errors.classical.median_m, 0.1, 1e-4);
  EXPECT_EQ(errors.landmarks.count, 0);

  std::ofstream(path, std::ios::binary) << "glTF but not really";
  const Result<std::vector<EntitySurface>> bad = ReadPoleSurfaces(path);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find(path), std::string::npos);
}

}  // namespace
}  // namespace semroad
