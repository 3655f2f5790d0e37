#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>

#include "core/common/check.h"

namespace semroad {

/// An error from bad input data: the message names the file, the line or field and what was
/// expected.
struct Error {
  std::string message;
};

/// A value or an Error (an expected-like type; C++17 has none).
template <typename T>
class Result {
 public:
  Result(T value) : state_(std::move(value)) {}      // NOLINT: implicit by design
  Result(Error error) : state_(std::move(error)) {}  // NOLINT: implicit by design

  bool ok() const { return std::holds_alternative<T>(state_); }
  explicit operator bool() const { return ok(); }

  const T& value() const& {
    SEMROAD_CHECK(ok()) << "value() on an error: " << error().message;
    return std::get<T>(state_);
  }
  T& value() & {
    SEMROAD_CHECK(ok()) << "value() on an error: " << error().message;
    return std::get<T>(state_);
  }
  T&& value() && {
    SEMROAD_CHECK(ok()) << "value() on an error: " << error().message;
    return std::get<T>(std::move(state_));
  }
  const Error& error() const {
    static const Error kNone{"no error"};
    return ok() ? kNone : std::get<Error>(state_);
  }
  const T* operator->() const { return &value(); }
  const T& operator*() const& { return value(); }

 private:
  std::variant<T, Error> state_;
};

/// Result of an operation that produces no value.
using Status = Result<std::monostate>;
inline Status OkStatus() { return Status(std::monostate{}); }

}  // namespace semroad
