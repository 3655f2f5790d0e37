#include "core/map/semantic_map.h"

#include <zlib.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>

#include "core/common/check.h"
#include "core/common/file_io.h"

namespace semroad {
namespace {

constexpr char kMagic[4] = {'S', 'R', 'M', 'P'};
constexpr double kPositionUnitM = 0.01;
constexpr double kAngleUnitRad = 1e-4;
constexpr double kTensionUnit = 0.01;

// --- writing --------------------------------------------------------------------------------

void PutVarint(uint64_t v, std::string* out) {
  while (v >= 0x80) {
    out->push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out->push_back(static_cast<char>(v));
}
void PutSigned(int64_t v, std::string* out) {
  PutVarint((static_cast<uint64_t>(v) << 1) ^ static_cast<uint64_t>(v >> 63), out);  // zigzag
}
template <typename T>
void PutFixed(T v, std::string* out) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));  // little-endian hosts only (checked at start-up below)
  out->append(bytes, sizeof(T));
}
int64_t Quantize(double v, double unit) { return static_cast<int64_t>(std::llround(v / unit)); }

// A vector as the difference of its quantized value to the previous one.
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

// Sorted observer indices as runs of consecutive ones: (gap to the previous run's end, run
// length); the first run starts relative to `*previous_first`, the previous entry's first observer
// (maps list entries in the order they were seen, so that is a byte).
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

// A section's payload deflated (zlib, level 9): its length before, then the stream. The varint
// streams are regular (covisibility runs above all), so this saves a third of a map.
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

// --- reading --------------------------------------------------------------------------------

class Reader {
 public:
  Reader(const std::string& bytes, size_t begin, size_t end) : s_(bytes), at_(begin), end_(end) {}
  bool Varint(uint64_t* v) {
    *v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (at_ >= end_) return false;
      const uint8_t b = static_cast<uint8_t>(s_[at_++]);
      *v |= static_cast<uint64_t>(b & 0x7f) << shift;
      if (!(b & 0x80)) return true;
    }
    return false;
  }
  bool Signed(int64_t* v) {
    uint64_t u;
    if (!Varint(&u)) return false;
    *v = static_cast<int64_t>(u >> 1) ^ -static_cast<int64_t>(u & 1);
    return true;
  }
  template <typename T>
  bool Fixed(T* v) {
    if (end_ - at_ < sizeof(T)) return false;
    std::memcpy(v, s_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  bool Delta(double unit, Eigen::Matrix<int64_t, 3, 1>* previous, Eigen::Vector3d* v) {
    for (int i = 0; i < 3; ++i) {
      int64_t d;
      if (!Signed(&d)) return false;
      (*previous)[i] += d;
      (*v)[i] = static_cast<double>((*previous)[i]) * unit;
    }
    return true;
  }
  // PutObserverRuns' encoding; false when malformed or naming an observer beyond `n_observers`.
  bool ObserverRuns(uint64_t n_observers, int* previous_first, std::vector<int>* observers) {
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
  bool Done() const { return at_ == end_; }

 private:
  const std::string& s_;
  size_t at_, end_;
};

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

bool LittleEndian() {
  const uint16_t one = 1;
  uint8_t first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace

std::string EncodeSemanticMap(const SemanticMap& map, MapSizes* sizes) {
  SEMROAD_CHECK(LittleEndian()) << "the map format is little-endian";
  std::string header, observers, landmarks, splines, covisibility, entities;
  PutFixed(map.origin.latitude_deg, &header);
  PutFixed(map.origin.longitude_deg, &header);
  PutFixed(map.origin.altitude_m, &header);
  PutVarint(map.observers.size(), &header);
  PutVarint(map.landmarks.size(), &header);
  PutVarint(map.splines.size(), &header);

  Eigen::Matrix<int64_t, 3, 1> p = Eigen::Matrix<int64_t, 3, 1>::Zero(), r = p;
  int64_t t_previous = 0;
  for (const MapObserver& o : map.observers) {
    PutSigned(o.t_ns - t_previous, &observers);
    t_previous = o.t_ns;
    PutDelta(o.p_world_cam, kPositionUnitM, &p, &observers);
    PutDelta(o.rotvec_world_cam, kAngleUnitRad, &r, &observers);
    // The fix as its offset from the observer (metres at most).
    Eigen::Matrix<int64_t, 3, 1> anchor = p;
    PutDelta(o.p_world_fix, kPositionUnitM, &anchor, &observers);
  }
  p.setZero();
  int previous_first = 0;
  int64_t previous_entity = 0;
  for (const MapLandmark& l : map.landmarks) {
    // Landmarks are stored in the order they were first seen, so an object's points are near one
    // another and their entity's delta is short.
    PutSigned(l.entity - previous_entity, &entities);
    previous_entity = l.entity;
    PutVarint(static_cast<uint64_t>(l.semantic_class), &landmarks);
    PutVarint(static_cast<uint64_t>(l.index), &landmarks);
    PutDelta(l.p_world, kPositionUnitM, &p, &landmarks);
    PutObserverRuns(l.observers, &previous_first, &covisibility);
  }
  p.setZero();
  for (const MapSpline& c : map.splines) {
    PutVarint(static_cast<uint64_t>(c.semantic_class) << 1 | (c.paint_left ? 1 : 0), &splines);
    PutVarint(static_cast<uint64_t>(Quantize(c.tension, kTensionUnit)), &splines);
    PutVarint(c.control_points.size(), &splines);
    // Each spline starts from the previous one's first point: neighbours on the road.
    Eigen::Matrix<int64_t, 3, 1> first = p;
    for (size_t i = 0; i < c.control_points.size(); ++i) {
      PutDelta(c.control_points[i], kPositionUnitM, &p, &splines);
      if (i == 0) first = p;
    }
    p = first;
    PutObserverRuns(c.observers, &previous_first, &covisibility);
  }

  std::string out(kMagic, 4);
  PutFixed(kSemanticMapVersion, &out);
  PutFixed(static_cast<uint16_t>(6), &out);
  const auto section = [&](const char* tag, const std::string& payload, bool deflated) {
    const std::string stored = deflated ? Deflate(payload) : payload;
    out.append(tag, 4);
    PutFixed(static_cast<uint32_t>(stored.size()), &out);
    out += stored;
    return stored.size() + 8;
  };
  MapSizes s;
  s.header = section("HEAD", header, false) + 8;  // with the magic, version and count
  s.observers = section("OBSV", observers, true);
  s.landmarks = section("LMRK", landmarks, true);
  s.splines = section("SPLN", splines, true);
  s.covisibility = section("COVS", covisibility, true);
  s.entities = section("ENTY", entities, true);
  const uint32_t crc =
      static_cast<uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(out.data()), out.size()));
  PutFixed(crc, &out);
  s.header += 4;  // the checksum
  s.total = out.size();
  if (sizes != nullptr) *sizes = s;
  return out;
}

Result<SemanticMap> DecodeSemanticMap(const std::string& bytes, const std::string& source) {
  SEMROAD_CHECK(LittleEndian()) << "the map format is little-endian";
  const auto fail = [&](const std::string& why) { return Error{source + ": " + why}; };
  if (bytes.size() < 12 || std::memcmp(bytes.data(), kMagic, 4) != 0)
    return fail("not a semroad map (no SRMP magic)");
  uint16_t version = 0, count = 0;
  std::memcpy(&version, bytes.data() + 4, 2);
  std::memcpy(&count, bytes.data() + 6, 2);
  if (version < kOldestSemanticMapVersion || version > kSemanticMapVersion) {
    return fail("map format version " + std::to_string(version) + ", this reader knows " +
                std::to_string(kOldestSemanticMapVersion) + " to " +
                std::to_string(kSemanticMapVersion));
  }
  const size_t body = bytes.size() - 4;
  uint32_t stored_crc = 0;
  std::memcpy(&stored_crc, bytes.data() + body, 4);
  const uint32_t crc =
      static_cast<uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), body));

  // Section boundaries first: a truncated file is named as such before its checksum fails.
  struct Section {
    std::string tag;
    size_t begin, end;
  };
  std::vector<Section> sections;
  size_t at = 8;
  for (int i = 0; i < count; ++i) {
    if (body < at + 8) return fail("truncated: section " + std::to_string(i) + " has no header");
    uint32_t size = 0;
    std::memcpy(&size, bytes.data() + at + 4, 4);
    if (body < at + 8 + size) {
      return fail("truncated: section " + bytes.substr(at, 4) + " needs " + std::to_string(size) +
                  " bytes, " + std::to_string(body - at - 8) + " left");
    }
    sections.push_back({bytes.substr(at, 4), at + 8, at + 8 + size});
    at += 8 + size;
  }
  if (at != body) return fail("truncated or trailing bytes after the sections");
  if (crc != stored_crc) return fail("checksum mismatch: the file is corrupt");
  const auto find = [&](const char* tag) -> const Section* {
    for (const Section& s : sections)
      if (s.tag == tag) return &s;
    return nullptr;
  };
  for (const char* tag : {"HEAD", "OBSV", "LMRK", "SPLN", "COVS"}) {
    if (find(tag) == nullptr) return fail(std::string("no ") + tag + " section");
  }
  if (version >= 5 && find("ENTY") == nullptr) return fail("no ENTY section");
  std::map<std::string, std::string> payload;  // the deflated sections, inflated
  for (const char* tag : {"OBSV", "LMRK", "SPLN", "COVS", "ENTY"}) {
    if (find(tag) == nullptr) continue;
    std::optional<std::string> raw = Inflate(bytes, find(tag)->begin, find(tag)->end);
    if (!raw) return fail(std::string(tag) + " section: malformed deflate stream");
    payload[tag] = std::move(*raw);
  }
  const auto reader = [&](const char* tag) {
    const std::string& p = payload.at(tag);
    return Reader(p, 0, p.size());
  };

  SemanticMap map;
  Reader head(bytes, find("HEAD")->begin, find("HEAD")->end);
  uint64_t n_observers = 0, n_landmarks = 0, n_splines = 0;
  if (!head.Fixed(&map.origin.latitude_deg) || !head.Fixed(&map.origin.longitude_deg) ||
      !head.Fixed(&map.origin.altitude_m) || !head.Varint(&n_observers) ||
      !head.Varint(&n_landmarks) || !head.Varint(&n_splines) || !head.Done())
    return fail("HEAD section malformed");
  // Every entry takes at least a byte per number: counts beyond the sections are lies.
  if (n_observers > payload["OBSV"].size() || n_landmarks > payload["LMRK"].size() ||
      n_splines > payload["SPLN"].size())
    return fail("HEAD section: counts larger than their sections");

  Reader obsv = reader("OBSV");
  Eigen::Matrix<int64_t, 3, 1> p = Eigen::Matrix<int64_t, 3, 1>::Zero(), r = p;
  int64_t t = 0;
  for (uint64_t i = 0; i < n_observers; ++i) {
    MapObserver o;
    int64_t dt = 0;
    Eigen::Matrix<int64_t, 3, 1> anchor;
    bool ok = obsv.Signed(&dt);
    t += dt;
    o.t_ns = t;
    ok = ok && obsv.Delta(kPositionUnitM, &p, &o.p_world_cam) &&
         obsv.Delta(kAngleUnitRad, &r, &o.rotvec_world_cam);
    anchor = p;
    ok = ok && obsv.Delta(kPositionUnitM, &anchor, &o.p_world_fix);
    if (!ok) return fail("OBSV section malformed at observer " + std::to_string(i));
    map.observers.push_back(o);
  }
  if (!obsv.Done()) return fail("OBSV section: bytes beyond its observers");

  Reader lmrk = reader("LMRK");
  Reader covs = reader("COVS");
  std::optional<Reader> enty;
  if (version >= 5) enty.emplace(reader("ENTY"));
  p.setZero();
  int previous_first = 0;
  int64_t entity = 0;
  for (uint64_t i = 0; i < n_landmarks; ++i) {
    MapLandmark l;
    if (enty) {
      int64_t delta = 0;
      if (!enty->Signed(&delta) || std::abs(entity + delta) > static_cast<int64_t>(n_landmarks))
        return fail("ENTY section malformed at landmark " + std::to_string(i));
      entity += delta;
      l.entity = static_cast<int>(entity);
    } else {
      l.entity = static_cast<int>(i);
    }
    uint64_t c = 0, index = 0;
    if (!lmrk.Varint(&c) || !lmrk.Varint(&index) || !lmrk.Delta(kPositionUnitM, &p, &l.p_world))
      return fail("LMRK section malformed at landmark " + std::to_string(i));
    if (c >= static_cast<uint64_t>(kNumSemanticClasses))
      return fail("LMRK section: landmark " + std::to_string(i) + " has unknown class " +
                  std::to_string(c));
    l.semantic_class = static_cast<SemanticClass>(c);
    if (l.semantic_class == SemanticClass::kLaneDashed) {
      if (version < 4 && index <= 3) index = DashCornerIndex(static_cast<int>(index));
      if (index > 1)
        return fail("LMRK section: landmark " + std::to_string(i) + " is a dash corner of index " +
                    std::to_string(index) + ", not 0 or 1");
    } else if (index > kClassicalPointIndex) {
      return fail("LMRK section: landmark " + std::to_string(i) + " has keypoint index " +
                  std::to_string(index) + ", beyond " + std::to_string(kClassicalPointIndex));
    }
    l.index = static_cast<int>(index);
    if (!covs.ObserverRuns(n_observers, &previous_first, &l.observers))
      return fail("COVS section malformed at landmark " + std::to_string(i));
    map.landmarks.push_back(std::move(l));
  }
  if (!lmrk.Done()) return fail("LMRK section: bytes beyond its landmarks");
  if (enty && !enty->Done()) return fail("ENTY section: bytes beyond its landmarks");

  Reader spln = reader("SPLN");
  p.setZero();
  for (uint64_t i = 0; i < n_splines; ++i) {
    MapSpline c;
    uint64_t kind = 0, tension = 0, n = 0;
    const std::string at = "SPLN section: spline " + std::to_string(i);
    if (!spln.Varint(&kind) || !spln.Varint(&tension) || !spln.Varint(&n))
      return fail(at + " malformed");
    const auto semantic_class = static_cast<SemanticClass>(kind >> 1);
    if (semantic_class != SemanticClass::kLaneSolid && semantic_class != SemanticClass::kLaneDashed)
      return fail(at + " is of class " + std::to_string(kind >> 1) + ", not a lane");
    if (n < 4 || n > bytes.size())
      return fail(at + " has " + std::to_string(n) + " control points");
    c.semantic_class = semantic_class;
    c.paint_left = (kind & 1) != 0;
    c.tension = static_cast<double>(tension) * kTensionUnit;
    Eigen::Matrix<int64_t, 3, 1> first = p;
    c.control_points.resize(n);
    for (uint64_t k = 0; k < n; ++k) {
      if (!spln.Delta(kPositionUnitM, &p, &c.control_points[k])) return fail(at + " malformed");
      if (k == 0) first = p;
    }
    p = first;
    if (!covs.ObserverRuns(n_observers, &previous_first, &c.observers))
      return fail("COVS section malformed at spline " + std::to_string(i));
    map.splines.push_back(std::move(c));
  }
  if (!spln.Done()) return fail("SPLN section: bytes beyond its splines");
  if (!covs.Done()) return fail("COVS section: bytes beyond its entries");
  return map;
}

Status WriteSemanticMap(const SemanticMap& map, const std::string& path, MapSizes* sizes) {
  return WriteFileAtomic(path, EncodeSemanticMap(map, sizes));
}

Result<SemanticMap> ReadSemanticMap(const std::string& path) {
  Result<std::string> bytes = ReadFile(path);
  if (!bytes.ok()) return bytes.error();
  return DecodeSemanticMap(bytes.value(), path);
}

SemanticMap MapInFrameOf(const SemanticMap& map, const GeodeticPosition& origin) {
  const LocalEnu from(map.origin), to(origin);
  const auto convert = [&](const Eigen::Vector3d& p) { return to.ToEnu(from.ToGeodetic(p)); };
  SemanticMap out = map;
  out.origin = origin;
  for (MapObserver& o : out.observers) {
    // The rotation between the frames at the observer, from the images of the unit axes (1 m
    // differences: exact to 1e-7 rad at town scale), made orthonormal.
    const Eigen::Vector3d p = convert(o.p_world_cam);
    Eigen::Matrix3d R;
    for (int i = 0; i < 3; ++i) R.col(i) = convert(o.p_world_cam + Eigen::Vector3d::Unit(i)) - p;
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix3d R_to_from = svd.matrixU() * svd.matrixV().transpose();
    const double angle = o.rotvec_world_cam.norm();
    const Eigen::Matrix3d R_from_cam =
        angle > 0.0 ? Eigen::AngleAxisd(angle, o.rotvec_world_cam / angle).toRotationMatrix()
                    : Eigen::Matrix3d::Identity();
    const Eigen::AngleAxisd aa(R_to_from * R_from_cam);
    o.rotvec_world_cam = aa.angle() * aa.axis();
    o.p_world_cam = p;
    o.p_world_fix = convert(o.p_world_fix);
  }
  for (MapLandmark& l : out.landmarks) l.p_world = convert(l.p_world);
  for (MapSpline& c : out.splines)
    for (Eigen::Vector3d& q : c.control_points) q = convert(q);
  return out;
}

}  // namespace semroad
