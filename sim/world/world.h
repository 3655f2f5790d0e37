#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/semantic_class.h"
#include "core/geometry/geodesy.h"
#include "core/geometry/mesh.h"
#include "sim/world/road_geometry.h"

namespace semroad::sim {

enum class LampArrangement { kOneSide, kBothSides, kStaggered };

/// What the world generator builds. Distances in metres, grades and crossfall as fractions.
struct WorldOptions {
  uint64_t seed = 1;
  GeodeticPosition origin{30.274, 120.155, 10.0};  // Hangzhou

  // The main loop: a jittered rectangle with clothoid-arc-clothoid corners.
  double loop_width_m = 420.0;
  double loop_height_m = 260.0;
  double corner_radius_m = 45.0;
  double corner_clothoid_m = 30.0;  // length of each transition clothoid
  double corner_jitter_m = 15.0;    // random displacement of the rectangle's corners
  // Straight cross streets through the loop (0, 1 or 2); they cross the loop and each other.
  int cross_streets = 1;
  double cross_street_overhang_m = 80.0;  // how far they run beyond the loop

  int lanes_per_direction = 2;        // of the loop
  int cross_lanes_per_direction = 1;  // of the cross streets
  double lane_width_m = 3.5;
  double design_speed_kmh = 50.0;  // >= 60: 6 m dash / 9 m gap, 0.15 m paint; else 2/4, 0.10

  double max_grade = 0.03;  // at most 0.06
  int hills = 2;            // hills or dips on the loop, between junctions
  double vertical_curve_m = 60.0;
  double max_crossfall = 0.02;  // superelevation in the loop's corners

  double lamp_spacing_min_m = 25.0;
  double lamp_spacing_max_m = 40.0;
  double lamp_height_min_m = 8.0;
  double lamp_height_max_m = 12.0;
  LampArrangement lamp_arrangement = LampArrangement::kStaggered;
  double sign_spacing_m = 110.0;  // sign poles per road side

  double background_density = 0.5;  // 0: bare; 1: dense buildings, trees, fences, parked cars

  /// Empty when valid, else which field is wrong and why.
  std::string Check() const;
  /// Dash and gap length, paint width from the design speed.
  double DashLength() const { return design_speed_kmh >= 60.0 ? 6.0 : 2.0; }
  double GapLength() const { return design_speed_kmh >= 60.0 ? 9.0 : 4.0; }
  double PaintWidth() const { return design_speed_kmh >= 60.0 ? 0.15 : 0.10; }
};

/// Lifting of painted markings above the road surface (avoids z-fighting, is within paint
/// thickness).
inline constexpr double kPaintLiftM = 0.005;
/// Shoulder between the edge line and the road's border.
inline constexpr double kShoulderM = 0.5;

/// A road: its surface and its lanes. Forward lanes (travelling +s) lie right of the reference
/// line (l < 0), backward lanes left of it; lane 0 is next to the centre.
struct Road {
  int id = 0;
  std::string name;
  RoadSurface surface;
  bool closed = false;  // a loop: s wraps at length
  int lanes_forward = 1;
  int lanes_backward = 1;
  double lane_width_m = 3.5;

  double length_m() const { return surface.plan.length_m(); }
  double HalfWidth() const {
    return std::max(lanes_forward, lanes_backward) * lane_width_m + kShoulderM;
  }
  /// Lateral offset of the centre of lane `lane` in the given direction.
  double LaneCenter(bool forward, int lane) const {
    return (forward ? -1.0 : 1.0) * (lane + 0.5) * lane_width_m;
  }
  /// Wraps s into [0, length) for closed roads, clamps it for open ones.
  double WrapS(double s_m) const;
};

/// Where two roads cross: the arc length on each and the half length of the junction box along
/// each (markings stop there).
struct Junction {
  int id = 0;
  int road_a = 0, road_b = 0;
  double s_a_m = 0, s_b_m = 0;
  double half_length_a_m = 0, half_length_b_m = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
};

/// An indexed keypoint of an entity (the index meaning per class is documented in
/// sim/world/keypoints.h).
struct Keypoint {
  int index = 0;
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
};

/// A vertical prism that contains an object (a yawed rectangle in x-y and a z range): used to
/// place objects without overlap and to test that none intersect.
struct Footprint {
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d half_extent_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double z_min_m = 0.0, z_max_m = 0.0;

  std::array<Eigen::Vector2d, 4> Corners() const;
  bool Contains(const Eigen::Vector3d& p, double tolerance_m) const;
  /// True when the two prisms overlap (separating axis test in x-y, interval test in z).
  bool Overlaps(const Footprint& other) const;
};

/// A road element or background object, in world (ENU) coordinates.
struct Entity {
  int instance_id = 0;
  SemanticClass semantic_class = SemanticClass::kRoad;
  std::string subtype;  // e.g. the panel shape of a sign pole
  int road_id = -1;     // the road it belongs to, if any
  std::vector<Keypoint> keypoints;
  /// Prisms that together contain the mesh (objects standing beside the road; lamps and traffic
  /// lights have a second one for the part above the road). Empty for painted and surface things.
  std::vector<Footprint> footprints;
  Mesh mesh;
  /// The part drawn with a texture (a sign's face, a building's walls), with texture
  /// coordinates; `texture` names it (sim/assets/textures.h).
  Mesh textured_mesh;
  std::string texture;
};

/// One painted line between two breaks (junctions): solid or dashed, white or yellow. Its left
/// and right contours (Sec. II-B: each painted line is two splines) run along +s of its road.
struct LaneMarking {
  int instance_id = 0;
  SemanticClass semantic_class = SemanticClass::kLaneSolid;
  int road_id = 0;
  bool yellow = false;
  double lateral_m = 0.0;  // centre of the paint
  double width_m = 0.1;
  double s_begin_m = 0.0, s_end_m = 0.0;
  std::vector<Eigen::Vector3d> left_contour;  // dense (kContourStepM), on the surface + lift
  std::vector<Eigen::Vector3d> right_contour;
  /// Dashes as [s_start, s_end] and their corners: 0 start-left, 1 start-right, 2 end-right,
  /// 3 end-left (left = +l side).
  std::vector<std::array<double, 2>> dash_s_m;
  std::vector<std::array<Eigen::Vector3d, 4>> dash_corners;
  Mesh mesh;
};
inline constexpr double kContourStepM = 0.5;

/// The whole generated world: exact ground truth for everything downstream.
struct World {
  WorldOptions options;
  std::vector<Road> roads;
  std::vector<Junction> junctions;
  std::vector<LaneMarking> lanes;
  std::vector<Entity> entities;  // road surfaces, ground signs, poles, background, terrain
  /// Stop lines per road and direction: the arc length of the line's near edge (where a vehicle
  /// stops), for the speed profile of drives.
  struct StopPoint {
    int road_id;
    bool forward;
    double s_m;
  };
  std::vector<StopPoint> stops;

  const Road& road(int id) const { return roads.at(id); }
  const Road* FindRoad(const std::string& name) const;
  /// Total length of road reference lines, metres.
  double TotalRoadLength() const;
};

/// Builds the world for the options (deterministic in options.seed).
World GenerateWorld(const WorldOptions& options);

}  // namespace semroad::sim
