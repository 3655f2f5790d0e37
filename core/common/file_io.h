#pragma once

#include <string>

#include "core/common/result.h"

namespace semroad {

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so a
/// reader never sees a half-written file and an old file survives a failed write. Creates the
/// parent folders.
Status WriteFileAtomic(const std::string& path, const std::string& bytes);

/// The whole content of a file, or an error naming it.
Result<std::string> ReadFile(const std::string& path);

}  // namespace semroad
