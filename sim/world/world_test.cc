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
