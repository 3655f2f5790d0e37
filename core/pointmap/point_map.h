#pragma once

// The conventional point map the paper compares against (Sec. III): GFTT corners triangulated
// from a mapping drive, each with its BRISK descriptors projected to 10 floats (40 bytes, as the
// paper's) or kept as BRISK's 512 bits, and the keyframes that saw them. Stored in a versioned
// binary file in the semantic map's framing (core/map/map_codec.h), magic "SRPT":
//   HEAD (origin, counts, descriptor kind), OBSV (observers, as the semantic map's), PROJ (the
//   descriptor projection: mean and axes; empty for binary descriptors), PNTS (positions to 1 cm,
//   zigzag deltas), DESC (per point, a descriptor per observer: 10 float32 or 64 bytes), COVS
//   (each point's observers as runs).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/geometry/geodesy.h"
#include "core/map/semantic_map.h"
#include "core/perception/point_features.h"

namespace semroad {

inline constexpr uint16_t kPointMapVersion = 2;  // 2: the descriptor kind in HEAD
inline constexpr int kDescriptorBits = 512;      // BRISK
inline constexpr int kPointDescriptorDims = 10;  // projected (the paper's 40 bytes)

using PointDescriptor = std::array<float, kPointDescriptorDims>;

/// How a map keeps its points' descriptors: projected to 10 floats (40 bytes, the paper's
/// figure), or BRISK's 512 bits as they are (64 bytes, matched by Hamming distance).
enum class PointDescriptorKind : uint8_t { kProjected = 0, kBinary = 1 };
const char* ToString(PointDescriptorKind kind);  // "projected", "binary"

/// BRISK's bits (0/1 each) projected to 10 dimensions by axes fitted on a mapping drive: those
/// along which the descriptors of different points differ most against how much one point's
/// descriptors differ among its observations (linear discriminant analysis, as maplab learns its
/// projection), scaled so that one point's observations spread by 1 along each. Plain PCA keeps
/// the axes along which everything varies, and one point's observations vary about as much as
/// different points do: a point's nearest other lay nearer than its own observations. The file
/// stores the mean to 1/255 and each axis as a scale and 16-bit steps, so a map's projection is
/// the one its reader computes.
struct DescriptorProjection {
  Eigen::VectorXf mean = Eigen::VectorXf::Zero(kDescriptorBits);
  Eigen::Matrix<float, kPointDescriptorDims, Eigen::Dynamic> basis =
      Eigen::Matrix<float, kPointDescriptorDims, Eigen::Dynamic>::Zero(kPointDescriptorDims,
                                                                       kDescriptorBits);
  PointDescriptor Project(const BriskDescriptor& d) const;
  /// The axes from the observations of each point (`descriptors[p]`: point p's, one or more);
  /// deterministic (each axis's sign fixed by its largest component), rounded to what the file
  /// stores.
  static DescriptorProjection Fit(const std::vector<std::vector<BriskDescriptor>>& descriptors);
};

float DescriptorDistance(const PointDescriptor& a, const PointDescriptor& b);  // Euclidean

/// Each bit set where at least half of `descriptors` set it: a binary map's descriptor of the
/// observations an observer stands for.
BriskDescriptor MajorityBits(const std::vector<BriskDescriptor>& descriptors);

/// A frame's corner as a map of either kind compares it.
struct CornerDescriptor {
  PointDescriptor projected{};
  BriskDescriptor bits{};
};

struct MapPoint {
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();  // ENU, m (stored to 1 cm)
  std::vector<int> observers;                         // sorted indices into the observers
  // One per observer, the mean of the observations it stands for: a corner's descriptor changes
  // as it is approached (GFTT has no scale; BRISK describes a fixed 20 px), so a frame is matched
  // to the descriptor seen from near its place. A map of projected descriptors fills
  // `descriptors`, one of binary ones `binary` (each bit the majority of the observations').
  std::vector<PointDescriptor> descriptors;
  std::vector<BriskDescriptor> binary;
  /// The distance of `d` to the nearest of the point's descriptors: Euclidean between projected
  /// ones, Hamming between binary ones.
  float DistanceTo(const CornerDescriptor& d) const;
};

struct PointMap {
  GeodeticPosition origin;
  std::vector<MapObserver> observers;  // in time order
  PointDescriptorKind descriptor_kind = PointDescriptorKind::kProjected;
  DescriptorProjection projection;  // of projected descriptors
  std::vector<MapPoint> points;
};

struct PointMapSizes {
  size_t header = 0, observers = 0, projection = 0, points = 0, descriptors = 0, covisibility = 0,
         total = 0;
};

std::string EncodePointMap(const PointMap& map, PointMapSizes* sizes = nullptr);
/// Refuses foreign, truncated, corrupt or newer files, naming `source` and what is wrong; reads
/// version 1 (projected descriptors only) too.
Result<PointMap> DecodePointMap(const std::string& bytes, const std::string& source);
Status WritePointMap(const PointMap& map, const std::string& path, PointMapSizes* sizes = nullptr);
Result<PointMap> ReadPointMap(const std::string& path);

/// The map in the ENU frame of another origin (as MapInFrameOf for the semantic map).
PointMap PointMapInFrameOf(const PointMap& map, const GeodeticPosition& origin);

}  // namespace semroad
