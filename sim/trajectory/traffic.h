#pragma once

// Traffic: vehicles driving the lanes around the ego vehicle, for the renderer and the ray
// caster to draw and to occlude with. Each vehicle keeps its lane at a constant speed; vehicles
// that would ever come close to the ego vehicle are left out, so the camera is never inside one.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/geometry/random.h"
#include "core/geometry/se3.h"
#include "sim/trajectory/trajectory.h"
#include "sim/world/world.h"

namespace semroad::sim {

/// A moving object in one frame: a prototype mesh at a pose, with its own body colour.
struct DynamicObject {
  int prototype = 0;  // index into VehiclePrototypes()
  int instance_id = 0;
  SE3 T_world_object = SE3::Identity();
  Eigen::Vector3f color = Eigen::Vector3f::Ones();
};

/// A vehicle model in its own frame (x forward, y left, z up, origin on the ground at its
/// centre): the painted body and the glass.
struct VehiclePrototype {
  const char* name;
  Mesh body;
  Mesh glass;
  Eigen::Vector3d half_extent_m;  // of its bounding box, about (0, 0, height / 2)
};

/// Car, van and bus, in that order (the prototype index of DynamicObject).
const std::vector<VehiclePrototype>& VehiclePrototypes();

/// Instance ids of traffic start here (above every world id, within 16 bits).
inline constexpr int kFirstTrafficInstanceId = 60000;

struct TrafficOptions {
  double density = 0.3;  // 0: none; 1: a vehicle every 25 m of lane on average
  double min_speed_mps = 6.0, max_speed_mps = 12.0;
  bool leader = true;  // a vehicle ahead in the ego's own lane, following its route
  /// Clearance kept from the ego vehicle, in its frame.
  double clearance_along_m = 9.0, clearance_across_m = 2.6;
};

/// One vehicle: a lane and a speed, or the leader (s_m = gap ahead of the ego on its route).
struct TrafficVehicle {
  int instance_id = 0;
  int prototype = 0;
  Eigen::Vector3f color = Eigen::Vector3f::Ones();
  bool is_leader = false;
  int road_id = 0;
  double lateral_m = 0.0;
  bool forward = true;
  double s0_m = 0.0, speed_mps = 0.0;
  double gap_phase_rad = 0.0;  // the leader's gap oscillates between 14 and 30 m
};

/// The traffic of a drive (deterministic in `random`), checked against the ego's trajectory at
/// the frame times.
class Traffic {
 public:
  Traffic(const World& world,
          const Trajectory& ego,
          const TrafficOptions& options,
          const std::vector<double>& frame_times_s,
          Random random);

  /// Every vehicle's pose at time t of the drive.
  std::vector<DynamicObject> At(double t_s) const;
  const std::vector<TrafficVehicle>& vehicles() const { return vehicles_; }

 private:
  /// Empty when the vehicle is not on the road (the leader, once the ego's route has ended).
  std::optional<SE3> PoseOf(const TrafficVehicle& v, double t_s) const;

  const World& world_;
  const Trajectory& ego_;
  std::vector<TrafficVehicle> vehicles_;
};

}  // namespace semroad::sim
