#include "core/eval/bounds.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/common/file_io.h"

namespace semroad {
namespace {

// The number at a dotted path (object keys, array indices), if there is one.
std::optional<double> Lookup(const nlohmann::json& results, const std::string& key) {
  const nlohmann::json* at = &results;
  std::stringstream path(key);
  std::string part;
  while (std::getline(path, part, '.')) {
    if (at->is_object()) {
      const auto it = at->find(part);
      if (it == at->end()) return std::nullopt;
      at = &*it;
    } else if (at->is_array()) {
      char* end = nullptr;
      const long i = std::strtol(part.c_str(), &end, 10);
      if (part.empty() || *end != '\0' || i < 0 || static_cast<size_t>(i) >= at->size())
        return std::nullopt;
      at = &(*at)[static_cast<size_t>(i)];
    } else {
      return std::nullopt;
    }
  }
  if (at->is_boolean()) return at->get<bool>() ? 1.0 : 0.0;
  if (at->is_number()) return at->get<double>();
  return std::nullopt;
}

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6g", v);
  return buffer;
}

}  // namespace

Result<std::vector<Bound>> ReadBounds(const std::string& path) {
  Result<std::string> text = ReadFile(path);
  if (!text.ok()) return text.error();
  YAML::Node root;
  try {
    root = YAML::Load(text.value());
  } catch (const YAML::Exception& e) {
    return Error{path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg};
  }
  if (!root.IsMap() || root.size() == 0)
    return Error{path +
                 ": expected a mapping of figures to bounds, e.g. "
                 "'localization.loc_summer.rmse_after_lock_m: {max: 0.10}'"};
  std::vector<Bound> bounds;
  for (const auto& kv : root) {
    Bound b;
    b.key = kv.first.Scalar();
    b.line = kv.first.Mark().line + 1;
    const auto fail = [&](const std::string& why) {
      return Error{path + ":" + std::to_string(b.line) + ": " + b.key + ": " + why};
    };
    if (!kv.second.IsMap()) return fail("expected {min: X}, {max: X} or both");
    for (const auto& limit : kv.second) {
      const std::string name = limit.first.Scalar();
      if (name != "min" && name != "max") return fail("unknown key '" + name + "' (min or max)");
      double v = 0.0;
      try {
        v = limit.second.as<double>();
      } catch (const YAML::Exception&) {
        return fail(name + ": expected a number");
      }
      if (!std::isfinite(v)) return fail(name + ": expected a finite number");
      (name == "min" ? b.min : b.max) = v;
    }
    if (!b.min && !b.max) return fail("expected {min: X}, {max: X} or both");
    if (b.min && b.max && *b.min > *b.max) return fail("min above max");
    bounds.push_back(b);
  }
  return bounds;
}

std::vector<BoundCheck> CheckBounds(const nlohmann::json& results,
                                    const std::vector<Bound>& bounds) {
  std::vector<BoundCheck> out;
  for (const Bound& b : bounds) {
    BoundCheck c;
    c.bound = b;
    c.value = Lookup(results, b.key);
    std::string limits;
    if (b.min) limits += ">= " + Number(*b.min);
    if (b.max) limits += std::string(limits.empty() ? "" : " and ") + "<= " + Number(*b.max);
    if (!c.value) {
      c.message = b.key + ": not a number in results.json (expected " + limits + ")";
    } else {
      c.passed = (!b.min || *c.value >= *b.min) && (!b.max || *c.value <= *b.max);
      c.message =
          b.key + " = " + Number(*c.value) + (c.passed ? ", within " : ", expected ") + limits;
    }
    out.push_back(c);
  }
  return out;
}

std::string JunitXml(const std::string& suite, const std::vector<BoundCheck>& checks) {
  int failures = 0;
  for (const BoundCheck& c : checks) failures += !c.passed;
  std::string xml =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"" +
      Escape(suite) + "\" tests=\"" + std::to_string(checks.size()) + "\" failures=\"" +
      std::to_string(failures) + "\">\n";
  for (const BoundCheck& c : checks) {
    xml += "    <testcase classname=\"" + Escape(suite) + "\" name=\"" + Escape(c.bound.key) + "\"";
    if (c.passed) {
      xml += "/>\n";
    } else {
      xml += ">\n      <failure message=\"" + Escape(c.message) + "\"/>\n    </testcase>\n";
    }
  }
  return xml + "  </testsuite>\n</testsuites>\n";
}

}  // namespace semroad
