#include "sim/world/world.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include "sim/scenario/scenario.h"
#include "sim/world/gltf_export.h"
#include "sim/world/ground_truth_io.h"
#include "tests/test_support.h"

namespace semroad::sim {
namespace {

constexpr double kCmTol = 0.01;  // 1 cm: the tolerance for widths, lengths and heights

WorldOptions ScenarioWorld(const std::string& name) {
  const Result<Scenario> s = LoadScenario(testing::SourcePath("scenarios/" + name + ".yaml"));
  SEMROAD_CHECK(s.ok()) << s.error().message;
  return s->world;
}

class WorldTest : public ::testing::TestWithParam<std::string> {
 protected:
  static const World& Get(const std::string& name) {
    static std::map<std::string, World> cache;
    auto it = cache.find(name);
    if (it == cache.end()) it = cache.emplace(name, GenerateWorld(ScenarioWorld(name))).first;
    return it->second;
  }
  const World& world() const { return Get(GetParam()); }
};

Eigen::Vector3d Mid(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return 0.5 * (a + b); }

TEST_P(WorldTest, LaneWidthsMatchTheConfiguration) {
  const World& w = world();
  int measured = 0;
  for (const Road& road : w.roads) {
    // Lines of one stretch (same s range), by lateral offset; the double centre line counts as
    // one boundary at its middle.
    std::map<double, std::vector<const LaneMarking*>> stretches;
    for (const LaneMarking& m : w.lanes) {
      if (m.road_id == road.id) stretches[m.s_begin_m].push_back(&m);
    }
    for (auto& [begin, lines] : stretches) {
      std::sort(lines.begin(), lines.end(),
                [](auto* a, auto* b) { return a->lateral_m < b->lateral_m; });
      ASSERT_EQ(lines.size(),
                static_cast<size_t>(2 + road.lanes_forward - 1 + road.lanes_backward - 1 + 2));
      std::vector<std::vector<Eigen::Vector3d>> boundaries;
      for (size_t i = 0; i < lines.size(); ++i) {
        const LaneMarking* m = lines[i];
        std::vector<Eigen::Vector3d> centre;
        for (size_t k = 0; k < m->left_contour.size(); ++k)
          centre.push_back(Mid(m->left_contour[k], m->right_contour[k]));
        if (m->yellow && i + 1 < lines.size() && lines[i + 1]->yellow) {
          const LaneMarking* other = lines[++i];
          for (size_t k = 0; k < centre.size(); ++k) {
            centre[k] = Mid(centre[k], Mid(other->left_contour[k], other->right_contour[k]));
          }
        }
        boundaries.push_back(centre);
      }
      for (size_t b = 0; b + 1 < boundaries.size(); ++b) {
        for (size_t k = 0; k < boundaries[b].size(); k += 7) {
          EXPECT_NEAR((boundaries[b][k] - boundaries[b + 1][k]).norm(), road.lane_width_m, kCmTol)
              << "road " << road.name << " boundary " << b << " sample " << k;
          ++measured;
        }
      }
    }
  }
  EXPECT_GT(measured, 500);
}

TEST_P(WorldTest, DashAndGapLengthsMatchTheDesignSpeed) {
  const World& w = world();
  int dashes = 0;
  for (const LaneMarking& m : w.lanes) {
    if (m.semantic_class != SemanticClass::kLaneDashed) continue;
    ASSERT_FALSE(m.dash_corners.empty());
    for (size_t i = 0; i < m.dash_corners.size(); ++i) {
      const auto& c = m.dash_corners[i];
      // Chords through the paint's centre; on these radii they are shorter than the arc by < 5 mm.
      EXPECT_NEAR((Mid(c[2], c[3]) - Mid(c[0], c[1])).norm(), w.options.DashLength(), kCmTol);
      EXPECT_NEAR((c[0] - c[1]).norm(), w.options.PaintWidth(), 1e-3);
      if (i > 0) {
        const auto& p = m.dash_corners[i - 1];
        EXPECT_NEAR((Mid(c[0], c[1]) - Mid(p[2], p[3])).norm(), w.options.GapLength(), kCmTol);
      }
      ++dashes;
    }
  }
  EXPECT_GT(dashes, 50);
}

TEST_P(WorldTest, MarkingsLieOnTheRoadSurfaceBeneathThem) {
  const World& w = world();
  testing::HeightQuery road_surface;
  for (const Entity& e : w.entities) {
    if (e.semantic_class == SemanticClass::kRoad) road_surface.Add(e.mesh);
  }
  int checked = 0;
  const auto check = [&](const Mesh& mesh, const std::string& what) {
    for (const Eigen::Vector3d& p : mesh.positions) {
      const std::optional<double> z = road_surface.HeightBelow(p, p.z() + 0.005);
      ASSERT_TRUE(z.has_value()) << what << ": no road below " << p.transpose();
      EXPECT_GT(p.z() - *z, 0.0) << what;
      EXPECT_LT(p.z() - *z, kCmTol) << what << " at " << p.transpose();
      ++checked;
    }
  };
  for (const LaneMarking& m : w.lanes) check(m.mesh, "lane " + std::to_string(m.instance_id));
  for (const Entity& e : w.entities) {
    if (IsGroundClass(e.semantic_class)) check(e.mesh, SemanticClassName(e.semantic_class));
  }
  EXPECT_GT(checked, 10000);
}

TEST_P(WorldTest, LoopClosesWithContinuousCurvature) {
  const Road& loop = *world().FindRoad("loop");
  const ReferenceLine& plan = loop.surface.plan;
  EXPECT_LT((plan.Evaluate(plan.length_m()).position_m - plan.Evaluate(0).position_m).norm(), 1e-6);
  EXPECT_NEAR(plan.Evaluate(plan.length_m()).heading_rad - plan.Evaluate(0).heading_rad, 2 * M_PI,
              1e-9);
  int clothoids = 0;
  for (size_t i = 1; i < plan.primitives().size(); ++i) {
    const double s = plan.PrimitiveStart(static_cast<int>(i));
    EXPECT_NEAR(plan.Evaluate(s - 1e-7).curvature_per_m, plan.Evaluate(s + 1e-7).curvature_per_m,
                1e-8);
    const PlanPrimitive& p = plan.primitives()[i];
    if (p.curvature_start_per_m != p.curvature_end_per_m) {
      ++clothoids;
      // kappa(s) = s / A^2 from the clothoid's flat end.
      const double a2 = p.length_m / std::abs(p.curvature_end_per_m - p.curvature_start_per_m);
      EXPECT_NEAR(
          std::abs(plan.Evaluate(s + 0.25 * p.length_m).curvature_per_m - p.curvature_start_per_m),
          0.25 * p.length_m / a2, 1e-12);
    }
  }
  EXPECT_EQ(clothoids, 8);  // two per corner
}

TEST_P(WorldTest, GradesAndCrossfallStayWithinTheirLimits) {
  const World& w = world();
  const Road& loop = *w.FindRoad("loop");
  double max_grade = 0.0, max_crossfall = 0.0;
  for (double s = 0.0; s < loop.length_m(); s += 0.5) {
    max_grade = std::max(max_grade, std::abs(loop.surface.grade.Value(s)));
    max_crossfall = std::max(max_crossfall, std::abs(loop.surface.crossfall.Value(s)));
  }
  EXPECT_LE(max_grade, w.options.max_grade + 1e-12);
  EXPECT_GE(max_grade, 0.7 * w.options.max_grade);  // the hills use at least 70 % of the limit
  EXPECT_NEAR(max_crossfall, w.options.max_crossfall, 1e-9);
  // The hills return to the base elevation: the loop closes in height too.
  EXPECT_NEAR(loop.surface.Elevation(loop.length_m()), loop.surface.Elevation(0.0), 1e-9);
  // Roads meet at the same height at every junction.
  for (const Junction& j : w.junctions) {
    EXPECT_NEAR(w.road(j.road_a).surface.Point(j.s_a_m, 0).z(),
                w.road(j.road_b).surface.Point(j.s_b_m, 0).z(), 1e-6);
  }
}

TEST_P(WorldTest, NoTwoObjectsIntersectAndNoneStandsOnARoad) {
  const World& w = world();
  std::vector<std::pair<int, const Footprint*>> prisms;
  for (size_t i = 0; i < w.entities.size(); ++i) {
    const Entity& e = w.entities[i];
    for (const Footprint& f : e.footprints) prisms.push_back({static_cast<int>(i), &f});
    // The prisms really bound the mesh.
    if (e.footprints.empty()) continue;
    std::vector<Eigen::Vector3d> vertices = e.mesh.positions;
    vertices.insert(vertices.end(), e.textured_mesh.positions.begin(),
                    e.textured_mesh.positions.end());
    for (const Eigen::Vector3d& p : vertices) {
      bool inside = false;
      for (const Footprint& f : e.footprints) inside |= f.Contains(p, 1e-6);
      ASSERT_TRUE(inside) << SemanticClassName(e.semantic_class) << " " << e.instance_id
                          << " vertex " << p.transpose() << " outside its footprints";
    }
  }
  for (size_t a = 0; a < prisms.size(); ++a) {
    for (size_t b = a + 1; b < prisms.size(); ++b) {
      if (prisms[a].first == prisms[b].first) continue;
      ASSERT_FALSE(prisms[a].second->Overlaps(*prisms[b].second))
          << SemanticClassName(w.entities[prisms[a].first].semantic_class) << " and "
          << SemanticClassName(w.entities[prisms[b].first].semantic_class) << " intersect";
    }
  }
  // Nothing below a vehicle's height (4.5 m) reaches into any road, measured from the roads'
  // reference lines directly.
  std::vector<std::vector<Eigen::Vector2d>> lines;
  for (const Road& r : w.roads) {
    std::vector<Eigen::Vector2d> line;
    for (double s = 0.0; s <= r.length_m(); s += 1.0)
      line.push_back(r.surface.plan.Evaluate(s).position_m);
    lines.push_back(line);
  }
  int objects = 0;
  for (const Entity& e : w.entities) {
    if (e.footprints.empty()) continue;
    ++objects;
    for (size_t v = 0; v < e.mesh.positions.size(); v += 3) {
      const Eigen::Vector3d& p = e.mesh.positions[v];
      for (const Road& r : w.roads) {
        if (p.z() > r.surface.Elevation(0) + 20.0) continue;  // far above any road here
        const double d = testing::PlanDistanceToPolyline(p.head<2>(), lines[r.id]);
        if (d < r.HalfWidth()) {
          EXPECT_GT(p.z(), 4.5 - 0.5)
              << SemanticClassName(e.semantic_class) << " over road " << r.name;
        }
      }
    }
  }
  EXPECT_GT(objects, 100);
}

TEST_P(WorldTest, EveryPoleAndSignTypeIsPresentWithItsKeypoints) {
  const World& w = world();
  std::map<SemanticClass, int> count;
  std::set<std::string> panel_shapes;
  for (const Entity& e : w.entities) {
    ++count[e.semantic_class];
    if (e.semantic_class == SemanticClass::kStreetLamp) {
      ASSERT_EQ(e.keypoints.size(), 3u);
      const double height = e.keypoints[1].p_world.z() - e.keypoints[0].p_world.z();
      EXPECT_GE(height, w.options.lamp_height_min_m);
      EXPECT_LE(height, w.options.lamp_height_max_m);
    }
    if (e.semantic_class == SemanticClass::kSignPole) {
      panel_shapes.insert(e.subtype);
      double bottom = 1e9;
      for (size_t k = 3; k < e.keypoints.size(); ++k)
        bottom = std::min(bottom, e.keypoints[k].p_world.z());
      EXPECT_GE(bottom - e.keypoints[0].p_world.z(), 2.1 - 1e-9) << "panel bottom edge below 2.1 m";
    }
    const std::map<SemanticClass, size_t> expected_keypoints = {
        {SemanticClass::kArrowStraight, 7}, {SemanticClass::kArrowLeft, 9},
        {SemanticClass::kArrowRight, 9},    {SemanticClass::kDiamond, 4},
        {SemanticClass::kStopLine, 4},      {SemanticClass::kCrosswalk, 4},
        {SemanticClass::kTrafficLight, 7}};
    if (const auto it = expected_keypoints.find(e.semantic_class); it != expected_keypoints.end()) {
      EXPECT_EQ(e.keypoints.size(), it->second) << SemanticClassName(e.semantic_class);
    }
  }
  for (SemanticClass c :
       {SemanticClass::kArrowStraight, SemanticClass::kArrowLeft, SemanticClass::kArrowRight,
        SemanticClass::kDiamond, SemanticClass::kStopLine, SemanticClass::kCrosswalk,
        SemanticClass::kStreetLamp, SemanticClass::kSignPole, SemanticClass::kTrafficLight,
        SemanticClass::kBuilding, SemanticClass::kTree, SemanticClass::kFence,
        SemanticClass::kParkedCar}) {
    EXPECT_GT(count[c], 0) << "no " << SemanticClassName(c);
  }
  EXPECT_EQ(panel_shapes, (std::set<std::string>{"circle", "octagon", "rectangle", "triangle"}));
  // One traffic light and one stop line per approach.
  EXPECT_EQ(count[SemanticClass::kTrafficLight], static_cast<int>(w.stops.size()));
  EXPECT_EQ(count[SemanticClass::kStopLine], static_cast<int>(w.stops.size()));
  std::set<int> ids;
  for (const Entity& e : w.entities) EXPECT_TRUE(ids.insert(e.instance_id).second);
  for (const LaneMarking& m : w.lanes) EXPECT_TRUE(ids.insert(m.instance_id).second);
  EXPECT_EQ(ids.count(0), 0u);  // 0 means "no instance"
}

TEST_P(WorldTest, GlbLoadsBackWithEveryEntitysExtras) {
  const World& w = world();
  const std::string path = ::testing::TempDir() + "/world_" + GetParam() + ".glb";
  ASSERT_TRUE(WriteWorldGlb(w, path).ok());
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path)) << err;
  std::map<int, std::string> by_id;
  for (const tinygltf::Node& node : model.nodes) {
    if (!node.extras.Has("instance_id")) continue;
    by_id[node.extras.Get("instance_id").Get<int>()] = node.extras.Get("class").Get<std::string>();
    EXPECT_EQ(
        node.extras.Get("class_id").Get<int>(),
        static_cast<int>(*SemanticClassFromName(node.extras.Get("class").Get<std::string>())));
  }
  EXPECT_EQ(by_id.size(), w.entities.size() + w.lanes.size());
  for (const Entity& e : w.entities)
    EXPECT_EQ(by_id[e.instance_id], SemanticClassName(e.semantic_class));
  for (const LaneMarking& m : w.lanes)
    EXPECT_EQ(by_id[m.instance_id], SemanticClassName(m.semantic_class));
  EXPECT_NEAR(model.scenes[0].extras.Get("origin").Get("latitude_deg").Get<double>(),
              w.options.origin.latitude_deg, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, WorldTest, ::testing::Values("town_loop", "hills"));

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(World, SameSeedSameBytesOtherSeedOtherWorld) {
  WorldOptions options = ScenarioWorld("town_loop");
  const std::string dir = ::testing::TempDir() + "/determinism";
  ASSERT_TRUE(WriteWorldGroundTruth(GenerateWorld(options), dir + "/a").ok());
  ASSERT_TRUE(WriteWorldGroundTruth(GenerateWorld(options), dir + "/b").ok());
  const std::string glb = WorldToGlb(GenerateWorld(options));
  EXPECT_EQ(glb, WorldToGlb(GenerateWorld(options)));
  for (const char* f : {"entities.json", "lanes.json", "roads.json"}) {
    EXPECT_EQ(Slurp(dir + "/a/" + f), Slurp(dir + "/b/" + f)) << f;
  }
  options.seed += 1;
  const World other = GenerateWorld(options);
  EXPECT_NE(glb, WorldToGlb(other));
  ASSERT_TRUE(WriteWorldGroundTruth(other, dir + "/c").ok());
  EXPECT_NE(Slurp(dir + "/a/entities.json"), Slurp(dir + "/c/entities.json"));
}

TEST(World, OptionsCheckNamesTheField) {
  WorldOptions o;
  o.lane_width_m = 9.0;
  EXPECT_NE(o.Check().find("lane_width_m"), std::string::npos);
  EXPECT_THROW(GenerateWorld(o), CheckError);
}

}  // namespace
}  // namespace semroad::sim
