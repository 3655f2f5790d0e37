#pragma once

// The byte layer of semroad's map files (the semantic map, the conventional point map):
//   4-byte magic, uint16 version, uint16 section count,
//   per section: 4-byte tag, uint32 byte size, payload,
//   uint32 CRC-32 (zlib) of everything before it.
// Payloads are built from zigzag varints of quantized differences and may be deflated (zlib):
// uint32 raw size, then the stream. Little-endian hosts only.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/common/result.h"

namespace semroad {

// --- writing --------------------------------------------------------------------------------

void PutVarint(uint64_t v, std::string* out);
void PutSigned(int64_t v, std::string* out);  // zigzag
template <typename T>
void PutFixed(T v, std::string* out) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));
  out->append(bytes, sizeof(T));
}
inline int64_t Quantize(double v, double unit) {
  return static_cast<int64_t>(std::llround(v / unit));
}
/// A vector as the difference of its quantized value to the previous one.
void PutDelta(const Eigen::Vector3d& v,
              double unit,
              Eigen::Matrix<int64_t, 3, 1>* previous,
              std::string* out);
/// Sorted observer indices as runs of consecutive ones: (gap to the previous run's end, run
/// length); the first run starts relative to `*previous_first`, the previous entry's first
/// observer (maps list entries in the order they were seen, so that is a byte).
void PutObserverRuns(const std::vector<int>& observers, int* previous_first, std::string* out);

struct MapSection {
  const char* tag;  // four characters
  std::string payload;
  bool deflated = true;
};
/// The file of `sections`; `stored_sizes`, if given, receives each section's bytes in the file
/// (its header included), in order.
std::string EncodeMapFile(const char magic[4],
                          uint16_t version,
                          const std::vector<MapSection>& sections,
                          std::vector<size_t>* stored_sizes = nullptr);
inline constexpr size_t kMapFileFraming = 8 + 4;  // magic, version, count; the checksum

// --- reading --------------------------------------------------------------------------------

class ByteReader {
 public:
  ByteReader(const std::string& bytes, size_t begin, size_t end)
      : s_(bytes), at_(begin), end_(end) {}
  explicit ByteReader(const std::string& bytes) : ByteReader(bytes, 0, bytes.size()) {}
  bool Varint(uint64_t* v);
  bool Signed(int64_t* v);
  template <typename T>
  bool Fixed(T* v) {
    if (end_ - at_ < sizeof(T)) return false;
    std::memcpy(v, s_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  bool Delta(double unit, Eigen::Matrix<int64_t, 3, 1>* previous, Eigen::Vector3d* v);
  /// PutObserverRuns' encoding; false when malformed or naming an observer beyond `n_observers`.
  bool ObserverRuns(uint64_t n_observers, int* previous_first, std::vector<int>* observers);
  bool Done() const { return at_ == end_; }
  size_t left() const { return end_ - at_; }

 private:
  const std::string& s_;
  size_t at_, end_;
};

/// A map file's sections by tag, the deflated ones inflated.
struct MapFile {
  uint16_t version = 0;
  std::map<std::string, std::string> sections;
  bool Has(const std::string& tag) const { return sections.count(tag) > 0; }
};
/// Reads the framing: the magic (`kind` names the file's kind in the error), a version within
/// [oldest, newest], every section within the file, the checksum; inflates the sections whose
/// tag is in `deflated`. Errors start with `source`.
Result<MapFile> DecodeMapFile(const std::string& bytes,
                              const std::string& source,
                              const char magic[4],
                              const std::string& kind,
                              uint16_t oldest,
                              uint16_t newest,
                              const std::vector<std::string>& deflated);

/// The file's magic names a semantic map ("SRMP") or a point map ("SRPT").
bool IsSemanticMapFile(const std::string& bytes);
bool IsPointMapFile(const std::string& bytes);

}  // namespace semroad
