#include "sim/world/world.h"

#include <gtest/gtest.h>

namespace semroad::sim {
namespace {

TEST(World, Generates) {
  WorldOptions o;
  const World w = GenerateWorld(o);
  EXPECT_GT(w.lanes.size(), 0u);
}

}  // namespace
}  // namespace semroad::sim
#include <opencv2/imgcodecs.hpp>
#include "sim/world/topview.h"
namespace semroad::sim {
TEST(World, TopView) {
  WorldOptions o;
  const World w = GenerateWorld(o);
  cv::imwrite("/tmp/topview.png", RenderTopView(w, {}));
}
}
#include <map>
#include <iostream>
namespace semroad::sim {
TEST(World, Counts) {
  const World w = GenerateWorld(WorldOptions{});
  std::map<std::string,int> n;
  for (auto& e : w.entities) n[SemanticClassName(e.semantic_class)]++;
  for (auto& [k,v] : n) std::cout << k << " " << v << "\n";
  std::cout << "stops " << w.stops.size() << " junctions " << w.junctions.size() << " lanes " << w.lanes.size() << "\n";
}
}
