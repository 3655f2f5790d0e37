#include "core/io/csv.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/common/file_io.h"

namespace semroad {
namespace {

std::string Strip(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c != ' ' && c != '\t' && c != '\r') out += c;
  }
  return out;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(Strip(field));
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

}  // namespace

Result<CsvReader> CsvReader::Open(const std::string& path,
                                  const std::vector<std::string>& columns) {
  Result<std::string> text = ReadFile(path);
  if (!text.ok()) return text.error();
  CsvReader r;
  r.path_ = path;
  r.columns_ = columns;
  std::istringstream in(text.value());
  std::string line;
  while (std::getline(in, line)) r.lines_.push_back(line);
  if (r.lines_.empty()) return Error{path + ":1: empty file, expected the header line"};
  std::string expected = "#";
  for (size_t i = 0; i < columns.size(); ++i) expected += (i ? "," : "") + Strip(columns[i]);
  if (Strip(r.lines_[0]) != expected) {
    return Error{path + ":1: expected the header '" + expected + "', got '" + r.lines_[0] + "'"};
  }
  // A file cut short ends without a newline: its last line cannot be trusted.
  if (!text.value().empty() && text.value().back() != '\n') {
    return Error{path + ":" + std::to_string(r.lines_.size()) +
                 ": truncated line (the file does not end with a newline)"};
  }
  return r;
}

bool CsvReader::Next(std::vector<std::string>* fields) {
  if (!status_.ok()) return false;
  while (next_ < lines_.size()) {
    line_ = static_cast<int>(next_) + 1;
    const std::string& line = lines_[next_++];
    if (Strip(line).empty()) continue;
    *fields = Split(line);
    if (fields->size() != columns_.size()) {
      Fail("expected " + std::to_string(columns_.size()) + " fields, got " +
           std::to_string(fields->size()));
      return false;
    }
    return true;
  }
  return false;
}

bool CsvReader::Fail(const std::string& what) {
  if (status_.ok()) status_ = Error{path_ + ":" + std::to_string(line_) + ": " + what};
  return false;
}

int64_t CsvReader::Int(const std::vector<std::string>& fields, int column) {
  const std::string& f = fields.at(column);
  int64_t v = 0;
  const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (ec != std::errc() || end != f.data() + f.size() || f.empty()) {
    Fail("column '" + columns_[column] + "': expected an integer, got '" + f + "'");
  }
  return v;
}

double CsvReader::Double(const std::vector<std::string>& fields, int column) {
  const std::string& f = fields.at(column);
  char* end = nullptr;
  errno = 0;
  const double v = f.empty() ? 0.0 : std::strtod(f.c_str(), &end);
  if (f.empty() || end != f.c_str() + f.size() || errno == ERANGE) {
    Fail("column '" + columns_[column] + "': expected a number, got '" + f + "'");
  }
  return v;
}

}  // namespace semroad
