#include "core/map/observer_index.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry/random.h"

namespace semroad {
namespace {

// The grid must give exactly what a scan of every observer gives, for radii below, at and above
// its cell size and for fixes off the map.
TEST(ObserverIndexTest, FindsExactlyTheObserversAScanFinds) {
  Random random(7);
  std::vector<MapObserver> observers(2000);
  for (MapObserver& o : observers) {
    o.p_world_cam = Eigen::Vector3d(random.Uniform(-800, 800), random.Uniform(-500, 500),
                                    random.Uniform(-20, 20));
  }
  const ObserverIndex index(observers);
  int found = 0;
  for (int q = 0; q < 300; ++q) {
    const Eigen::Vector3d fix(random.Uniform(-900, 900), random.Uniform(-600, 600),
                              random.Uniform(-50, 50));
    for (double radius : {0.0, 10.0, 30.0, 75.0, 2000.0}) {
      std::vector<int> scan;
      for (size_t i = 0; i < observers.size(); ++i) {
        if ((observers[i].p_world_cam - fix).head<2>().norm() <= radius)
          scan.push_back(static_cast<int>(i));
      }
      EXPECT_EQ(index.Within(fix, radius), scan) << "radius " << radius;
      found += static_cast<int>(scan.size());
    }
  }
  EXPECT_GT(found, 1000);  // the queries do hit observers
  // No radius or no fix: nothing, not a crash.
  EXPECT_TRUE(index.Within(Eigen::Vector3d::Zero(), -1.0).empty());
  EXPECT_TRUE(index.Within(Eigen::Vector3d::Zero(), std::nan("")).empty());
  EXPECT_TRUE(index.Within(Eigen::Vector3d::Constant(std::nan("")), 30.0).empty());
}

}  // namespace
}  // namespace semroad
