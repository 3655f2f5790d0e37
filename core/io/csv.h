#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/result.h"

namespace semroad {

/// A comma-separated file read strictly, with every problem named by file, line and column:
/// a missing file, a header with other columns, a line with too few or too many fields (a
/// truncated line), a field that is not a number.
class CsvReader {
 public:
  /// Opens `path` and checks that its first line is the header `#` + column names (compared
  /// without spaces).
  static Result<CsvReader> Open(const std::string& path, const std::vector<std::string>& columns);

  /// The next data row's fields; false at the end of the file. A row with the wrong number of
  /// fields sets the error.
  bool Next(std::vector<std::string>* fields);
  /// The error so far (ok when none).
  const Status& status() const { return status_; }
  const std::string& path() const { return path_; }
  int line() const { return line_; }

  /// Field parsers that record an error naming the column on failure.
  int64_t Int(const std::vector<std::string>& fields, int column);
  double Double(const std::vector<std::string>& fields, int column);
  /// Records an error at the current line (if none yet); returns false for convenience.
  bool Fail(const std::string& what);

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::vector<std::string> lines_;
  size_t next_ = 1;
  int line_ = 1;
  Status status_ = OkStatus();
};

}  // namespace semroad
