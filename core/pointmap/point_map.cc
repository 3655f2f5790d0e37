#include "core/pointmap/point_map.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/check.h"
#include "core/common/file_io.h"
#include "core/map/map_codec.h"

namespace semroad {
namespace {

constexpr char kMagic[4] = {'S', 'R', 'P', 'T'};
constexpr double kPositionUnitM = 0.01;
constexpr float kMeanUnit = 1.0f / 255.0f;
constexpr float kAxisUnit = 1.0f / 32767.0f;
// Descriptors of so many observations are enough for 10 axes of 512 bits; more only cost time.
constexpr size_t kMaxFitSamples = 20000;

Eigen::VectorXf Bits(const BriskDescriptor& d) {
  Eigen::VectorXf v(kDescriptorBits);
  for (int i = 0; i < kDescriptorBits; ++i) v[i] = static_cast<float>((d[i / 8] >> (i % 8)) & 1);
  return v;
}

}  // namespace

PointDescriptor DescriptorProjection::Project(const BriskDescriptor& d) const {
  const Eigen::Matrix<float, kPointDescriptorDims, 1> y = basis * (Bits(d) - mean);
  PointDescriptor out;
  for (int i = 0; i < kPointDescriptorDims; ++i) out[i] = y[i];
  return out;
}

DescriptorProjection DescriptorProjection::Fit(
    const std::vector<std::vector<BriskDescriptor>>& descriptors) {
  size_t total = 0;
  for (const auto& d : descriptors) total += d.size();
  SEMROAD_CHECK(total > 0) << "a descriptor projection needs descriptors";
  // Every step-th point's observations: enough for 10 axes of 512 bits.
  const size_t step = (total + kMaxFitSamples - 1) / kMaxFitSamples;
  Eigen::MatrixXd all(kDescriptorBits, 0), within(kDescriptorBits, 0);
  std::vector<Eigen::VectorXd> columns, deviations;
  for (size_t p = 0; p < descriptors.size(); p += step) {
    if (descriptors[p].empty()) continue;
    Eigen::VectorXd point_mean = Eigen::VectorXd::Zero(kDescriptorBits);
    std::vector<Eigen::VectorXd> bits;
    for (const BriskDescriptor& d : descriptors[p]) {
      bits.push_back(Bits(d).cast<double>());
      point_mean += bits.back();
    }
    point_mean /= static_cast<double>(bits.size());
    for (const Eigen::VectorXd& b : bits) {
      columns.push_back(b);
      deviations.push_back(b - point_mean);
    }
  }
  const Eigen::Index n = static_cast<Eigen::Index>(columns.size());
  Eigen::MatrixXd X(kDescriptorBits, n), W(kDescriptorBits, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    X.col(i) = columns[i];
    W.col(i) = deviations[i];
  }
  const Eigen::VectorXd mean = X.rowwise().mean();
  X.colwise() -= mean;
  const Eigen::MatrixXd total_scatter = X * X.transpose() / static_cast<double>(n);
  // Regularized: a bit that never changes within a point must not be divided by zero.
  Eigen::MatrixXd within_scatter = W * W.transpose() / static_cast<double>(n);
  within_scatter.diagonal().array() += 1e-3 + 1e-2 * within_scatter.diagonal().mean();
  const Eigen::MatrixXd between_scatter = total_scatter - within_scatter;
  // Sb v = lambda Sw v with v' Sw v = 1: distances in the projection count in units of a point's
  // own spread.
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(between_scatter,
                                                                         within_scatter);
  DescriptorProjection out;
  for (int i = 0; i < kDescriptorBits; ++i)
    out.mean[i] = std::round(static_cast<float>(mean[i]) / kMeanUnit) * kMeanUnit;
  for (int k = 0; k < kPointDescriptorDims; ++k) {
    Eigen::VectorXd axis = solver.eigenvectors().col(kDescriptorBits - 1 - k);  // ascending order
    Eigen::Index largest;
    const double scale = axis.cwiseAbs().maxCoeff(&largest);
    if (axis[largest] < 0) axis = -axis;
    // Stored as the scale and steps of scale / 32767.
    const float unit = static_cast<float>(scale) * kAxisUnit;
    for (int i = 0; i < kDescriptorBits; ++i)
      out.basis(k, i) = std::round(static_cast<float>(axis[i]) / unit) * unit;
  }
  return out;
}

BriskDescriptor MajorityBits(const std::vector<BriskDescriptor>& descriptors) {
  Eigen::VectorXf set = Eigen::VectorXf::Zero(kDescriptorBits);
  for (const BriskDescriptor& d : descriptors) set += Bits(d);
  BriskDescriptor out{};
  for (int i = 0; i < kDescriptorBits; ++i)
    if (2.0f * set[i] >= static_cast<float>(descriptors.size()))
      out[i / 8] |= static_cast<uint8_t>(1u << (i % 8));
  return out;
}

float DescriptorDistance(const PointDescriptor& a, const PointDescriptor& b) {
  float s = 0.0f;
  for (int i = 0; i < kPointDescriptorDims; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

const char* ToString(PointDescriptorKind kind) {
  return kind == PointDescriptorKind::kBinary ? "binary" : "projected";
}

float MapPoint::DistanceTo(const CornerDescriptor& d) const {
  float best = std::numeric_limits<float>::infinity();
  for (const PointDescriptor& own : descriptors)
    best = std::min(best, DescriptorDistance(own, d.projected));
  for (const BriskDescriptor& own : binary)
    best = std::min(best, static_cast<float>(HammingDistance(own, d.bits)));
  return best;
}

std::string EncodePointMap(const PointMap& map, PointMapSizes* sizes) {
  std::string header, projection, points, descriptors, covisibility;
  PutFixed(map.origin.latitude_deg, &header);
  PutFixed(map.origin.longitude_deg, &header);
  PutFixed(map.origin.altitude_m, &header);
  PutVarint(map.observers.size(), &header);
  PutVarint(map.points.size(), &header);
  PutVarint(kPointDescriptorDims, &header);
  PutVarint(kDescriptorBits, &header);
  const bool binary = map.descriptor_kind == PointDescriptorKind::kBinary;
  PutFixed(static_cast<uint8_t>(map.descriptor_kind), &header);

  for (int i = 0; i < kDescriptorBits && !binary; ++i)
    PutFixed(static_cast<uint8_t>(std::lround(map.projection.mean[i] / kMeanUnit)), &projection);
  for (int k = 0; k < kPointDescriptorDims && !binary; ++k) {
    const float scale = std::max(map.projection.basis.row(k).cwiseAbs().maxCoeff(), 1e-30f);
    PutFixed(scale, &projection);
    for (int i = 0; i < kDescriptorBits; ++i)
      PutFixed(static_cast<int16_t>(std::lround(map.projection.basis(k, i) / (scale * kAxisUnit))),
               &projection);
  }

  Eigen::Matrix<int64_t, 3, 1> p = Eigen::Matrix<int64_t, 3, 1>::Zero();
  int previous_first = 0;
  for (const MapPoint& point : map.points) {
    PutDelta(point.p_world, kPositionUnitM, &p, &points);
    SEMROAD_CHECK((binary ? point.binary.size() : point.descriptors.size()) ==
                  point.observers.size())
        << "a map point needs a " << ToString(map.descriptor_kind) << " descriptor per observer";
    if (binary) {
      for (const BriskDescriptor& d : point.binary) descriptors.append(d.begin(), d.end());
    } else {
      for (const PointDescriptor& d : point.descriptors)
        for (float v : d) PutFixed(v, &descriptors);
    }
    PutObserverRuns(point.observers, &previous_first, &covisibility);
  }
  std::vector<size_t> stored;
  std::string out = EncodeMapFile(kMagic, kPointMapVersion,
                                  {{"HEAD", header, false},
                                   {"OBSV", EncodeObservers(map.observers)},
                                   {"PROJ", projection},
                                   {"PNTS", points},
                                   {"DESC", descriptors, false},
                                   {"COVS", covisibility}},
                                  &stored);
  if (sizes != nullptr) {
    *sizes = {stored[0] + kMapFileFraming,
              stored[1],
              stored[2],
              stored[3],
              stored[4],
              stored[5],
              out.size()};
  }
  return out;
}

Result<PointMap> DecodePointMap(const std::string& bytes, const std::string& source) {
  const auto fail = [&](const std::string& why) { return Error{source + ": " + why}; };
  Result<MapFile> file = DecodeMapFile(bytes, source, kMagic, "semroad point map", 1,
                                       kPointMapVersion, {"OBSV", "PROJ", "PNTS", "COVS"});
  if (!file.ok()) return file.error();
  for (const char* tag : {"HEAD", "OBSV", "PROJ", "PNTS", "DESC", "COVS"})
    if (!file->Has(tag)) return fail(std::string("no ") + tag + " section");
  const auto& payload = file->sections;

  PointMap map;
  ByteReader head(payload.at("HEAD"));
  uint64_t n_observers = 0, n_points = 0, dims = 0, bits = 0;
  if (!head.Fixed(&map.origin.latitude_deg) || !head.Fixed(&map.origin.longitude_deg) ||
      !head.Fixed(&map.origin.altitude_m) || !head.Varint(&n_observers) ||
      !head.Varint(&n_points) || !head.Varint(&dims) || !head.Varint(&bits))
    return fail("HEAD section malformed");
  uint8_t kind = 0;  // version 1: projected
  if (file->version >= 2 && !head.Fixed(&kind)) return fail("HEAD section: no descriptor kind");
  if (!head.Done()) return fail("HEAD section malformed");
  if (kind > static_cast<uint8_t>(PointDescriptorKind::kBinary))
    return fail("HEAD section: descriptor kind " + std::to_string(kind) +
                ", expected 0 (projected) or 1 (binary)");
  map.descriptor_kind = static_cast<PointDescriptorKind>(kind);
  const bool binary = map.descriptor_kind == PointDescriptorKind::kBinary;
  const size_t descriptor_bytes = binary ? sizeof(BriskDescriptor) : sizeof(PointDescriptor);
  if (dims != kPointDescriptorDims || bits != kDescriptorBits)
    return fail("HEAD section: descriptors of " + std::to_string(dims) + " dimensions from " +
                std::to_string(bits) + " bits, this reader knows " +
                std::to_string(kPointDescriptorDims) + " from " + std::to_string(kDescriptorBits));
  // Every entry takes at least a byte per number: counts beyond the sections are lies.
  if (n_observers > payload.at("OBSV").size() || n_points > payload.at("PNTS").size())
    return fail("HEAD section: counts larger than their sections");
  if (payload.at("DESC").size() < n_points * descriptor_bytes)
    return fail("DESC section: " + std::to_string(payload.at("DESC").size()) + " bytes, " +
                std::to_string(n_points) + " points need at least " +
                std::to_string(n_points * descriptor_bytes));
  if (const std::string e = DecodeObservers(payload.at("OBSV"), n_observers, &map.observers);
      !e.empty())
    return fail(e);

  ByteReader proj(payload.at("PROJ"));
  for (int i = 0; i < kDescriptorBits && !binary; ++i) {
    uint8_t q = 0;
    if (!proj.Fixed(&q)) return fail("PROJ section truncated in the mean");
    map.projection.mean[i] = static_cast<float>(q) * kMeanUnit;
  }
  for (int k = 0; k < kPointDescriptorDims && !binary; ++k) {
    float scale = 0.0f;
    if (!proj.Fixed(&scale) || !std::isfinite(scale) || !(scale > 0.0f))
      return fail("PROJ section: axis " + std::to_string(k) + " has no valid scale");
    for (int i = 0; i < kDescriptorBits; ++i) {
      int16_t q = 0;
      if (!proj.Fixed(&q)) return fail("PROJ section truncated in axis " + std::to_string(k));
      map.projection.basis(k, i) = static_cast<float>(q) * scale * kAxisUnit;
    }
  }
  if (!proj.Done()) return fail("PROJ section: bytes beyond its axes");

  ByteReader pnts(payload.at("PNTS")), desc(payload.at("DESC")), covs(payload.at("COVS"));
  Eigen::Matrix<int64_t, 3, 1> p = Eigen::Matrix<int64_t, 3, 1>::Zero();
  int previous_first = 0;
  map.points.resize(n_points);
  for (uint64_t i = 0; i < n_points; ++i) {
    MapPoint& point = map.points[i];
    if (!pnts.Delta(kPositionUnitM, &p, &point.p_world))
      return fail("PNTS section malformed at point " + std::to_string(i));
    if (!covs.ObserverRuns(n_observers, &previous_first, &point.observers) ||
        point.observers.empty())
      return fail("COVS section malformed at point " + std::to_string(i));
    if (desc.left() < point.observers.size() * descriptor_bytes)
      return fail("DESC section: too short for point " + std::to_string(i) + "'s " +
                  std::to_string(point.observers.size()) + " descriptors");
    if (binary) {
      point.binary.resize(point.observers.size());
      for (BriskDescriptor& d : point.binary)
        for (uint8_t& byte : d) desc.Fixed(&byte);
      continue;
    }
    point.descriptors.resize(point.observers.size());
    for (PointDescriptor& d : point.descriptors) {
      for (float& v : d) {
        if (!desc.Fixed(&v) || !std::isfinite(v))
          return fail("DESC section: point " + std::to_string(i) + " has a non-finite descriptor");
      }
    }
  }
  if (!pnts.Done()) return fail("PNTS section: bytes beyond its points");
  if (!desc.Done()) return fail("DESC section: bytes beyond its points' descriptors");
  if (!covs.Done()) return fail("COVS section: bytes beyond its points");
  return map;
}

Status WritePointMap(const PointMap& map, const std::string& path, PointMapSizes* sizes) {
  return WriteFileAtomic(path, EncodePointMap(map, sizes));
}

Result<PointMap> ReadPointMap(const std::string& path) {
  Result<std::string> bytes = ReadFile(path);
  if (!bytes.ok()) return bytes.error();
  return DecodePointMap(bytes.value(), path);
}

PointMap PointMapInFrameOf(const PointMap& map, const GeodeticPosition& origin) {
  // The semantic map's conversion, with the points as its landmarks.
  SemanticMap as_semantic;
  as_semantic.origin = map.origin;
  as_semantic.observers = map.observers;
  as_semantic.landmarks.resize(map.points.size());
  for (size_t i = 0; i < map.points.size(); ++i)
    as_semantic.landmarks[i].p_world = map.points[i].p_world;
  const SemanticMap converted = MapInFrameOf(as_semantic, origin);
  PointMap out = map;
  out.origin = origin;
  out.observers = converted.observers;
  for (size_t i = 0; i < map.points.size(); ++i)
    out.points[i].p_world = converted.landmarks[i].p_world;
  return out;
}

}  // namespace semroad
