#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace semroad {

/// A rigid transform T_a_b: maps points from frame b to frame a (p_a = T_a_b * p_b).
using SE3 = Eigen::Isometry3d;

/// T_a_c = T_a_b * T_b_c.
inline SE3 Compose(const SE3& T_a_b, const SE3& T_b_c) { return T_a_b * T_b_c; }
/// T_b_a from T_a_b.
SE3 Inverse(const SE3& T_a_b);
/// Builds a transform from a rotation and a translation.
SE3 MakeSE3(const Eigen::Quaterniond& q_a_b, const Eigen::Vector3d& p_a_b);

/// [v]x, the matrix of the cross product v x (.).
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);
/// Inverse of Skew on the skew-symmetric part of m.
Eigen::Vector3d Vee(const Eigen::Matrix3d& m);
/// SO(3) exponential and logarithm (rotation vector, rad).
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& omega);
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R);

/// Interpolates between two poses: rotation by slerp, translation linearly; alpha in [0, 1].
SE3 Interpolate(const SE3& T_w_a, const SE3& T_w_b, double alpha);

/// The similarity (or rigid transform when with_scale is false) that best maps src onto dst in
/// least squares (Umeyama 1991, through Eigen::umeyama). Both hold corresponding points.
struct Alignment {
  SE3 T_dst_src = SE3::Identity();
  double scale = 1.0;
};
Alignment AlignUmeyama(const std::vector<Eigen::Vector3d>& src,
                       const std::vector<Eigen::Vector3d>& dst,
                       bool with_scale);

/// A vehicle body's orientation with its x axis along `direction` and no roll (z as near to up,
/// +z of the world, as it can be).
Eigen::Matrix3d BodyAlong(const Eigen::Vector3d& direction);

/// Angle of the rotation between two orientations, rad.
double RotationAngle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

}  // namespace semroad
