#pragma once

// The localizer's first query (Sec. II-I): which observers of the map lie within 30 m of a
// coarse GPS fix. A uniform grid over the ENU plane, cells the size of the usual radius, so a
// query reads the few cells around the fix instead of every observer of a city's map.

#include <Eigen/Core>
#include <vector>

#include "core/geometry/point_grid.h"
#include "core/map/semantic_map.h"

namespace semroad {

class ObserverIndex {
 public:
  explicit ObserverIndex(const std::vector<MapObserver>& observers, double cell_m = 30.0);

  /// Indices of the observers whose camera lies within `radius_m` of `p_world` in the
  /// horizontal plane (GPS heights are poor), ascending.
  std::vector<int> Within(const Eigen::Vector3d& p_world, double radius_m) const;

 private:
  PointGrid2d grid_;
};

}  // namespace semroad
