#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "sim/world/world.h"

namespace semroad::sim {

/// A lane change along a route: at `at_m` of route distance, move to `to_lane` over `length_m`.
struct LaneChange {
  double at_m = 0.0;
  int to_lane = 0;
  double length_m = 60.0;
};

/// A turn at a junction onto another road of the network.
struct Turn {
  std::string road;
  bool forward = true;
  int lane = 0;
  double length_m = 200.0;  // driven on the new road (before the next turn, at least this)
};

/// A route: a sequence of lanes through the network. It starts on `road` at `start_s_m`, driven
/// forward (+s) or backward, with lane changes (on this first road); on a closed road it may run
/// several laps, so that one drive revisits places. With `turns`, it drives at least `length_m`
/// (or `laps`) on the first road, turns at the next junction with the first turn's road, and
/// so on.
struct RouteOptions {
  std::string name;
  std::string road;
  bool forward = true;
  int lane = 0;  // 0 is next to the centre line
  double start_s_m = 0.0;
  double length_m = 1000.0;
  double laps = 0.0;  // when > 0: laps of a closed road, instead of length_m
  std::vector<LaneChange> lane_changes;
  std::vector<Turn> turns;
};

/// A route laid onto the world: the centre of the lane driven, sampled every `kStepM` of route
/// distance, with the surface normal and the stops (stop lines it passes).
struct RoutePath {
  static constexpr double kStepM = 1.0;
  std::string name;
  std::vector<Eigen::Vector3d> points;   // on the road surface, world frame
  std::vector<Eigen::Vector3d> normals;  // upward unit normals of the surface
  std::vector<double> curvature_per_m;   // plan curvature of the lane driven
  std::vector<double> stops_m;           // route distance of each stop line it meets
  double length_m() const { return kStepM * (points.size() - 1); }
};

/// Lays a route onto the world, or says which field of the route does not fit it.
Result<RoutePath> LayRoute(const World& world, const RouteOptions& route);

}  // namespace semroad::sim
