#pragma once

// A semantic map against the world it was made of: the generator's ground truth files
// (entities.json, lanes.json, written by `semroad world`) give every keypoint and every painted
// line's contours exactly. Judged are what the map stores: landmark positions (against the
// nearest keypoint of the same class and index) and lane splines (against the nearest contour
// with its paint on the same side).

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/common/semantic_class.h"
#include "core/eval/world_surfaces.h"
#include "core/map/semantic_map.h"

namespace semroad {

struct WorldTruth {
  struct Keypoint {
    SemanticClass semantic_class = SemanticClass::kRoad;
    int index = 0;         // keypoint index, or DashCornerIndex for kLaneDashed
    int instance_id = -1;  // the entity's; -1 for dash corners
    Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  };
  struct Contour {
    SemanticClass semantic_class = SemanticClass::kLaneSolid;
    std::vector<Eigen::Vector3d> points;    // dense along the line
    std::vector<Eigen::Vector2d> to_paint;  // per point, the horizontal unit vector to the paint
  };
  std::vector<Keypoint> keypoints;
  std::vector<Contour> contours;
  // The pole objects' meshes, for the classical points; empty when the world's .glb is absent.
  std::vector<EntitySurface> pole_surfaces;
};

/// Reads DIR/entities.json and DIR/lanes.json, and DIR/../world.glb when it is there (where
/// `semroad world` writes it); an error names the file and the field.
Result<WorldTruth> ReadWorldTruth(const std::string& dir);

struct MapErrors {
  struct Stats {
    int count = 0;
    double median_m = 0.0, rms_m = 0.0, max_m = 0.0;
  };
  Stats landmarks;  // every landmark to the nearest true keypoint of its class and index
  std::map<std::string, Stats> landmarks_by_class;
  // True keypoints that more than one landmark lies within kMatchedM of: what re-identification
  // left unmerged (one point mapped twice, from two passes or two tracks).
  static constexpr double kMatchedM = 0.5;
  int duplicated_keypoints = 0;
  // Classical points to the nearest pole object's surface (with the world's meshes only).
  Stats classical;
  Stats lanes;  // spline points every 0.5 m to the nearest true contour of its side
  // The same split by the points' distance from the drive (the map's observers): a line along
  // the drive is placed by the ground plane alone, and a plane's error grows to the side.
  static constexpr double kNearDriveM = 4.0;  // the lines of the car's own lane, not the next's
  Stats lanes_near_drive, lanes_off_drive;
  double lane_length_m = 0.0;      // of the splines
  double lanes_within_20cm = 0.0;  // fraction of the spline points within 0.2 m of a contour
  // Where the errors lie (DrawMapErrors): every landmark and spline point judged.
  struct PointError {
    Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // ENU, m
    double error_m = 0.0;
  };
  std::vector<PointError> landmark_points, lane_points;
};

/// The true keypoint of that class and index nearest to `p_world`; null when the world has none.
const WorldTruth::Keypoint* NearestKeypoint(const WorldTruth& truth,
                                            SemanticClass semantic_class,
                                            int index,
                                            const Eigen::Vector3d& p_world);

/// The median, RMS and largest of `errors`.
MapErrors::Stats StatsOf(std::vector<double> errors);

/// Every landmark and spline of the map against the truth. Splines are judged over their whole
/// length between the first and last on-curve control points.
MapErrors EvaluateMap(const SemanticMap& map, const WorldTruth& truth);

}  // namespace semroad
