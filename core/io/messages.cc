#include "core/io/messages.h"

namespace semroad {

const char* FixTypeName(FixType f) {
  switch (f) {
    case FixType::kNone:
      return "none";
    case FixType::kSingle:
      return "single";
    case FixType::kFloat:
      return "float";
    case FixType::kFixed:
      return "fixed";
  }
  return "unknown";
}

}  // namespace semroad
