#include "core/map/observer_index.h"

namespace semroad {
namespace {

std::vector<Eigen::Vector2d> Horizontal(const std::vector<MapObserver>& observers) {
  std::vector<Eigen::Vector2d> out;
  for (const MapObserver& o : observers) out.push_back(o.p_world_cam.head<2>());
  return out;
}

}  // namespace

ObserverIndex::ObserverIndex(const std::vector<MapObserver>& observers, double cell_m)
    : grid_(Horizontal(observers), cell_m) {}

std::vector<int> ObserverIndex::Within(const Eigen::Vector3d& p_world, double radius_m) const {
  return grid_.Within(p_world.head<2>(), radius_m);
}

}  // namespace semroad
