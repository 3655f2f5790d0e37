#include "core/map/map_codec.h"

#include <zlib.h>

#include <algorithm>
#include <utility>

#include "core/common/check.h"

namespace semroad {
namespace {

bool LittleEndian() {
  const uint16_t one = 1;
  uint8_t first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// zlib at level 9: the varint streams are regular (covisibility runs above all), so this saves a
// third of a semantic map.
std::string Deflate(const std::string& raw) {
  uLongf size = compressBound(raw.size());
  std::string out(size, '\0');
  const int rc = compress2(reinterpret_cast<Bytef*>(out.data()), &size,
                           reinterpret_cast<const Bytef*>(raw.data()), raw.size(), 9);
  SEMROAD_CHECK(rc == Z_OK) << "zlib compress2 failed: " << rc;
  out.resize(size);
  std::string framed;
  PutFixed(static_cast<uint32_t>(raw.size()), &framed);
  return framed + out;
}

// Deflate's inverse; empty when the stream is malformed or inflates to another length.
std::optional<std::string> Inflate(const std::string& bytes, size_t begin, size_t end) {
  if (end - begin < 4) return std::nullopt;
  uint32_t raw_size = 0;
  std::memcpy(&raw_size, bytes.data() + begin, 4);
  // Deflate expands at most ~1000x: a larger claim is a lie, not a reason to allocate.
  if (raw_size > 1032 * (end - begin) + 64) return std::nullopt;
  std::string raw(raw_size, '\0');
  uLongf size = raw_size;
  const int rc =
      uncompress(reinterpret_cast<Bytef*>(raw.data()), &size,
                 reinterpret_cast<const Bytef*>(bytes.data() + begin + 4), end - begin - 4);
  if (rc != Z_OK || size != raw_size) return std::nullopt;
  return raw;
}

}  // namespace

void PutVarint(uint64_t v, std::string* out) {
  while (v >= 0x80) {
    out->push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out->push_back(static_cast<char>(v));
}

void PutSigned(int64_t v, std::string* out) {
  PutVarint((static_cast<uint64_t>(v) << 1) ^ static_cast<uint64_t>(v >> 63), out);
}

void PutDelta(const Eigen::Vector3d& v,
              double unit,
              Eigen::Matrix<int64_t, 3, 1>* previous,
              std::string* out) {
  for (int i = 0; i < 3; ++i) {
    const int64_t q = Quantize(v[i], unit);
    PutSigned(q - (*previous)[i], out);
    (*previous)[i] = q;
  }
}

void PutObserverRuns(const std::vector<int>& observers, int* previous_first, std::string* out) {
  SEMROAD_CHECK(std::is_sorted(observers.begin(), observers.end()))
      << "a map entry's observers must be sorted";
  int previous_end = *previous_first;
  if (!observers.empty()) *previous_first = observers.front();
  std::vector<std::pair<int, int>> runs;
  for (int o : observers) {
    if (!runs.empty() && o == runs.back().first + runs.back().second) {
      runs.back().second += 1;
    } else {
      runs.push_back({o, 1});
    }
  }
  PutVarint(runs.size(), out);
  for (const auto& [first, length] : runs) {
    PutSigned(first - previous_end, out);
    PutVarint(static_cast<uint64_t>(length), out);
    previous_end = first + length;
  }
}

std::string EncodeMapFile(const char magic[4],
                          uint16_t version,
                          const std::vector<MapSection>& sections,
                          std::vector<size_t>* stored_sizes) {
  SEMROAD_CHECK(LittleEndian()) << "the map formats are little-endian";
  std::string out(magic, 4);
  PutFixed(version, &out);
  PutFixed(static_cast<uint16_t>(sections.size()), &out);
  if (stored_sizes != nullptr) stored_sizes->clear();
  for (const MapSection& s : sections) {
    const std::string stored = s.deflated ? Deflate(s.payload) : s.payload;
    out.append(s.tag, 4);
    PutFixed(static_cast<uint32_t>(stored.size()), &out);
    out += stored;
    if (stored_sizes != nullptr) stored_sizes->push_back(stored.size() + 8);
  }
  const uint32_t crc =
      static_cast<uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(out.data()), out.size()));
  PutFixed(crc, &out);
  return out;
}

bool ByteReader::Varint(uint64_t* v) {
  *v = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    if (at_ >= end_) return false;
    const uint8_t b = static_cast<uint8_t>(s_[at_++]);
    *v |= static_cast<uint64_t>(b & 0x7f) << shift;
    if (!(b & 0x80)) return true;
  }
  return false;
}

bool ByteReader::Signed(int64_t* v) {
  uint64_t u;
  if (!Varint(&u)) return false;
  *v = static_cast<int64_t>(u >> 1) ^ -static_cast<int64_t>(u & 1);
  return true;
}

bool ByteReader::Delta(double unit, Eigen::Matrix<int64_t, 3, 1>* previous, Eigen::Vector3d* v) {
  for (int i = 0; i < 3; ++i) {
    int64_t d;
    if (!Signed(&d)) return false;
    (*previous)[i] += d;
    (*v)[i] = static_cast<double>((*previous)[i]) * unit;
  }
  return true;
}

bool ByteReader::ObserverRuns(uint64_t n_observers,
                              int* previous_first,
                              std::vector<int>* observers) {
  uint64_t runs = 0;
  if (!Varint(&runs)) return false;
  int64_t previous_end = *previous_first;
  for (uint64_t k = 0; k < runs; ++k) {
    int64_t gap;
    uint64_t length;
    if (!Signed(&gap) || !Varint(&length) || length > n_observers) return false;
    const int64_t first = previous_end + gap;
    if (first < 0 || first + static_cast<int64_t>(length) > static_cast<int64_t>(n_observers))
      return false;
    for (uint64_t j = 0; j < length; ++j) observers->push_back(static_cast<int>(first + j));
    previous_end = first + static_cast<int64_t>(length);
  }
  if (!observers->empty()) *previous_first = observers->front();
  return true;
}

Result<MapFile> DecodeMapFile(const std::string& bytes,
                              const std::string& source,
                              const char magic[4],
                              const std::string& kind,
                              uint16_t oldest,
                              uint16_t newest,
                              const std::vector<std::string>& deflated) {
  SEMROAD_CHECK(LittleEndian()) << "the map formats are little-endian";
  const auto fail = [&](const std::string& why) { return Error{source + ": " + why}; };
  if (bytes.size() < kMapFileFraming || std::memcmp(bytes.data(), magic, 4) != 0)
    return fail("not a " + kind + " (no " + std::string(magic, 4) + " magic)");
  MapFile file;
  uint16_t count = 0;
  std::memcpy(&file.version, bytes.data() + 4, 2);
  std::memcpy(&count, bytes.data() + 6, 2);
  if (file.version < oldest || file.version > newest) {
    return fail("map format version " + std::to_string(file.version) + ", this reader knows " +
                std::to_string(oldest) + " to " + std::to_string(newest));
  }
  const size_t body = bytes.size() - 4;
  uint32_t stored_crc = 0;
  std::memcpy(&stored_crc, bytes.data() + body, 4);
  const uint32_t crc =
      static_cast<uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), body));

  // Section boundaries first: a truncated file is named as such before its checksum fails.
  struct Span {
    size_t begin, end;
  };
  std::map<std::string, Span> spans;
  size_t at = 8;
  for (int i = 0; i < count; ++i) {
    if (body < at + 8) return fail("truncated: section " + std::to_string(i) + " has no header");
    uint32_t size = 0;
    std::memcpy(&size, bytes.data() + at + 4, 4);
    if (body < at + 8 + size) {
      return fail("truncated: section " + bytes.substr(at, 4) + " needs " + std::to_string(size) +
                  " bytes, " + std::to_string(body - at - 8) + " left");
    }
    spans[bytes.substr(at, 4)] = {at + 8, at + 8 + size};
    at += 8 + size;
  }
  if (at != body) return fail("truncated or trailing bytes after the sections");
  if (crc != stored_crc) return fail("checksum mismatch: the file is corrupt");
  for (const auto& [tag, span] : spans) {
    if (std::find(deflated.begin(), deflated.end(), tag) == deflated.end()) {
      file.sections[tag] = bytes.substr(span.begin, span.end - span.begin);
      continue;
    }
    std::optional<std::string> raw = Inflate(bytes, span.begin, span.end);
    if (!raw) return fail(tag + " section: malformed deflate stream");
    file.sections[tag] = std::move(*raw);
  }
  return file;
}

bool IsSemanticMapFile(const std::string& bytes) {
  return bytes.size() >= 4 && std::memcmp(bytes.data(), "SRMP", 4) == 0;
}
bool IsPointMapFile(const std::string& bytes) {
  return bytes.size() >= 4 && std::memcmp(bytes.data(), "SRPT", 4) == 0;
}

}  // namespace semroad
