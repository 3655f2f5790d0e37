#include "core/geometry/se3.h"

#include <Eigen/SVD>
#include <cmath>

#include "core/common/check.h"

namespace semroad {

SE3 Inverse(const SE3& T_a_b) {
  SE3 T_b_a = SE3::Identity();
  T_b_a.linear() = T_a_b.linear().transpose();
  T_b_a.translation() = -(T_b_a.linear() * T_a_b.translation());
  return T_b_a;
}

SE3 MakeSE3(const Eigen::Quaterniond& q_a_b, const Eigen::Vector3d& p_a_b) {
  SE3 T = SE3::Identity();
  T.linear() = q_a_b.normalized().toRotationMatrix();
  T.translation() = p_a_b;
  return T;
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& m) {
  return 0.5 * Eigen::Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& omega) {
  const double angle = omega.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + Skew(omega);
  return Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
}

Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

SE3 Interpolate(const SE3& T_w_a, const SE3& T_w_b, double alpha) {
  const Eigen::Quaterniond q_a(T_w_a.linear());
  const Eigen::Quaterniond q_b(T_w_b.linear());
  return MakeSE3(q_a.slerp(alpha, q_b),
                 (1.0 - alpha) * T_w_a.translation() + alpha * T_w_b.translation());
}

Alignment AlignUmeyama(const std::vector<Eigen::Vector3d>& src,
                       const std::vector<Eigen::Vector3d>& dst,
                       bool with_scale) {
  SEMROAD_CHECK(src.size() == dst.size()) << src.size() << " vs " << dst.size();
  SEMROAD_CHECK(src.size() >= 3) << "Umeyama alignment needs at least 3 points";
  Eigen::Matrix3Xd a(3, src.size()), b(3, dst.size());
  for (size_t i = 0; i < src.size(); ++i) {
    a.col(i) = src[i];
    b.col(i) = dst[i];
  }
  const Eigen::Matrix4d m = Eigen::umeyama(a, b, with_scale);
  Alignment out;
  out.scale = with_scale ? std::cbrt(m.topLeftCorner<3, 3>().determinant()) : 1.0;
  out.T_dst_src.linear() = m.topLeftCorner<3, 3>() / out.scale;
  out.T_dst_src.translation() = m.topRightCorner<3, 1>();
  return out;
}

double RotationAngle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return Eigen::AngleAxisd(R_a.transpose() * R_b).angle();
}

Eigen::Matrix3d BodyAlong(const Eigen::Vector3d& direction) {
  const Eigen::Vector3d x = direction.normalized();
  Eigen::Vector3d z = Eigen::Vector3d::UnitZ() - x.z() * x;
  z.normalize();
  Eigen::Matrix3d R;
  R << x, z.cross(x), z;
  return R;
}

}  // namespace semroad
