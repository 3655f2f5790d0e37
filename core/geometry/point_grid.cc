#include "core/geometry/point_grid.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace semroad {

PointGrid2d::PointGrid2d(std::vector<Eigen::Vector2d> points, double cell_m)
    : points_(std::move(points)), cell_m_(cell_m) {
  SEMROAD_CHECK(cell_m > 0.0) << "cell_m must be > 0";
  for (size_t i = 0; i < points_.size(); ++i)
    cells_[Key(Cell(points_[i].x()), Cell(points_[i].y()))].push_back(static_cast<int>(i));
}

int64_t PointGrid2d::Cell(double v) const { return static_cast<int64_t>(std::floor(v / cell_m_)); }

std::vector<int> PointGrid2d::Within(const Eigen::Vector2d& p, double radius_m) const {
  std::vector<int> out;
  if (!(radius_m >= 0.0) || !std::isfinite(radius_m) || !p.allFinite()) return out;
  const auto take = [&](const std::vector<int>& cell) {
    for (int i : cell) {
      if ((points_[i] - p).norm() <= radius_m) out.push_back(i);
    }
  };
  // A radius spanning more cells than the grid holds reads the grid's cells instead.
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
