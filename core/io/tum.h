#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/geometry/se3.h"

namespace semroad {

/// Poses as a TUM trajectory (`t x y z qx qy qz qw` per line, seconds and metres), the format
/// evo and the TUM benchmark tools read.
std::string TumTrajectory(const std::vector<std::pair<int64_t, SE3>>& poses);

}  // namespace semroad
