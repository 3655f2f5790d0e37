#include "sim/trajectory/traffic.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace semroad::sim {
namespace {

VehiclePrototype MakeVehicle(const char* name,
                             double length_m,
                             double width_m,
                             double height_m,
                             double glass_from_m,
                             double cabin_length_m) {
  VehiclePrototype p{name, {}, {}, Eigen::Vector3d(0.5 * length_m, 0.5 * width_m, 0.5 * height_m)};
  const double body_top = glass_from_m;
  p.body = MakeBox(Eigen::Vector3d(0, 0, 0.5 * (0.25 + body_top)),
                   Eigen::Vector3d(0.5 * length_m, 0.5 * width_m, 0.5 * (body_top - 0.25)), 0.0);
  // Wheels under the body.
  for (double fx : {-0.32, 0.32}) {
    for (double fy : {-0.42, 0.42}) {
      p.body.Append(MakeBox(Eigen::Vector3d(fx * length_m, fy * width_m, 0.33),
                            Eigen::Vector3d(0.33, 0.1, 0.33), 0.0));
    }
  }
  const double cabin_x = 0.5 * length_m - 0.5 * cabin_length_m - 0.08 * length_m;
  p.glass = MakeBox(
      Eigen::Vector3d(cabin_length_m < length_m * 0.9 ? -0.05 * length_m : cabin_x, 0,
                      0.5 * (body_top + height_m)),
      Eigen::Vector3d(0.5 * cabin_length_m, 0.47 * width_m, 0.5 * (height_m - body_top)), 0.0);
  return p;
}

}  // namespace

const std::vector<VehiclePrototype>& VehiclePrototypes() {
  static const std::vector<VehiclePrototype> kPrototypes = {
      MakeVehicle("car", 4.4, 1.8, 1.45, 0.95, 2.4),
      MakeVehicle("van", 5.2, 2.0, 2.2, 1.1, 4.6),
      MakeVehicle("bus", 11.0, 2.5, 3.1, 1.4, 10.6),
  };
  return kPrototypes;
}

Traffic::Traffic(const World& world,
                 const Trajectory& ego,
                 const TrafficOptions& options,
                 const std::vector<double>& frame_times_s,
                 Random random)
    : world_(world), ego_(ego) {
  SEMROAD_CHECK(options.density >= 0.0 && options.density <= 1.0) << "density in [0, 1]";
  int largest_id = 0;
  for (const Entity& e : world.entities) largest_id = std::max(largest_id, e.instance_id);
  for (const LaneMarking& m : world.lanes) largest_id = std::max(largest_id, m.instance_id);
  SEMROAD_CHECK(largest_id < kFirstTrafficInstanceId)
      << "world instance ids reach the traffic's range (" << kFirstTrafficInstanceId << ")";
  if (options.density <= 0.0) return;
  static const Eigen::Vector3f kPaints[] = {{0.60f, 0.60f, 0.62f}, {0.03f, 0.03f, 0.035f},
                                            {0.50f, 0.05f, 0.03f}, {0.05f, 0.12f, 0.45f},
                                            {0.75f, 0.72f, 0.65f}, {0.10f, 0.28f, 0.12f}};
  const auto paint = [&] { return kPaints[random.UniformInt(0, 5)]; };
  const auto prototype = [&] {
    const double u = random.Uniform();
    return u < 0.8 ? 0 : u < 0.95 ? 1 : 2;
  };
  int next_id = kFirstTrafficInstanceId;
  std::vector<TrafficVehicle> candidates;
  const double mean_gap_m = 25.0 / options.density;
  for (const Road& road : world.roads) {
    for (bool forward : {true, false}) {
      const int lanes = forward ? road.lanes_forward : road.lanes_backward;
      for (int lane = 0; lane < lanes; ++lane) {
        // One speed per lane, so that the vehicles of a lane never run into each other.
        const double speed = random.Uniform(options.min_speed_mps, options.max_speed_mps);
        for (double s = random.Uniform(0.0, mean_gap_m); s < road.length_m();
             s += 12.0 + random.Uniform(0.0, 2.0 * (mean_gap_m - 12.0))) {
          TrafficVehicle v;
          v.instance_id = next_id++;
          v.prototype = prototype();
          v.color = paint();
          v.road_id = road.id;
          v.lateral_m = road.LaneCenter(forward, lane);
          v.forward = forward;
          v.s0_m = s;
          v.speed_mps = speed;
          candidates.push_back(v);
          if (next_id >= 65535) break;
        }
      }
    }
  }
  if (options.leader && options.density >= 0.25) {
    TrafficVehicle v;
    v.instance_id = next_id++;
    v.prototype = 0;
    v.color = paint();
    v.is_leader = true;
    v.gap_phase_rad = random.Uniform(0.0, 2.0 * M_PI);
    candidates.push_back(v);
  }
  // Keep the vehicles that never come close to the ego vehicle (the leader keeps its gap).
  for (const TrafficVehicle& v : candidates) {
    bool clear = true;
    for (double t : frame_times_s) {
      if (v.is_leader) break;
      const SE3 T_world_ego = ego_.Pose(t);
      const Eigen::Vector3d p = Inverse(T_world_ego) * PoseOf(v, t)->translation();
      const double half_length = VehiclePrototypes()[v.prototype].half_extent_m.x();
      if (std::abs(p.x()) < options.clearance_along_m + half_length &&
          std::abs(p.y()) < options.clearance_across_m) {
        clear = false;
        break;
      }
    }
    if (clear) vehicles_.push_back(v);
  }
}

std::optional<SE3> Traffic::PoseOf(const TrafficVehicle& v, double t_s) const {
  if (v.is_leader) {
    // Ahead on the ego's own route: the ego's pose where it will be `gap` further on.
    const double gap = 22.0 + 8.0 * std::sin(2.0 * M_PI * t_s / 45.0 + v.gap_phase_rad);
    const double target = ego_.Distance(t_s) + gap;
    double lo = t_s, hi = ego_.duration_s();
    if (ego_.Distance(hi) <= target) return std::nullopt;  // it has driven on
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (lo + hi);
      (ego_.Distance(mid) < target ? lo : hi) = mid;
    }
    return ego_.Pose(hi);
  }
  const Road& road = world_.road(v.road_id);
  // Around a loop; on open roads, vehicles leaving one end come back at the other.
  const double L = road.length_m();
  const double s_m =
      std::fmod(std::fmod(v.s0_m + (v.forward ? 1.0 : -1.0) * v.speed_mps * t_s, L) + L, L);
  const Eigen::Vector3d p = road.surface.Point(s_m, v.lateral_m);
  const Eigen::Vector3d up = road.surface.Normal(s_m, v.lateral_m);
  Eigen::Vector3d x = road.surface.TangentS(s_m, v.lateral_m).normalized();
  if (!v.forward) x = -x;
  x = (x - x.dot(up) * up).normalized();
  SE3 T = SE3::Identity();
  T.linear() << x, up.cross(x), up;
  T.translation() = p;
  return T;
}

std::vector<DynamicObject> Traffic::At(double t_s) const {
  std::vector<DynamicObject> out;
  out.reserve(vehicles_.size());
  for (const TrafficVehicle& v : vehicles_) {
    if (const std::optional<SE3> T = PoseOf(v, t_s))
      out.push_back({v.prototype, v.instance_id, *T, v.color});
  }
  return out;
}

}  // namespace semroad::sim
