#pragma once

// Stages of GenerateWorld (sim/world/world.cc), one file each. Not a public interface.

#include <map>
#include <utility>
#include <vector>

#include "core/geometry/random.h"
#include "sim/world/world.h"

namespace semroad::sim::internal {

/// Footprints of everything placed so far (road corridors included), in a uniform grid, so new
/// objects can be placed without overlap.
class PlacementIndex {
 public:
  explicit PlacementIndex(double cell_m = 20.0) : cell_m_(cell_m) {}
  /// True when none of the footprints overlaps anything placed.
  bool IsFree(const std::vector<Footprint>& footprints) const;
  void Add(const Footprint& footprint);
  void Add(const std::vector<Footprint>& footprints) {
    for (const Footprint& f : footprints) Add(f);
  }

 private:
  std::vector<std::pair<int, int>> Cells(const Footprint& f) const;
  double cell_m_;
  std::vector<Footprint> footprints_;
  std::map<std::pair<int, int>, std::vector<int>> grid_;
};

/// Roads (loop and cross streets) with elevation and crossfall, and their junctions.
void BuildRoads(const WorldOptions& options, Random& random, World* world);
/// Road surface and terrain meshes.
void BuildSurfaces(World* world, int* next_id);
/// Painted lines with contours and dash corners; stop lines, crosswalks, arrows, diamonds.
void BuildMarkings(World* world, int* next_id);
/// Corridors of the roads for the placement index (vehicles' clearance above the surface).
void AddRoadCorridors(const World& world, PlacementIndex* index);
/// Street lamps, sign poles and traffic lights.
void BuildPoles(World* world, Random& random, PlacementIndex* index, int* next_id);
/// Buildings, trees, fences and parked cars.
void BuildBackground(World* world, Random& random, PlacementIndex* index, int* next_id);

/// Junction-free intervals [begin, end] of a road (end may exceed the length on closed roads,
/// meaning the interval wraps), with `margin_m` more cut on each side of every junction box.
std::vector<std::pair<double, double>> FreeIntervals(const World& world,
                                                     int road_id,
                                                     double margin_m);

}  // namespace semroad::sim::internal
