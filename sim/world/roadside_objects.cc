// Pole objects (lamps, sign poles, traffic lights) and the background (buildings, trees, fences,
// parked cars) beside the roads.

#include <algorithm>
#include <array>
#include <cmath>

#include "core/common/check.h"
#include "sim/world/generator_internal.h"
#include "sim/world/keypoints.h"

namespace semroad::sim::internal {
namespace {

constexpr double kClearanceM = 4.5;        // free height above the road for vehicles
constexpr double kCorridorMarginM = 0.2;   // beyond the road's border
constexpr double kGroundDropM = 0.05;      // terrain lies this far below the road edge
constexpr double kLampOffsetM = 0.8;       // from the road's border
constexpr double kSignOffsetM = 0.9;
constexpr double kJunctionMarginM = 9.0;   // poles keep clear of junction boxes

// A place beside a road: where an object stands and the road's directions there.
struct Site {
  Eigen::Vector3d base;      // on the terrain
  Eigen::Vector2d along;     // road tangent (+s)
  Eigen::Vector2d to_road;   // horizontal unit vector towards the road
  double heading_rad;        // of +s
};

Site SiteAt(const Road& road, double s, int side, double offset_from_border_m) {
  const double ws = road.WrapS(s);
  const PlanPose pose = road.surface.plan.Evaluate(ws);
  const double hw = road.HalfWidth();
  const Eigen::Vector2d xy = pose.position_m + side * (hw + offset_from_border_m) * pose.Left();
  const double z = road.surface.Point(ws, side * hw).z() - kGroundDropM;
  return {Eigen::Vector3d(xy.x(), xy.y(), z), pose.Tangent(), -side * pose.Left(), pose.heading_rad};
}

Footprint Prism(const Eigen::Vector2d& center, double half_x, double half_y, double yaw,
                double z_min, double z_max) {
  return Footprint{center, Eigen::Vector2d(half_x, half_y), yaw, z_min, z_max};
}

double Yaw(const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); }

Eigen::Vector3d Lift(const Eigen::Vector2d& xy, double z) { return Eigen::Vector3d(xy.x(), xy.y(), z); }

Entity PlaceLamp(const Site& site, double height, double arm_m) {
  Entity e;
  e.semantic_class = SemanticClass::kStreetLamp;
  const Eigen::Vector3d top = site.base + Eigen::Vector3d(0, 0, height);
  const Eigen::Vector3d arm_end = top + Lift(site.to_road * arm_m, 0.3);
  const Eigen::Vector3d head = arm_end - Eigen::Vector3d(0, 0, 0.12);
  e.mesh = MakeCylinder(site.base, 0.11, height + 0.05, 10);
  e.mesh.Append(MakeTube(top, arm_end, 0.05, 6));
  e.mesh.Append(MakeBox(head, Eigen::Vector3d(0.4, 0.18, 0.08), Yaw(site.to_road)));
  e.keypoints = {{0, site.base}, {1, top}, {2, head - Eigen::Vector3d(0, 0, 0.08)}};
  // The standing pole, and the arm with its head above the road's clearance.
  const Eigen::Vector2d mid = top.head<2>() + 0.5 * arm_m * site.to_road;
  e.footprints = {Prism(site.base.head<2>(), 0.2, 0.2, site.heading_rad, site.base.z(), top.z() + 0.1),
                  Prism(mid, 0.5 * arm_m + 0.45, 0.25, Yaw(site.to_road), top.z() - 0.3, top.z() + 0.45)};
  return e;
}

Entity PlaceSign(const Site& site, const Eigen::Vector2d& travel, const std::string& shape,
                 double size, double bottom_m) {
  Entity e;
  e.semantic_class = SemanticClass::kSignPole;
  e.subtype = shape;
  const Eigen::Vector3d d = Lift(travel, 0.0);  // direction the facing traffic travels
  const Eigen::Vector3d right(travel.y(), -travel.x(), 0.0);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const std::vector<Eigen::Vector2d> outline = PanelOutline(shape, size);
  const std::vector<Eigen::Vector2d> panel = PanelPolygon(shape, size);
  double min_y = 0, max_y = 0;
  for (const auto& p : panel) {
    min_y = std::min(min_y, p.y());
    max_y = std::max(max_y, p.y());
  }
  const Eigen::Vector3d center = site.base + up * (bottom_m - min_y);
  const auto panel_point = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector3d(center + p.x() * right + p.y() * up);
  };
  // The outline runs clockwise seen from the front; the mesh wants the front face
  // counter-clockwise.
  std::vector<Eigen::Vector3d> polygon;
  for (auto it = panel.rbegin(); it != panel.rend(); ++it) polygon.push_back(panel_point(*it));
  constexpr double kThicknessM = 0.03;
  e.mesh = MakeSlab(polygon, kThicknessM);
  const Eigen::Vector3d pole_base = site.base + d * (kThicknessM + 0.05);
  const double pole_height = center.z() + max_y - site.base.z();
  e.mesh.Append(MakeCylinder(pole_base, 0.04, pole_height, 8));
  e.keypoints = {{0, pole_base}, {1, pole_base + up * pole_height}, {2, center}};
  for (size_t i = 0; i < outline.size(); ++i) {
    e.keypoints.push_back({static_cast<int>(3 + i), panel_point(outline[i])});
  }
  e.footprints = {Prism(site.base.head<2>() + 0.05 * travel, 0.2, 0.65 * size + 0.1, Yaw(travel),
                        site.base.z(), center.z() + max_y + 0.1)};
  return e;
}

Entity PlaceTrafficLight(const Site& site, const Eigen::Vector2d& travel, double arm_m) {
  Entity e;
  e.semantic_class = SemanticClass::kTrafficLight;
  constexpr double kHeightM = 6.4;  // the head hangs below the arm, above the clearance
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d d = Lift(travel, 0.0);
  const Eigen::Vector3d right(travel.y(), -travel.x(), 0.0);
  const Eigen::Vector3d top = site.base + up * kHeightM;
  const Eigen::Vector3d arm_end = top + Lift(site.to_road * arm_m, 0.0);
  const Eigen::Vector3d head = arm_end - up * 0.65;
  const Eigen::Vector3d half(0.18, 0.15, 0.5);  // across, along travel, up
  e.mesh = MakeCylinder(site.base, 0.13, kHeightM + 0.1, 10);
  e.mesh.Append(MakeTube(top, arm_end, 0.07, 6));
  e.mesh.Append(MakeBox(head, half, Yaw(travel) + M_PI / 2));
  e.mesh.Append(MakeTube(arm_end, head + up * half.z(), 0.03, 6));
  const Eigen::Vector3d face = head - d * half.y();
  e.keypoints = {{0, site.base},
                 {1, top},
                 {2, head},
                 {3, face - right * half.x() + up * half.z()},
                 {4, face + right * half.x() + up * half.z()},
                 {5, face + right * half.x() - up * half.z()},
                 {6, face - right * half.x() - up * half.z()}};
  const Eigen::Vector2d mid = top.head<2>() + 0.5 * arm_m * site.to_road;
  e.footprints = {Prism(site.base.head<2>(), 0.25, 0.25, site.heading_rad, site.base.z(), top.z() + 0.2),
                  Prism(mid, 0.5 * arm_m + 0.4, 0.4, Yaw(site.to_road), head.z() - half.z() - 0.05,
                        top.z() + 0.2)};
  return e;
}

bool TryPlace(Entity entity, PlacementIndex* index, int* next_id, World* world) {
  if (!index->IsFree(entity.footprints)) return false;
  index->Add(entity.footprints);
  entity.instance_id = (*next_id)++;
  world->entities.push_back(std::move(entity));
  return true;
}

// Positions every `spacing` (random within [min, max]) inside the road's junction-free stretches.
std::vector<double> Positions(const World& world, const Road& road, double min_spacing,
                              double max_spacing, double phase, Random& random) {
  std::vector<double> out;
  for (const auto& [begin, end] : FreeIntervals(world, road.id, kJunctionMarginM)) {
    for (double s = begin + phase; s < end; s += random.Uniform(min_spacing, max_spacing)) out.push_back(s);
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
    Entity light = PlaceTrafficLight(site, travel, kLampOffsetM + kShoulderM + (lanes - 0.5) * road.lane_width_m);
    light.road_id = road.id;
    TryPlace(std::move(light), index, next_id, world);
  }
  const std::array<std::string, 4> shapes = {"circle", "triangle", "rectangle", "octagon"};
  int shape_counter = random.UniformInt(0, 3);
  for (const Road& road : world->roads) {
    for (int side : {-1, 1}) {
      const bool lit = o.lamp_arrangement == LampArrangement::kBothSides ||
                       side == -1 || o.lamp_arrangement == LampArrangement::kStaggered;
      if (lit) {
        const double phase = (o.lamp_arrangement == LampArrangement::kStaggered && side == 1)
                                 ? 0.5 * (o.lamp_spacing_min_m + o.lamp_spacing_max_m)
                                 : random.Uniform(0.0, 5.0);
        const double spacing_scale = o.lamp_arrangement == LampArrangement::kStaggered ? 2.0 : 1.0;
        for (double s : Positions(*world, road, spacing_scale * o.lamp_spacing_min_m,
                                  spacing_scale * o.lamp_spacing_max_m, phase, random)) {
          Entity lamp = PlaceLamp(SiteAt(road, s, side, kLampOffsetM),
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
        Entity sign = PlaceSign(site, travel, shape, size, random.Uniform(2.1, 2.6));
        sign.road_id = road.id;
        if (TryPlace(std::move(sign), index, next_id, world)) ++shape_counter;
      }
    }
  }
}

void BuildBackground(World* world, Random& random, PlacementIndex* index, int* next_id) {
  const double density = world->options.background_density;
  if (density <= 0.0) return;
  const auto place = [&](Entity e, const Footprint& f) {
    e.footprints = {f};
    TryPlace(std::move(e), index, next_id, world);
  };
  for (const Road& road : world->roads) {
    for (int side : {-1, 1}) {
      constexpr double kStepM = 6.0;
      for (double s = random.Uniform(0, kStepM); s < road.length_m(); s += kStepM) {
        const double u = random.Uniform();
        if (u < 0.12 * density) {
          // A building facing the road.
          const double width = random.Uniform(10, 28), depth = random.Uniform(8, 18);
          const double height = random.Uniform(6, 30), setback = random.Uniform(6, 14);
          const Site site = SiteAt(road, s, side, setback + 0.5 * depth);
          const double base = site.base.z() - 1.0;  // a sunken foundation for sloped ground
          Entity e;
          e.semantic_class = SemanticClass::kBuilding;
          e.subtype = height > 15 ? "office" : "residential";
          e.road_id = road.id;
          e.mesh = MakeBox(Lift(site.base.head<2>(), base + 0.5 * (height + 1.0)),
                           Eigen::Vector3d(0.5 * width, 0.5 * depth, 0.5 * (height + 1.0)), site.heading_rad);
          place(std::move(e), Prism(site.base.head<2>(), 0.5 * width + 0.01, 0.5 * depth + 0.01,
                                    site.heading_rad, base - 0.01, base + height + 1.01));
        } else if (u < 0.12 * density + 0.35 * density) {
          const double crown = random.Uniform(1.5, 2.8);
          const double trunk = random.Uniform(2.0, 3.5);
          const Site site = SiteAt(road, s, side, crown + random.Uniform(0.8, 3.0));
          Entity e;
          e.semantic_class = SemanticClass::kTree;
          e.subtype = random.Bernoulli(0.7) ? "deciduous" : "conifer";
          e.road_id = road.id;
          e.mesh = MakeCylinder(site.base, 0.18, trunk + 0.5, 8);
          const double crown_height = e.subtype == "conifer" ? 2.2 * crown : 1.2 * crown;
          e.mesh.Append(MakeEllipsoid(site.base + Eigen::Vector3d(0, 0, trunk + crown_height),
                                      Eigen::Vector3d(crown, crown, crown_height)));
          place(std::move(e), Prism(site.base.head<2>(), crown + 0.01, crown + 0.01, 0.0,
                                    site.base.z() - 0.01, site.base.z() + trunk + 2 * crown_height + 0.01));
        } else if (u < 0.47 * density + 0.08 * density) {
          const double length = random.Uniform(8, 20);
          const Site site = SiteAt(road, s + 0.5 * length, side, 1.8);
          Entity e;
          e.semantic_class = SemanticClass::kFence;
          e.road_id = road.id;
          e.mesh = MakeBox(site.base + Eigen::Vector3d(0, 0, 0.6), Eigen::Vector3d(0.5 * length, 0.03, 0.6),
                           site.heading_rad);
          place(std::move(e), Prism(site.base.head<2>(), 0.5 * length + 0.01, 0.04, site.heading_rad,
                                    site.base.z() - 0.01, site.base.z() + 1.21));
        } else if (u < 0.55 * density + 0.15 * density) {
          const Site site = SiteAt(road, s, side, 1.3);
          Entity e;
          e.semantic_class = SemanticClass::kParkedCar;
          e.road_id = road.id;
          e.mesh = MakeBox(site.base + Eigen::Vector3d(0, 0, 0.65), Eigen::Vector3d(2.2, 0.9, 0.4), site.heading_rad);
          e.mesh.Append(MakeBox(site.base + Eigen::Vector3d(0, 0, 1.3), Eigen::Vector3d(1.2, 0.8, 0.25),
                                site.heading_rad));
          for (double fx : {-1.4, 1.4}) {
            for (double fy : {-0.8, 0.8}) {
              const Eigen::Vector2d xy = site.base.head<2>() + fx * site.along + fy * Eigen::Vector2d(-site.along.y(), site.along.x());
              e.mesh.Append(MakeBox(Lift(xy, site.base.z() + 0.33), Eigen::Vector3d(0.33, 0.1, 0.33), site.heading_rad));
            }
          }
          place(std::move(e), Prism(site.base.head<2>(), 2.21, 0.91, site.heading_rad, site.base.z() - 0.01,
                                    site.base.z() + 1.56));
        }
      }
    }
  }
}

}  // namespace semroad::sim::internal
