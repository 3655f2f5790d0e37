#pragma once

// The semantic map (Sec. II-H): observers (keyframe poses with their closest GNSS fix),
// landmarks (semantic class, keypoint index, position), lane contour splines (class, paint side,
// control points) and the covisibility between them. Stored in a versioned binary file:
//   magic "SRMP", uint16 version, uint16 section count,
//   per section: 4-byte tag, uint32 byte size, payload,
//   uint32 CRC-32 (zlib) of everything before it.
// Every section but HEAD holds its payload deflated (zlib): uint32 raw size, then the stream.
// Sections: HEAD (origin, counts), OBSV (observers), LMRK (landmarks), SPLN (splines), COVS
// (covisibility), ENTY (each landmark's entity, from version 5). Numbers are stored at the
// precision the map needs and no more: positions in centimetres, orientations in 1e-4 rad, as
// zigzag varints of the difference to the previous entry, so a map costs bytes per metre of road,
// not per number.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/common/semantic_class.h"
#include "core/geometry/geodesy.h"

namespace semroad {

// 2: splines; 3: classical points (index kClassicalPointIndex); 4: dash corners indexed by
// DashCornerIndex, 0 or 1 whichever way the dash was driven (before, 0-3 by the direction of
// travel: 0, 1 the near end's left and right, 2, 3 the far end's right and left, which the
// reader turns into DashCornerIndex); 5: an ENTY section, the object each landmark belongs to.
// The layout of the other sections is the same since 2, so this reader reads all.
inline constexpr uint16_t kSemanticMapVersion = 5;
inline constexpr uint16_t kOldestSemanticMapVersion = 2;

struct MapObserver {
  int64_t t_ns = 0;
  Eigen::Vector3d p_world_cam = Eigen::Vector3d::Zero();       // ENU, m (stored to 1 cm)
  Eigen::Vector3d rotvec_world_cam = Eigen::Vector3d::Zero();  // rad (stored to 1e-4)
  Eigen::Vector3d p_world_fix = Eigen::Vector3d::Zero();       // the closest GNSS fix, ENU, m
};

struct MapLandmark {
  SemanticClass semantic_class = SemanticClass::kRoad;
  // Keypoint index (sim/world/keypoints.h), DashCornerIndex (core/common/semantic_class.h: 0 or
  // 1, whichever way the dash was driven), or kClassicalPointIndex for a GFTT corner inside the
  // object, kept without its descriptor (Sec. II-H).
  int index = 0;
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();  // ENU, m (stored to 1 cm)
  std::vector<int> observers;                         // sorted indices into the observers
  // The object (pole, sign, ground sign, dash end) the landmark is a point of: landmarks of one
  // object share it. Maps before version 5 do not hold it: read, each landmark is its own.
  int entity = 0;
};

/// One edge of a painted line: a Catmull-Rom spline (Sec. II-E) over its control points.
struct MapSpline {
  SemanticClass semantic_class = SemanticClass::kLaneSolid;  // or kLaneDashed
  bool paint_left = false;                      // the paint lies left of the curve's direction
  double tension = 0.5;                         // stored to 1/100
  std::vector<Eigen::Vector3d> control_points;  // ENU, m (stored to 1 cm)
  std::vector<int> observers;                   // sorted indices into the observers
};

struct SemanticMap {
  GeodeticPosition origin;
  std::vector<MapObserver> observers;  // in time order
  std::vector<MapLandmark> landmarks;
  std::vector<MapSpline> splines;
};

/// Bytes per section of an encoded map.
struct MapSizes {
  size_t header = 0, observers = 0, landmarks = 0, splines = 0, covisibility = 0, entities = 0,
         total = 0;
};

/// The observers as the OBSV section stores them (the point map's file shares it), and back: an
/// empty string, or what is wrong.
std::string EncodeObservers(const std::vector<MapObserver>& observers);
std::string DecodeObservers(const std::string& payload,
                            uint64_t n,
                            std::vector<MapObserver>* observers);

/// The file's bytes; `sizes`, if given, receives the size of each section.
std::string EncodeSemanticMap(const SemanticMap& map, MapSizes* sizes = nullptr);
/// Reads a map back; refuses foreign, truncated, corrupt or newer files, naming `source` and what
/// is wrong.
Result<SemanticMap> DecodeSemanticMap(const std::string& bytes, const std::string& source);

/// The map expressed in the ENU frame of another origin, every position through its geodetic
/// coordinates (GeographicLib), the observers' orientations by the rotation between the two
/// frames at the observer: a map and a dataset georeferenced at different origins then share
/// one frame.
SemanticMap MapInFrameOf(const SemanticMap& map, const GeodeticPosition& origin);

/// The map of its box objects alone (poles, signs, ground signs: the paper's ablation): no lane
/// splines, no dash corners; the entities numbered again in order (the file bounds them by the
/// landmark count).
SemanticMap BoxObjectsOnly(const SemanticMap& map);

Status WriteSemanticMap(const SemanticMap& map, const std::string& path, MapSizes* sizes = nullptr);
Result<SemanticMap> ReadSemanticMap(const std::string& path);

}  // namespace semroad
