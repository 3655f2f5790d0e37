#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <vector>

namespace semroad {

/// Distance from p to the segment [a, b].
inline double SegmentDistance(const Eigen::Vector2d& p,
                              const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t =
      ab.squaredNorm() > 0.0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

/// Distance from p to a polyline (a single point counts as one); infinity when it is empty.
inline double PolylineDistance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& line) {
  double best = std::numeric_limits<double>::infinity();
  if (line.size() == 1) best = (line[0] - p).norm();
  for (size_t i = 1; i < line.size(); ++i)
    best = std::min(best, SegmentDistance(p, line[i - 1], line[i]));
  return best;
}

}  // namespace semroad
