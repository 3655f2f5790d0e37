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

  // The parts of the route: a stretch of one lane of one road each, u the distance along the
  // road's reference line from the part's start.
  struct Part {
    const Road* road;
    bool forward;
    int lane;
    double s0;
    double u_end;
    double direction() const { return forward ? 1.0 : -1.0; }
    double S(double u) const { return road->WrapS(s0 + direction() * u); }
  };
  constexpr double kJunctionMarginM = 2.0;  // turns start and end this far outside the box
  // The first junction of `part`'s road with `other` at least `min_u` ahead: u and the junction.
  const auto next_junction =
      [&](const Part& part, const Road& other,
          double min_u) -> std::optional<std::pair<double, const Junction*>> {
    std::optional<std::pair<double, const Junction*>> best;
    for (const Junction& j : world.junctions) {
      const bool a = j.road_a == part.road->id && j.road_b == other.id;
      const bool b = j.road_b == part.road->id && j.road_a == other.id;
      if (!a && !b) continue;
      double u = part.direction() * ((a ? j.s_a_m : j.s_b_m) - part.s0);
      if (part.road->closed) {
        const double length = part.road->length_m();
        u = std::fmod(std::fmod(u, length) + length, length);
        while (u < min_u) u += length;
      }
      if (u >= min_u && (!best || u < best->first)) best = std::make_pair(u, &j);
    }
    return best;
  };
  const auto half_length_on = [](const Junction& j, int road_id) {
    return j.road_a == road_id ? j.half_length_a_m : j.half_length_b_m;
  };
  std::vector<Part> parts = {{road, route.forward, route.lane, route.start_s_m, length_m}};
  for (size_t i = 0; i < route.turns.size(); ++i) {
    const Turn& turn = route.turns[i];
    const std::string field = "turns[" + std::to_string(i) + "]";
    const Road* next = world.FindRoad(turn.road);
    if (!next) return Error{where + field + ".road: no road named '" + turn.road + "'"};
    const int next_lanes = turn.forward ? next->lanes_forward : next->lanes_backward;
    if (turn.lane < 0 || turn.lane >= next_lanes) {
      return Error{where + field + ".lane: lane " + std::to_string(turn.lane) +
                   " does not exist on road '" + next->name + "'"};
    }
    Part& last = parts.back();
    const auto junction = next_junction(last, *next, last.u_end);
    if (!junction) {
      return Error{where + field + ": road '" + last.road->name +
                   "' meets no junction with road '" + next->name + "' ahead"};
    }
    const Junction& j = *junction->second;
    last.u_end = junction->first - half_length_on(j, last.road->id) - kJunctionMarginM;
    if (last.u_end < 5.0) {
      return Error{where + field + ": the junction with road '" + next->name +
                   "' is too close to where the previous part starts; start further back"};
    }
    const double s_j = j.road_a == next->id ? j.s_a_m : j.s_b_m;
    Part part{next, turn.forward, turn.lane,
              next->WrapS(s_j + (turn.forward ? 1.0 : -1.0) *
                                    (half_length_on(j, next->id) + kJunctionMarginM)),
              turn.length_m};
    if (!next->closed) {
      const double end = part.s0 + part.direction() * part.u_end;
      if (end < 0.0 || end > next->length_m()) {
        return Error{where + field + ".length_m: runs off the end of road '" + next->name + "'"};
      }
    }
    parts.push_back(part);
  }

  // The lane's centre, densely: each part along its road, joined by cubic Hermite turns.
  const auto lateral = [&](const Part& part, double u, bool first) {
    double l = part.road->LaneCenter(part.forward, part.lane);
    if (!first) return l;
    for (const LaneChange& c : route.lane_changes) {
      const double f = SmootherStep((u - c.at_m) / c.length_m);
      if (f > 0.0) l = (1.0 - f) * l + f * part.road->LaneCenter(part.forward, c.to_lane);
    }
    return l;
  };
  constexpr double kFineStepM = 0.1;
  std::vector<Eigen::Vector3d> dense, dense_normals;
  std::vector<std::pair<size_t, const Part*>> part_starts;  // first dense index of each part
  for (size_t i = 0; i < parts.size(); ++i) {
    const Part& part = parts[i];
    if (i > 0) {
      // The turn: from the previous part's last point and direction to this part's first.
      const Eigen::Vector3d p0 = dense.back(),
                            t0 = (dense.back() - dense[dense.size() - 2]).normalized();
      const Eigen::Vector3d p1 = part.road->surface.Point(part.S(0.0), lateral(part, 0.0, false));
      const Eigen::Vector3d t1 =
          part.direction() *
          part.road->surface.TangentS(part.S(0.0), lateral(part, 0.0, false)).normalized();
      const Eigen::Vector3d n0 = dense_normals.back();
      const Eigen::Vector3d n1 = part.road->surface.Normal(part.S(0.0), lateral(part, 0.0, false));
      // A quintic Hermite with zero second derivatives at both ends: the lanes are straight at
      // junctions, so the path's curvature stays continuous into and out of the turn.
      const double m = (p1 - p0).norm();
      const int steps = std::max(2, static_cast<int>(std::ceil(1.5 * m / kFineStepM)));
      for (int k = 1; k < steps; ++k) {
        const double x = static_cast<double>(k) / steps, x3 = x * x * x, x4 = x3 * x, x5 = x4 * x;
        dense.push_back((1 - 10 * x3 + 15 * x4 - 6 * x5) * p0 +
                        (x - 6 * x3 + 8 * x4 - 3 * x5) * m * t0 +
                        (10 * x3 - 15 * x4 + 6 * x5) * p1 + (-4 * x3 + 7 * x4 - 3 * x5) * m * t1);
        dense_normals.push_back(((1 - x) * n0 + x * n1).normalized());
      }
    }
    part_starts.push_back({dense.size(), &part});
    const int n = std::max(1, static_cast<int>(std::ceil(part.u_end / kFineStepM)));
    for (int k = 0; k <= n; ++k) {
      const double u = part.u_end * k / n;
      const double l = lateral(part, u, i == 0);
      dense.push_back(part.road->surface.Point(part.S(u), l));
      dense_normals.push_back(part.road->surface.Normal(part.S(u), l));
    }
  }
  std::vector<double> travelled(dense.size(), 0.0);
  for (size_t i = 1; i < dense.size(); ++i)
    travelled[i] = travelled[i - 1] + (dense[i] - dense[i - 1]).norm();

  RoutePath path;
  path.name = route.name;
  const int n = static_cast<int>(std::floor(travelled.back() / RoutePath::kStepM));
  size_t i = 1;
  for (int k = 0; k <= n; ++k) {
    const double at = k * RoutePath::kStepM;
    while (i + 1 < travelled.size() && travelled[i] < at) ++i;
    const double f = std::clamp(
        (at - travelled[i - 1]) / std::max(travelled[i] - travelled[i - 1], 1e-12), 0.0, 1.0);
    path.points.push_back((1 - f) * dense[i - 1] + f * dense[i]);
    path.normals.push_back(((1 - f) * dense_normals[i - 1] + f * dense_normals[i]).normalized());
  }
  // Plan curvature of the path from its heading change per metre.
  path.curvature_per_m.assign(path.points.size(), 0.0);
  for (size_t k = 1; k + 1 < path.points.size(); ++k) {
    const Eigen::Vector2d a = (path.points[k] - path.points[k - 1]).head<2>();
    const Eigen::Vector2d b = (path.points[k + 1] - path.points[k]).head<2>();
    path.curvature_per_m[k] =
        std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b)) / RoutePath::kStepM;
  }
  // Stop lines of each part's road and direction, every time the part passes them.
  constexpr double kStopBeforeLineM = 3.0;  // the body origin stops this far before the line
  for (const auto& [start, part] : part_starts) {
    for (const World::StopPoint& stop : world.stops) {
      if (stop.road_id != part->road->id || stop.forward != part->forward) continue;
      double first = part->direction() * (stop.s_m - part->s0);
      const double period = part->road->closed ? part->road->length_m() : 1e300;
      if (part->road->closed) first = std::fmod(std::fmod(first, period) + period, period);
      for (double u = first; u <= part->u_end; u += period) {
        if (u < 0.0) continue;
        const int steps = std::max(1, static_cast<int>(std::ceil(part->u_end / kFineStepM)));
        const size_t index =
            std::min(start + static_cast<size_t>(std::lround(u / part->u_end * steps)),
                     travelled.size() - 1);
        const double at = travelled[index] - kStopBeforeLineM;
        if (at > 5.0 && at < path.length_m() - 5.0) path.stops_m.push_back(at);
      }
    }
  }
  std::sort(path.stops_m.begin(), path.stops_m.end());
  return path;
}

}  // namespace semroad::sim
