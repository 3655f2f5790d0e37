#include "core/io/tum.h"

#include <cstdio>
#include <sstream>

#include "core/io/messages.h"

namespace semroad {

std::string TumTrajectory(const std::vector<std::pair<int64_t, SE3>>& poses) {
  std::ostringstream out;
  char line[256];
  for (const auto& [t_ns, T] : poses) {
    const Eigen::Quaterniond q(T.linear());
    std::snprintf(line, sizeof(line), "%.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n",
                  SecondsFromNs(t_ns), T.translation().x(), T.translation().y(),
                  T.translation().z(), q.x(), q.y(), q.z(), q.w());
    out << line;
  }
  return out.str();
}

}  // namespace semroad
