#pragma once

// A local search's frames as one generalized camera for opengv's absolute pose (GP3P-RANSAC and
// its nonlinear refinement): every frame's camera in the frame of the newest (the viewpoint),
// through the window's poses, and the map points about the newest's prior centre
// (conditioning). Both maps' searches (map_matcher.h, point_map_matcher.h) pair bearings of
// their detections with map points through it.

#include <Eigen/Core>
#include <memory>
#include <opengv/absolute_pose/NoncentralAbsoluteAdapter.hpp>
#include <opengv/sac_problems/absolute_pose/AbsolutePoseSacProblem.hpp>
#include <optional>
#include <vector>

#include "core/geometry/se3.h"
#include "core/localization/localization_map.h"

namespace semroad {

class GeneralizedCamera {
 public:
  using PoseProblem = opengv::sac_problems::absolute_pose::AbsolutePoseSacProblem;

  explicit GeneralizedCamera(const std::vector<SearchView>& views);
  GeneralizedCamera(const GeneralizedCamera&) = delete;  // the adapter holds its vectors
  GeneralizedCamera& operator=(const GeneralizedCamera&) = delete;

  /// A candidate: the unit bearing of a detection in `view` and the map point it may be.
  void Add(int view, const Eigen::Vector3d& bearing, const Eigen::Vector3d& p_map);
  size_t size() const { return bearings_.size(); }
  int view_of(size_t i) const { return view_of_[i]; }

  /// opengv's adapter over the candidates: add none after taking it.
  opengv::absolute_pose::NoncentralAbsoluteAdapter& adapter();
  /// RANSAC with `problem` (on adapter()) to `reprojection_px` at focal length `fx`; the model
  /// (viewpoint to map, opengv's convention), none when it found none.
  std::optional<opengv::transformation_t> Ransac(std::shared_ptr<PoseProblem> problem,
                                                 double reprojection_px,
                                                 double fx,
                                                 int iterations);
  /// The angle between candidate i's bearing and its point under `model`; none when the point
  /// lies nearer than `min_depth_m` in front of its camera.
  std::optional<double> Angle(const opengv::transformation_t& model,
                              size_t i,
                              double min_depth_m) const;
  /// opengv's nonlinear refinement of `model` on the candidates `inliers`.
  opengv::transformation_t Refine(const opengv::transformation_t& model,
                                  const std::vector<int>& inliers);
  /// The newest frame's camera pose in the map under `model`.
  SE3 NewestPose(const opengv::transformation_t& model) const;
  const Eigen::Vector3d& prior_center() const { return center_; }

 private:
  Eigen::Vector3d center_;
  opengv::translations_t offsets_;
  opengv::rotations_t rotations_;
  opengv::bearingVectors_t bearings_;
  opengv::points_t points_;
  std::vector<int> view_of_;
  // In place: opengv's adapter comes with Eigen's aligned operator new in some builds and not
  // in others, and a heap one is freed by the wrong deallocator (ASan's alloc-dealloc-mismatch).
  std::optional<opengv::absolute_pose::NoncentralAbsoluteAdapter> adapter_;
};

}  // namespace semroad
