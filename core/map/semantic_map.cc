#include "core/map/semantic_map.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>

#include "core/common/check.h"
#include "core/common/file_io.h"
#include "core/map/map_codec.h"

namespace semroad {
namespace {

constexpr char kMagic[4] = {'S', 'R', 'M', 'P'};
constexpr double kPositionUnitM = 0.01;
constexpr double kAngleUnitRad = 1e-4;
constexpr double kTensionUnit = 0.01;

}  // namespace

std::string EncodeObservers(const std::vector<MapObserver>& observers) {
  std::string out;
  Eigen::Matrix<int64_t, 3, 1> p = Eigen::Matrix<int64_t, 3, 1>::Zero(), r = p;
  int64_t t_previous = 0;
  for (const MapObserver& o : observers) {
    PutSigned(o.t_ns - t_previous, &out);
    t_previous = o.t_ns;
    PutDelta(o.p_world_cam, kPositionUnitM, &p, &out);
    PutDelta(o.rotvec_world_cam, kAngleUnitRad, &r, &out);
    // The fix as its offset from the observer (metres at most).
    Eigen::Matrix<int64_t, 3, 1> anchor = p;
    PutDelta(o.p_world_fix, kPositionUnitM, &anchor, &out);
  }
  return out;
}

std::string DecodeObservers(const std::string& payload,
                            uint64_t n,
                            std::vector<MapObserver>* observers) {
  ByteReader in(payload);
  Eigen::Matrix<int64_t, 3, 1> p = Eigen::Matrix<int64_t, 3, 1>::Zero(), r = p;
  int64_t t = 0;
  for (uint64_t i = 0; i < n; ++i) {
    MapObserver o;
    int64_t dt = 0;
    bool ok = in.Signed(&dt);
    t += dt;
    o.t_ns = t;
    ok = ok && in.Delta(kPositionUnitM, &p, &o.p_world_cam) &&
         in.Delta(kAngleUnitRad, &r, &o.rotvec_world_cam);
    Eigen::Matrix<int64_t, 3, 1> anchor = p;
    ok = ok && in.Delta(kPositionUnitM, &anchor, &o.p_world_fix);
    if (!ok) return "OBSV section malformed at observer " + std::to_string(i);
    observers->push_back(o);
  }
  if (!in.Done()) return "OBSV section: bytes beyond its observers";
  return "";
}

std::string EncodeSemanticMap(const SemanticMap& map, MapSizes* sizes) {
  std::string header, observers, landmarks, splines, covisibility, entities;
  PutFixed(map.origin.latitude_deg, &header);
  PutFixed(map.origin.longitude_deg, &header);
  PutFixed(map.origin.altitude_m, &header);
  PutVarint(map.observers.size(), &header);
  PutVarint(map.landmarks.size(), &header);
  PutVarint(map.splines.size(), &header);

  observers = EncodeObservers(map.observers);
  Eigen::Matrix<int64_t, 3, 1> p = Eigen::Matrix<int64_t, 3, 1>::Zero();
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

  std::vector<size_t> stored;
  std::string out = EncodeMapFile(kMagic, kSemanticMapVersion,
                                  {{"HEAD", header, false},
                                   {"OBSV", observers},
                                   {"LMRK", landmarks},
                                   {"SPLN", splines},
                                   {"COVS", covisibility},
                                   {"ENTY", entities}},
                                  &stored);
  MapSizes s;
  s.header = stored[0] + kMapFileFraming;
  s.observers = stored[1];
  s.landmarks = stored[2];
  s.splines = stored[3];
  s.covisibility = stored[4];
  s.entities = stored[5];
  s.total = out.size();
  if (sizes != nullptr) *sizes = s;
  return out;
}

Result<SemanticMap> DecodeSemanticMap(const std::string& bytes, const std::string& source) {
  const auto fail = [&](const std::string& why) { return Error{source + ": " + why}; };
  Result<MapFile> file =
      DecodeMapFile(bytes, source, kMagic, "semroad map", kOldestSemanticMapVersion,
                    kSemanticMapVersion, {"OBSV", "LMRK", "SPLN", "COVS", "ENTY"});
  if (!file.ok()) return file.error();
  const uint16_t version = file->version;
  for (const char* tag : {"HEAD", "OBSV", "LMRK", "SPLN", "COVS"}) {
    if (!file->Has(tag)) return fail(std::string("no ") + tag + " section");
  }
  if (version >= 5 && !file->Has("ENTY")) return fail("no ENTY section");
  const std::map<std::string, std::string>& payload = file->sections;
  const auto reader = [&](const char* tag) { return ByteReader(payload.at(tag)); };

  SemanticMap map;
  ByteReader head = reader("HEAD");
  uint64_t n_observers = 0, n_landmarks = 0, n_splines = 0;
  if (!head.Fixed(&map.origin.latitude_deg) || !head.Fixed(&map.origin.longitude_deg) ||
      !head.Fixed(&map.origin.altitude_m) || !head.Varint(&n_observers) ||
      !head.Varint(&n_landmarks) || !head.Varint(&n_splines) || !head.Done())
    return fail("HEAD section malformed");
  // Every entry takes at least a byte per number: counts beyond the sections are lies.
  if (n_observers > payload.at("OBSV").size() || n_landmarks > payload.at("LMRK").size() ||
      n_splines > payload.at("SPLN").size())
    return fail("HEAD section: counts larger than their sections");

  if (const std::string e = DecodeObservers(payload.at("OBSV"), n_observers, &map.observers);
      !e.empty())
    return fail(e);
  Eigen::Matrix<int64_t, 3, 1> p = Eigen::Matrix<int64_t, 3, 1>::Zero();

  ByteReader lmrk = reader("LMRK");
  ByteReader covs = reader("COVS");
  std::optional<ByteReader> enty;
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

  ByteReader spln = reader("SPLN");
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

SemanticMap BoxObjectsOnly(const SemanticMap& map) {
  SemanticMap out = map;
  out.splines.clear();
  out.landmarks.clear();
  std::map<int, int> entity_of;
  for (const MapLandmark& l : map.landmarks) {
    if (l.semantic_class == SemanticClass::kLaneDashed) continue;
    out.landmarks.push_back(l);
    out.landmarks.back().entity =
        entity_of.try_emplace(l.entity, static_cast<int>(entity_of.size())).first->second;
  }
  return out;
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
