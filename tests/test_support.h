#pragma once

// Helpers shared by the test executables (header-only; linked as semroad_test_support).

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/geometry/mesh.h"

namespace semroad::testing {

/// A path inside the source tree (scenarios, assets).
inline std::string SourcePath(const std::string& relative) {
  return std::string(SEMROAD_SOURCE_DIR) + "/" + relative;
}

/// Heights of a set of meshes seen from above: where a vertical line through (x, y) meets the
/// highest triangle, found through a uniform grid of triangle bounds. Independent of how the
/// meshes were generated, so it can check what lies on what.
class HeightQuery {
 public:
  explicit HeightQuery(double cell_m = 5.0) : cell_m_(cell_m) {}

  void Add(const Mesh& mesh) {
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      const int id = static_cast<int>(triangles_.size());
      triangles_.push_back({mesh.positions[mesh.indices[t]], mesh.positions[mesh.indices[t + 1]],
                            mesh.positions[mesh.indices[t + 2]]});
      Eigen::Vector2d lo = triangles_.back()[0].head<2>(), hi = lo;
      for (const auto& p : triangles_.back()) {
        lo = lo.cwiseMin(p.head<2>());
        hi = hi.cwiseMax(p.head<2>());
      }
      for (int x = Cell(lo.x()); x <= Cell(hi.x()); ++x) {
        for (int y = Cell(lo.y()); y <= Cell(hi.y()); ++y) grid_[{x, y}].push_back(id);
      }
    }
  }

  /// The highest surface height below z_max at (x, y), if any triangle covers that point.
  std::optional<double> HeightBelow(const Eigen::Vector3d& p, double z_max) const {
    const auto it = grid_.find({Cell(p.x()), Cell(p.y())});
    if (it == grid_.end()) return std::nullopt;
    std::optional<double> best;
    for (int id : it->second) {
      const auto& tri = triangles_[id];
      const Eigen::Vector2d a = tri[0].head<2>(), b = tri[1].head<2>(), c = tri[2].head<2>();
      const double det = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
      if (std::abs(det) < 1e-12) continue;
      const Eigen::Vector2d q = p.head<2>() - a;
      const double u = (q.x() * (c - a).y() - q.y() * (c - a).x()) / det;
      const double v = ((b - a).x() * q.y() - (b - a).y() * q.x()) / det;
      constexpr double kEdge = -1e-9;
      if (u < kEdge || v < kEdge || u + v > 1 - kEdge) continue;
      const double z = tri[0].z() + u * (tri[1].z() - tri[0].z()) + v * (tri[2].z() - tri[0].z());
      if (z <= z_max && (!best || z > *best)) best = z;
    }
    return best;
  }

 private:
  int Cell(double v) const { return static_cast<int>(std::floor(v / cell_m_)); }
  double cell_m_;
  std::vector<std::array<Eigen::Vector3d, 3>> triangles_;
  std::map<std::pair<int, int>, std::vector<int>> grid_;
};

/// Distance from a point to a polyline in the x-y plane.
inline double PlanDistanceToPolyline(const Eigen::Vector2d& p,
                                     const std::vector<Eigen::Vector2d>& line) {
  double best = 1e300;
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const Eigen::Vector2d d = line[i + 1] - line[i];
    const double t = std::clamp((p - line[i]).dot(d) / std::max(d.squaredNorm(), 1e-18), 0.0, 1.0);
    best = std::min(best, (line[i] + t * d - p).norm());
  }
  return best;
}

}  // namespace semroad::testing
