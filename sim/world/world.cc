#include "sim/world/world.h"

#include <cmath>
#include <sstream>

#include "core/common/check.h"
#include "sim/world/generator_internal.h"

namespace semroad::sim {

std::string WorldOptions::Check() const {
  std::ostringstream s;
  const auto range = [&](const char* name, double v, double lo, double hi) {
    if (s.tellp() == 0 && !(v >= lo && v <= hi))
      s << name << " must be in [" << lo << ", " << hi << "], got " << v;
  };
  range("loop_width_m", loop_width_m, 150, 5000);
  range("loop_height_m", loop_height_m, 150, 5000);
  range("corner_radius_m", corner_radius_m, 15, 500);
  range("corner_clothoid_m", corner_clothoid_m, 0, 200);
  range("corner_jitter_m", corner_jitter_m, 0, 0.1 * std::min(loop_width_m, loop_height_m));
  range("cross_streets", cross_streets, 0, 2);
  range("cross_street_overhang_m", cross_street_overhang_m, 20, 1000);
  range("lanes_per_direction", lanes_per_direction, 1, 4);
  range("cross_lanes_per_direction", cross_lanes_per_direction, 1, 4);
  range("lane_width_m", lane_width_m, 2.5, 5.0);
  range("design_speed_kmh", design_speed_kmh, 20, 130);
  range("max_grade", max_grade, 0, 0.06);
  range("hills", hills, 0, 20);
  range("vertical_curve_m", vertical_curve_m, 10, 500);
  range("max_crossfall", max_crossfall, 0, 0.08);
  range("lamp_spacing_min_m", lamp_spacing_min_m, 10, 200);
  range("lamp_spacing_max_m", lamp_spacing_max_m, lamp_spacing_min_m, 200);
  range("lamp_height_min_m", lamp_height_min_m, 4, 20);
  range("lamp_height_max_m", lamp_height_max_m, lamp_height_min_m, 20);
  range("sign_spacing_m", sign_spacing_m, 20, 2000);
  range("background_density", background_density, 0, 1);
  return s.str();
}

double Road::WrapS(double s_m) const {
  const double length = length_m();
  if (!closed) return std::clamp(s_m, 0.0, length);
  const double w = std::fmod(s_m, length);
  return w < 0 ? w + length : w;
}

const Road* World::FindRoad(const std::string& name) const {
  for (const Road& r : roads) {
    if (r.name == name) return &r;
  }
  return nullptr;
}

double World::TotalRoadLength() const {
  double total = 0.0;
  for (const Road& r : roads) total += r.length_m();
  return total;
}

std::array<Eigen::Vector2d, 4> Footprint::Corners() const {
  const Eigen::Vector2d ax(std::cos(yaw_rad), std::sin(yaw_rad));
  const Eigen::Vector2d ay(-ax.y(), ax.x());
  const Eigen::Vector2d x = half_extent_m.x() * ax, y = half_extent_m.y() * ay;
  return {center_m - x - y, center_m + x - y, center_m + x + y, center_m - x + y};
}

bool Footprint::Contains(const Eigen::Vector3d& p, double tolerance_m) const {
  if (p.z() < z_min_m - tolerance_m || p.z() > z_max_m + tolerance_m) return false;
  const Eigen::Vector2d d = p.head<2>() - center_m;
  const Eigen::Vector2d ax(std::cos(yaw_rad), std::sin(yaw_rad));
  const Eigen::Vector2d ay(-ax.y(), ax.x());
  return std::abs(d.dot(ax)) <= half_extent_m.x() + tolerance_m &&
         std::abs(d.dot(ay)) <= half_extent_m.y() + tolerance_m;
}

bool Footprint::Overlaps(const Footprint& other) const {
  if (z_max_m <= other.z_min_m || other.z_max_m <= z_min_m) return false;
  const auto a = Corners(), b = other.Corners();
  // Separating axis theorem: the four edge normals of the two rectangles.
  for (const auto* box : {&a, &b}) {
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector2d edge = (*box)[i + 1] - (*box)[i];
      const Eigen::Vector2d axis(-edge.y(), edge.x());
      double a_min = 1e300, a_max = -1e300, b_min = 1e300, b_max = -1e300;
      for (const auto& p : a) {
        a_min = std::min(a_min, p.dot(axis));
        a_max = std::max(a_max, p.dot(axis));
      }
      for (const auto& p : b) {
        b_min = std::min(b_min, p.dot(axis));
        b_max = std::max(b_max, p.dot(axis));
      }
      if (a_max <= b_min || b_max <= a_min) return false;
    }
  }
  return true;
}

namespace internal {

std::vector<std::pair<int, int>> PlacementIndex::Cells(const Footprint& f) const {
  Eigen::AlignedBox2d box;
  for (const auto& c : f.Corners()) box.extend(c);
  std::vector<std::pair<int, int>> cells;
  const int x0 = static_cast<int>(std::floor(box.min().x() / cell_m_));
  const int x1 = static_cast<int>(std::floor(box.max().x() / cell_m_));
  const int y0 = static_cast<int>(std::floor(box.min().y() / cell_m_));
  const int y1 = static_cast<int>(std::floor(box.max().y() / cell_m_));
  for (int x = x0; x <= x1; ++x) {
    for (int y = y0; y <= y1; ++y) cells.push_back({x, y});
  }
  return cells;
}

bool PlacementIndex::IsFree(const std::vector<Footprint>& footprints) const {
  for (const Footprint& f : footprints) {
    for (const auto& cell : Cells(f)) {
      const auto it = grid_.find(cell);
      if (it == grid_.end()) continue;
      for (int i : it->second) {
        if (footprints_[i].Overlaps(f)) return false;
      }
    }
  }
  return true;
}

void PlacementIndex::Add(const Footprint& footprint) {
  const int id = static_cast<int>(footprints_.size());
  footprints_.push_back(footprint);
  for (const auto& cell : Cells(footprint)) grid_[cell].push_back(id);
}

}  // namespace internal

World GenerateWorld(const WorldOptions& options) {
  const std::string problem = options.Check();
  SEMROAD_CHECK(problem.empty()) << "invalid world options: " << problem;
  World world;
  world.options = options;
  const Random root(options.seed);
  // One stream per stage, so a change in one stage's draws leaves the others' worlds alone.
  Random roads_random = root.Fork(1), poles_random = root.Fork(2), background_random = root.Fork(3);
  int next_id = 1;  // 0 is "no instance" in label images
  internal::BuildRoads(options, roads_random, &world);
  internal::BuildSurfaces(&world, &next_id);
  internal::BuildMarkings(&world, &next_id);
  internal::PlacementIndex index;
  internal::AddRoadCorridors(world, &index);
  internal::BuildPoles(&world, poles_random, &index, &next_id);
  internal::BuildBackground(&world, background_random, &index, &next_id);
  return world;
}

}  // namespace semroad::sim
