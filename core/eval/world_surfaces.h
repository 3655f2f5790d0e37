#pragma once

// The surfaces of the world's objects, from the world.glb that `semroad world` writes beside its
// ground_truth folder: what a classical point (a GFTT corner inside a pole object's box) is
// judged against, as it has no true keypoint of its own.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/common/semantic_class.h"
#include "core/geometry/mesh.h"

namespace semroad {

struct EntitySurface {
  SemanticClass semantic_class = SemanticClass::kStreetLamp;
  int instance_id = 0;
  std::vector<std::array<Eigen::Vector3d, 3>> triangles;  // ENU, m
  Eigen::AlignedBox3d bounds;
};

/// The meshes of the pole objects (lamps, sign poles, traffic lights) of a world .glb, in ENU;
/// an error names the file and what is wrong with it.
Result<std::vector<EntitySurface>> ReadPoleSurfaces(const std::string& glb_path);

/// The distance from `p` to the nearest of the surfaces; infinity when there are none.
double DistanceToSurfaces(const std::vector<EntitySurface>& surfaces, const Eigen::Vector3d& p);

}  // namespace semroad
