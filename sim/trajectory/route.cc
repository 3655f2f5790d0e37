#include "sim/trajectory/route.h"

#include <algorithm>
#include <cmath>

namespace semroad::sim {
namespace {

double SmootherStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (x * (6 * x - 15) + 10);
}

}  // namespace

Result<RoutePath> LayRoute(const World& world, const RouteOptions& route) {
  const Road* road = world.FindRoad(route.road);
  const std::string where = "route '" + route.name + "': ";
  if (!road) return Error{where + "road: no road named '" + route.road + "'"};
  const int lanes = route.forward ? road->lanes_forward : road->lanes_backward;
  const auto check_lane = [&](int lane, const std::string& field) -> std::optional<Error> {
    if (lane < 0 || lane >= lanes) {
      return Error{where + field + ": lane " + std::to_string(lane) + " does not exist; road '" +
                   road->name + "' has " + std::to_string(lanes) + " lanes in that direction"};
    }
    return std::nullopt;
  };
  if (auto e = check_lane(route.lane, "lane")) return *e;
  if (route.laps > 0.0 && !road->closed) {
    return Error{where + "laps: road '" + road->name + "' is not a loop; give length_m"};
  }
  const double length_m = route.laps > 0.0 ? route.laps * road->length_m() : route.length_m;
  if (!(length_m > 10.0)) return Error{where + "length_m: must be more than 10 m"};
  if (route.start_s_m < 0 || route.start_s_m > road->length_m()) {
    return Error{where + "start_s_m: must be in [0, " + std::to_string(road->length_m()) + "]"};
  }
  if (!road->closed) {
    const double end = route.start_s_m + (route.forward ? 1 : -1) * length_m;
    if (end < 0.0 || end > road->length_m()) {
      return Error{where + "length_m: runs off the end of road '" + road->name + "' (length " +
                   std::to_string(road->length_m()) + " m)"};
    }
  }
  double previous_at = -1e9;
  for (size_t i = 0; i < route.lane_changes.size(); ++i) {
    const LaneChange& c = route.lane_changes[i];
    const std::string field = "lane_changes[" + std::to_string(i) + "]";
    if (auto e = check_lane(c.to_lane, field + ".to_lane")) return *e;
    if (c.at_m < previous_at || c.at_m + c.length_m > length_m || c.length_m < 10.0) {
      return Error{
          where + field +
          ": must start after the previous change, last at least 10 m and end within the route"};
    }
    previous_at = c.at_m + c.length_m;
  }

  const double direction = route.forward ? 1.0 : -1.0;
  const auto lane_center = [&](int lane) { return road->LaneCenter(route.forward, lane); };
  // Lateral offset as a function of the distance u along the road's reference line.
  const auto lateral = [&](double u) {
    double l = lane_center(route.lane);
    for (const LaneChange& c : route.lane_changes) {
      const double f = SmootherStep((u - c.at_m) / c.length_m);
      if (f > 0.0) l = (1.0 - f) * l + f * lane_center(c.to_lane);
    }
    return l;
  };
  const auto road_s = [&](double u) { return road->WrapS(route.start_s_m + direction * u); };
  // The lane driven is longer or shorter than the reference line in curves (by 1 - kappa l):
  // tabulate the distance travelled over u, then sample every kStepM of travelled distance.
  constexpr double kFineStepM = 0.1;
  const int fine = static_cast<int>(std::ceil(length_m / kFineStepM));
  std::vector<double> u_table(fine + 1), travelled(fine + 1, 0.0);
  Eigen::Vector3d previous = road->surface.Point(road_s(0.0), lateral(0.0));
  for (int i = 0; i <= fine; ++i) {
    u_table[i] = std::min(length_m, i * kFineStepM);
    const Eigen::Vector3d p = road->surface.Point(road_s(u_table[i]), lateral(u_table[i]));
    if (i > 0) travelled[i] = travelled[i - 1] + (p - previous).norm();
    previous = p;
  }
  const auto u_at = [&](double distance) {
    const auto it = std::lower_bound(travelled.begin(), travelled.end(), distance);
    const size_t i = std::clamp<size_t>(it - travelled.begin(), 1, travelled.size() - 1);
    const double f =
        (distance - travelled[i - 1]) / std::max(travelled[i] - travelled[i - 1], 1e-12);
    return u_table[i - 1] + std::clamp(f, 0.0, 1.0) * (u_table[i] - u_table[i - 1]);
  };
  const auto travelled_at = [&](double u) {
    const size_t i =
        std::clamp<size_t>(static_cast<size_t>(u / kFineStepM), 0, travelled.size() - 2);
    const double f = (u - u_table[i]) / std::max(u_table[i + 1] - u_table[i], 1e-12);
    return travelled[i] + f * (travelled[i + 1] - travelled[i]);
  };

  RoutePath path;
  path.name = route.name;
  const int n = static_cast<int>(std::floor(travelled.back() / RoutePath::kStepM));
  for (int i = 0; i <= n; ++i) {
    const double u = u_at(i * RoutePath::kStepM);
    const double s = road_s(u), l = lateral(u);
    path.points.push_back(road->surface.Point(s, l));
    path.normals.push_back(road->surface.Normal(s, l));
    const double kappa = road->surface.plan.Evaluate(s).curvature_per_m;
    path.curvature_per_m.push_back(kappa / (1.0 - kappa * l));
  }
  // Stop lines of the driven direction, every time the route passes them.
  constexpr double kStopBeforeLineM = 3.0;  // the body origin stops this far before the line
  for (const World::StopPoint& stop : world.stops) {
    if (stop.road_id != road->id || stop.forward != route.forward) continue;
    double first = direction * (stop.s_m - route.start_s_m);
    if (road->closed)
      first = std::fmod(std::fmod(first, road->length_m()) + road->length_m(), road->length_m());
    const double period = road->closed ? road->length_m() : 1e300;
    for (double u = first; u < length_m; u += period) {
      const double at = travelled_at(u) - kStopBeforeLineM;
      if (at > 5.0 && at < path.length_m() - 5.0) path.stops_m.push_back(at);
    }
  }
  std::sort(path.stops_m.begin(), path.stops_m.end());
  return path;
}

}  // namespace semroad::sim
