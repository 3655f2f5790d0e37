#include "core/localization/generalized_camera.h"

#include <algorithm>
#include <cmath>
#include <opengv/absolute_pose/methods.hpp>
#include <opengv/sac/Ransac.hpp>

#include "core/common/check.h"

namespace semroad {

GeneralizedCamera::GeneralizedCamera(const std::vector<SearchView>& views) {
  SEMROAD_CHECK(!views.empty()) << "a generalized camera needs a frame";
  const SE3 T_now_map = Inverse(views.back().T_map_cam);
  center_ = views.back().T_map_cam.translation();
  for (const SearchView& v : views) {
    const SE3 T_now_view = T_now_map * v.T_map_cam;
    offsets_.push_back(T_now_view.translation());
    rotations_.push_back(T_now_view.linear());
  }
}

void GeneralizedCamera::Add(int view,
                            const Eigen::Vector3d& bearing,
                            const Eigen::Vector3d& p_map) {
  SEMROAD_CHECK(!adapter_) << "candidates added after the adapter was taken";
  bearings_.push_back(bearing);
  points_.push_back(p_map - center_);
  view_of_.push_back(view);
}

opengv::absolute_pose::NoncentralAbsoluteAdapter& GeneralizedCamera::adapter() {
  if (!adapter_) adapter_.emplace(bearings_, view_of_, points_, offsets_, rotations_);
  return *adapter_;
}

std::optional<opengv::transformation_t> GeneralizedCamera::Ransac(
    std::shared_ptr<PoseProblem> problem, double reprojection_px, double fx, int iterations) {
  opengv::sac::Ransac<PoseProblem> ransac;
  ransac.sac_model_ = std::move(problem);
  ransac.threshold_ = 1.0 - std::cos(reprojection_px / fx);
  ransac.max_iterations_ = iterations;
  if (!ransac.computeModel()) return std::nullopt;
  return ransac.model_coefficients_;
}

std::optional<double> GeneralizedCamera::Angle(const opengv::transformation_t& model,
                                               size_t i,
                                               double min_depth_m) const {
  const Eigen::Matrix3d R = model.leftCols<3>();
  const Eigen::Vector3d t = model.col(3);
  const int v = view_of_[i];
  const Eigen::Vector3d p_view =
      rotations_[v].transpose() * (R.transpose() * (points_[i] - t) - offsets_[v]);
  if (p_view.z() < min_depth_m) return std::nullopt;
  return std::acos(std::clamp(p_view.normalized().dot(bearings_[i]), -1.0, 1.0));
}

opengv::transformation_t GeneralizedCamera::Refine(const opengv::transformation_t& model,
                                                   const std::vector<int>& inliers) {
  opengv::absolute_pose::NoncentralAbsoluteAdapter& a = adapter();
  a.sett(model.col(3));
  a.setR(model.leftCols<3>());
  return opengv::absolute_pose::optimize_nonlinear(a, inliers);
}

SE3 GeneralizedCamera::NewestPose(const opengv::transformation_t& model) const {
  return MakeSE3(Eigen::Quaterniond(Eigen::Matrix3d(model.leftCols<3>())),
                 Eigen::Vector3d(model.col(3)) + center_);
}

}  // namespace semroad
