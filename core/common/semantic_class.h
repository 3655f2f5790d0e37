#pragma once

#include <optional>
#include <string>

namespace semroad {

/// Semantic classes of the road elements the map holds (Sec. II-B) and of the background the
/// simulator places around them. The numeric values are stored in files: append, never reorder.
enum class SemanticClass : int {
  kRoad = 0,
  kLaneSolid = 1,
  kLaneDashed = 2,
  kArrowStraight = 3,
  kArrowLeft = 4,
  kArrowRight = 5,
  kDiamond = 6,
  kStopLine = 7,
  kCrosswalk = 8,
  kStreetLamp = 9,
  kSignPole = 10,
  kTrafficLight = 11,
  kBuilding = 12,
  kTree = 13,
  kFence = 14,
  kParkedCar = 15,
  kTerrain = 16,
};

inline constexpr int kNumSemanticClasses = 17;

/// snake_case name used in files ("lane_dashed", "street_lamp", ...).
const char* SemanticClassName(SemanticClass c);
std::optional<SemanticClass> SemanticClassFromName(const std::string& name);

/// Painted on the road surface (lanes and ground signs).
bool IsGroundClass(SemanticClass c);
/// Pole objects: lamps, sign poles, traffic lights (Sec. II-B).
bool IsPoleClass(SemanticClass c);
/// Standardized, persistent road elements a semantic map keeps (not background, not the road).
bool IsMapClass(SemanticClass c);

/// The keypoint index of a classical point: a GFTT corner inside a pole object, kept in the map
/// descriptor-less beside the object's indexed deep keypoints (Sec. II-C, II-H). Stored in map
/// files; no class has this many keypoints.
inline constexpr int kClassicalPointIndex = 127;

/// A dash corner's keypoint index, the same whichever way the dash is driven: 0 the left and 1
/// the right corner of its end, as seen facing that end from outside the dash. `around` is the
/// corner's place around the dash (0 start-left, 1 start-right, 2 end-right, 3 end-left, the order
/// of the world's ground truth and of the frame labels): driven the other way, the start becomes
/// the end and the corners move round by two.
inline int DashCornerIndex(int around) { return around % 2; }

}  // namespace semroad
