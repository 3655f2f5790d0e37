#include "core/common/semantic_class.h"

#include <array>

namespace semroad {
namespace {

constexpr std::array<const char*, kNumSemanticClasses> kNames = {
    "road",     "lane_solid", "lane_dashed", "arrow_straight", "arrow_left", "arrow_right",
    "diamond",  "stop_line",  "crosswalk",   "street_lamp",    "sign_pole",  "traffic_light",
    "building", "tree",       "fence",       "parked_car",     "terrain"};

}  // namespace

const char* SemanticClassName(SemanticClass c) { return kNames.at(static_cast<int>(c)); }

std::optional<SemanticClass> SemanticClassFromName(const std::string& name) {
  for (int i = 0; i < kNumSemanticClasses; ++i) {
    if (name == kNames[i]) return static_cast<SemanticClass>(i);
  }
  return std::nullopt;
}

bool IsGroundClass(SemanticClass c) {
  const int i = static_cast<int>(c);
  return i >= static_cast<int>(SemanticClass::kLaneSolid) &&
         i <= static_cast<int>(SemanticClass::kCrosswalk);
}

bool IsPoleClass(SemanticClass c) {
  return c == SemanticClass::kStreetLamp || c == SemanticClass::kSignPole ||
         c == SemanticClass::kTrafficLight;
}

bool IsMapClass(SemanticClass c) { return IsGroundClass(c) || IsPoleClass(c); }

}  // namespace semroad
