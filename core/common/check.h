#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace semroad {

/// Thrown when a program invariant breaks (a bug, not bad data). Tests can catch it.
class CheckError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace internal {

/// Collects the message streamed after SEMROAD_CHECK and throws at the end of the statement.
class CheckFailure {
 public:
  CheckFailure(const char* file, int line, const char* condition) {
    stream_ << file << ":" << line << ": check failed: " << condition << ": ";
  }
  ~CheckFailure() noexcept(false) { throw CheckError(stream_.str()); }
  std::ostream& stream() { return stream_; }

 private:
  std::ostringstream stream_;
};

}  // namespace internal
}  // namespace semroad

/// SEMROAD_CHECK(x > 0) << "x was " << x;  throws semroad::CheckError when the condition is false.
#define SEMROAD_CHECK(condition) \
  if (condition) {               \
  } else                         \
    ::semroad::internal::CheckFailure(__FILE__, __LINE__, #condition).stream()
