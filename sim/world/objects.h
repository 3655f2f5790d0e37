#pragma once

// Builders of the objects that stand beside roads: pole objects with their indexed keypoints
// (sim/world/keypoints.h) and background objects, each with the prisms that contain it.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sim/world/world.h"

namespace semroad::sim {

/// Where an object stands: a point on the terrain and the road's directions there.
struct Site {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  Eigen::Vector2d along = Eigen::Vector2d::UnitX();    // road tangent (+s)
  Eigen::Vector2d to_road = Eigen::Vector2d::UnitY();  // horizontal, towards the road
  double heading_rad = 0.0;                            // of `along`
};

/// A footprint prism: a rectangle of half extents (half_x along yaw, half_y across) and a z range.
Footprint Prism(const Eigen::Vector2d& center,
                double half_x,
                double half_y,
                double yaw,
                double z_min,
                double z_max);

/// A lamp post of `height_m` with an arm reaching `arm_m` over the road and a lamp head.
Entity MakeStreetLamp(const Site& site, double height_m, double arm_m);
/// A sign pole with a panel of `shape` (circle, triangle, rectangle, octagon) facing traffic
/// that travels along `travel`, its bottom edge `bottom_m` above the ground.
Entity MakeSignPole(const Site& site,
                    const Eigen::Vector2d& travel,
                    const std::string& shape,
                    double size_m,
                    double bottom_m);
/// A traffic light whose arm reaches `arm_m` over the lanes of traffic travelling `travel`.
Entity MakeTrafficLight(const Site& site, const Eigen::Vector2d& travel, double arm_m);
/// A box building centred on the site, walls textured with a facade.
Entity MakeBuilding(const Site& site, double width_m, double depth_m, double height_m);
Entity MakeTree(const Site& site, double crown_radius_m, double trunk_m, bool conifer);
Entity MakeFence(const Site& site, double length_m);
Entity MakeParkedCar(const Site& site);

/// One object of each kind in a row along +x from the origin, for people to look at
/// (scenes/catalog.glb).
std::vector<Entity> ObjectCatalog();

}  // namespace semroad::sim
