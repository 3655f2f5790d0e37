// Pole objects (lamps, sign poles, traffic lights) and the background (buildings, trees, fences,
// parked cars) beside the roads.

#include <algorithm>
#include <array>
#include <cmath>

#include "core/common/check.h"
#include "sim/world/generator_internal.h"
#include "sim/world/objects.h"

namespace semroad::sim::internal {
namespace {

constexpr double kClearanceM = 4.5;       // free height above the road for vehicles
constexpr double kCorridorMarginM = 0.2;  // beyond the road's border
constexpr double kGroundDropM = 0.05;     // terrain lies this far below the road edge
constexpr double kLampOffsetM = 0.8;      // from the road's border
constexpr double kSignOffsetM = 0.9;
constexpr double kJunctionMarginM = 9.0;  // poles keep clear of junction boxes

Site SiteAt(const Road& road, double s, int side, double offset_from_border_m) {
  const double ws = road.WrapS(s);
  const PlanPose pose = road.surface.plan.Evaluate(ws);
  const double hw = road.HalfWidth();
  const Eigen::Vector2d xy = pose.position_m + side * (hw + offset_from_border_m) * pose.Left();
  const double z = road.surface.Point(ws, side * hw).z() - kGroundDropM;
  return {Eigen::Vector3d(xy.x(), xy.y(), z), pose.Tangent(), -side * pose.Left(),
          pose.heading_rad};
}

bool TryPlace(Entity entity, PlacementIndex* index, int* next_id, World* world) {
  if (!index->IsFree(entity.footprints)) return false;
  index->Add(entity.footprints);
  entity.instance_id = (*next_id)++;
  world->entities.push_back(std::move(entity));
  return true;
}

// Positions every `spacing` (random within [min, max]) inside the road's junction-free stretches.
std::vector<double> Positions(const World& world,
                              const Road& road,
                              double min_spacing,
                              double max_spacing,
                              double phase,
                              Random& random) {
  std::vector<double> out;
  for (const auto& [begin, end] : FreeIntervals(world, road.id, kJunctionMarginM)) {
    for (double s = begin + phase; s < end; s += random.Uniform(min_spacing, max_spacing))
      out.push_back(s);
  }
  return out;
}

}  // namespace

void AddRoadCorridors(const World& world, PlacementIndex* index) {
  constexpr double kStepM = 4.0;
  for (const Road& road : world.roads) {
    const int n = static_cast<int>(std::ceil(road.length_m() / kStepM));
    for (int i = 0; i < n; ++i) {
      const double s = (i + 0.5) * road.length_m() / n;
      const PlanPose pose = road.surface.plan.Evaluate(s);
      const double z = road.surface.Elevation(s);
      const double hw = road.HalfWidth() + kCorridorMarginM;
      const double z_spread = std::abs(road.surface.crossfall.Value(s)) * hw + 0.2;
      index->Add(Prism(pose.position_m, 0.5 * road.length_m() / n + 0.1, hw, pose.heading_rad,
                       z - z_spread - 1.0, z + z_spread + kClearanceM));
    }
  }
}

void BuildPoles(World* world, Random& random, PlacementIndex* index, int* next_id) {
  const WorldOptions& o = world->options;
  // Traffic lights first: one per approach, at the stop line on the driver's right.
  for (const World::StopPoint& stop : world->stops) {
    const Road& road = world->road(stop.road_id);
    const int side = stop.forward ? -1 : 1;
    const Site site = SiteAt(road, stop.s_m, side, kLampOffsetM);
    const Eigen::Vector2d travel = stop.forward ? site.along : Eigen::Vector2d(-site.along);
    const int lanes = stop.forward ? road.lanes_forward : road.lanes_backward;
    Entity light = MakeTrafficLight(site, travel,
                                    kLampOffsetM + kShoulderM + (lanes - 0.5) * road.lane_width_m);
    light.road_id = road.id;
    TryPlace(std::move(light), index, next_id, world);
  }
  const std::array<std::string, 4> shapes = {"circle", "triangle", "rectangle", "octagon"};
  int shape_counter = random.UniformInt(0, 3);
  for (const Road& road : world->roads) {
    for (int side : {-1, 1}) {
      const bool lit = o.lamp_arrangement == LampArrangement::kBothSides || side == -1 ||
                       o.lamp_arrangement == LampArrangement::kStaggered;
      if (lit) {
        const double phase = (o.lamp_arrangement == LampArrangement::kStaggered && side == 1)
                                 ? 0.5 * (o.lamp_spacing_min_m + o.lamp_spacing_max_m)
                                 : random.Uniform(0.0, 5.0);
        const double spacing_scale = o.lamp_arrangement == LampArrangement::kStaggered ? 2.0 : 1.0;
        for (double s : Positions(*world, road, spacing_scale * o.lamp_spacing_min_m,
                                  spacing_scale * o.lamp_spacing_max_m, phase, random)) {
          Entity lamp = MakeStreetLamp(SiteAt(road, s, side, kLampOffsetM),
                                       random.Uniform(o.lamp_height_min_m, o.lamp_height_max_m),
                                       random.Uniform(1.5, 2.5));
          lamp.road_id = road.id;
          TryPlace(std::move(lamp), index, next_id, world);
        }
      }
      for (double s : Positions(*world, road, 0.8 * o.sign_spacing_m, 1.2 * o.sign_spacing_m,
                                random.Uniform(10.0, 0.5 * o.sign_spacing_m), random)) {
        const Site site = SiteAt(road, s, side, kSignOffsetM);
        // Right side (l < 0) faces traffic travelling +s, the left side traffic travelling -s.
        const Eigen::Vector2d travel = side < 0 ? site.along : Eigen::Vector2d(-site.along);
        const std::string& shape = shapes[shape_counter % shapes.size()];
        const double size = shape == "triangle" ? 0.9 : 0.8;
        Entity sign = MakeSignPole(site, travel, shape, size, random.Uniform(2.1, 2.6));
        sign.road_id = road.id;
        if (TryPlace(std::move(sign), index, next_id, world)) ++shape_counter;
      }
    }
  }
}

void BuildBackground(World* world, Random& random, PlacementIndex* index, int* next_id) {
  const double density = world->options.background_density;
  if (density <= 0.0) return;
  // Chances per 6 m of road side, scaled by the density.
  constexpr double kStepM = 6.0;
  constexpr double kBuilding = 0.12, kTree = 0.35, kFence = 0.08, kCar = 0.15;
  for (const Road& road : world->roads) {
    for (int side : {-1, 1}) {
      for (double s = random.Uniform(0, kStepM); s < road.length_m(); s += kStepM) {
        const double u = random.Uniform() / density;
        Entity e;
        if (u < kBuilding) {
          const double width = random.Uniform(10, 28), depth = random.Uniform(8, 18);
          const double height = random.Uniform(6, 30), setback = random.Uniform(6, 14);
          e = MakeBuilding(SiteAt(road, s, side, setback + 0.5 * depth), width, depth, height);
        } else if (u < kBuilding + kTree) {
          const double crown = random.Uniform(1.5, 2.8), trunk = random.Uniform(2.0, 3.5);
          const Site site = SiteAt(road, s, side, crown + random.Uniform(0.8, 3.0));
          e = MakeTree(site, crown, trunk, random.Bernoulli(0.3));
        } else if (u < kBuilding + kTree + kFence) {
          const double length = random.Uniform(8, 20);
          e = MakeFence(SiteAt(road, s + 0.5 * length, side, 1.8), length);
        } else if (u < kBuilding + kTree + kFence + kCar) {
          e = MakeParkedCar(SiteAt(road, s, side, 1.3));
        } else {
          continue;
        }
        e.road_id = road.id;
        TryPlace(std::move(e), index, next_id, world);
      }
    }
  }
}

}  // namespace semroad::sim::internal
