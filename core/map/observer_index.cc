#include "core/map/observer_index.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace semroad {

ObserverIndex::ObserverIndex(const std::vector<MapObserver>& observers, double cell_m)
    : cell_m_(cell_m) {
  SEMROAD_CHECK(cell_m > 0.0) << "cell_m must be > 0";
  for (size_t i = 0; i < observers.size(); ++i) {
    const Eigen::Vector2d p = observers[i].p_world_cam.head<2>();
    positions_.push_back(p);
    cells_[Key(Cell(p.x()), Cell(p.y()))].push_back(static_cast<int>(i));
  }
}

int64_t ObserverIndex::Cell(double v) const {
  return static_cast<int64_t>(std::floor(v / cell_m_));
}

std::vector<int> ObserverIndex::Within(const Eigen::Vector3d& p_world, double radius_m) const {
  std::vector<int> out;
  const Eigen::Vector2d p = p_world.head<2>();
  if (!(radius_m >= 0.0) || !std::isfinite(radius_m) || !p.allFinite()) return out;
  const auto take = [&](const std::vector<int>& cell) {
    for (int i : cell) {
      if ((positions_[i] - p).norm() <= radius_m) out.push_back(i);
    }
  };
  // A radius spanning more cells than the map holds reads the map's cells instead.
  const double span = 2.0 * radius_m / cell_m_ + 2.0;
  if (span * span > static_cast<double>(cells_.size())) {
    for (const auto& [key, cell] : cells_) take(cell);
  } else {
    for (int64_t x = Cell(p.x() - radius_m); x <= Cell(p.x() + radius_m); ++x) {
      for (int64_t y = Cell(p.y() - radius_m); y <= Cell(p.y() + radius_m); ++y) {
        const auto it = cells_.find(Key(x, y));
        if (it != cells_.end()) take(it->second);
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace semroad
