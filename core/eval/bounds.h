#pragma once

// Bounds on a run's figures, for the CI of teams that use semroad (`semroad run --expect
// BOUNDS.yaml`): each key of the YAML file is a dotted path into results.json
// (`localization.loc_summer.rmse_after_lock_m`, `table_ii.1.size_ratio`) with a `min`, a `max`
// or both. A figure outside its bound, or missing, fails; junit.xml has one test case per bound,
// as GitLab, Jenkins and GitHub read it.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/common/result.h"

namespace semroad {

struct Bound {
  std::string key;
  std::optional<double> min, max;
  int line = 0;  // in the bounds file
};

struct BoundCheck {
  Bound bound;
  std::optional<double> value;  // none: not in results.json (or not a number)
  bool passed = false;
  std::string message;  // what the figure is against its bound
};

/// Reads a bounds file; errors name the file, the line and what was expected.
Result<std::vector<Bound>> ReadBounds(const std::string& path);

/// Each bound against `results` (booleans count as 0 and 1).
std::vector<BoundCheck> CheckBounds(const nlohmann::json& results,
                                    const std::vector<Bound>& bounds);

/// JUnit XML: one test suite `suite`, a test case per check, a failure for each that failed.
std::string JunitXml(const std::string& suite, const std::vector<BoundCheck>& checks);

}  // namespace semroad
