#pragma once

// The standard shapes of road markings and sign panels: the simulator paints them, the image
// detector fits them (as a real detector knows its country's marking standard). Keypoint orders
// are documented in sim/world/keypoints.h.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace semroad {

// Ground-sign dimensions, metres (x along travel).
inline constexpr double kStopLineDepthM = 0.4;
inline constexpr double kCrosswalkDepthM = 4.0;  // the stripes' length along travel
inline constexpr double kStripeWidthM = 0.45;
inline constexpr double kStripeGapM = 0.55;
inline constexpr double kDiamondLengthM = 3.0;
inline constexpr double kDiamondWidthM = 1.0;
/// Arrow lengths: roads designed for 60 km/h and more have the long one.
inline constexpr double kShortArrowLengthM = 4.5;
inline constexpr double kLongArrowLengthM = 6.0;

/// A ground sign's outline in its own frame (x along travel, y to the driver's left, metres) as
/// convex pieces for the mesh and the indexed keypoints.
struct GroundSignShape {
  std::vector<std::vector<Eigen::Vector2d>> pieces;
  std::vector<Eigen::Vector2d> keypoints;
};

GroundSignShape StraightArrowShape(double length_m);
GroundSignShape TurnArrowShape(double length_m, bool left);
GroundSignShape DiamondShape(double length_m, double width_m);

/// A sign panel outline in the panel's plane (x to the right seen from the front, y up, metres,
/// centred), with the keypoint order of sim/world/keypoints.h.
std::vector<Eigen::Vector2d> PanelOutline(const std::string& shape, double size_m);
/// Vertices of the panel's mesh polygon (the circle as a 24-gon).
std::vector<Eigen::Vector2d> PanelPolygon(const std::string& shape, double size_m);

}  // namespace semroad
