#pragma once

// Points of the horizontal plane binned in square cells, for "which lie within r of p" queries
// that read the few cells around p instead of every point.

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace semroad {

class PointGrid2d {
 public:
  PointGrid2d(std::vector<Eigen::Vector2d> points, double cell_m);

  /// Indices of the points within `radius_m` of `p`, ascending; none for a negative or
  /// non-finite radius or point.
  std::vector<int> Within(const Eigen::Vector2d& p, double radius_m) const;

 private:
  int64_t Cell(double v) const;
  static int64_t Key(int64_t x, int64_t y) { return x * 1000003 + y; }

  std::vector<Eigen::Vector2d> points_;
  double cell_m_;
  std::unordered_map<int64_t, std::vector<int>> cells_;
};

}  // namespace semroad
