#include "core/geometry/se3.h"

#include <gtest/gtest.h>

#include "core/geometry/random.h"

namespace semroad {
namespace {

constexpr double kTol = 1e-9;  // double round-off over a handful of products

SE3 RandomPose(Random& random) {
  const Eigen::Vector3d omega(random.Gaussian(1.0), random.Gaussian(1.0), random.Gaussian(1.0));
  const Eigen::Vector3d t(random.Uniform(-10, 10), random.Uniform(-10, 10),
                          random.Uniform(-10, 10));
  SE3 T = SE3::Identity();
  T.linear() = ExpSO3(omega);
  T.translation() = t;
  return T;
}

TEST(SE3, InverseAndComposeGiveIdentity) {
  Random random(1);
  for (int i = 0; i < 20; ++i) {
    const SE3 T_a_b = RandomPose(random);
    const SE3 I = Compose(T_a_b, Inverse(T_a_b));
    EXPECT_TRUE(I.matrix().isApprox(Eigen::Matrix4d::Identity(), kTol));
  }
}

TEST(SE3, ExpLogRoundTrip) {
  Random random(2);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d omega(random.Uniform(-1, 1), random.Uniform(-1, 1),
                                random.Uniform(-1, 1));
    EXPECT_LT((LogSO3(ExpSO3(omega)) - omega).norm(), kTol);
  }
}

TEST(SE3, InterpolateEndsAndMiddle) {
  Random random(3);
  const SE3 a = RandomPose(random);
  SE3 b = a;
  b.linear() = a.linear() * ExpSO3(Eigen::Vector3d(0, 0, 0.8));
  b.translation() += Eigen::Vector3d(2, 0, 0);
  EXPECT_TRUE(Interpolate(a, b, 0.0).isApprox(a, kTol));
  EXPECT_TRUE(Interpolate(a, b, 1.0).isApprox(b, kTol));
  const SE3 mid = Interpolate(a, b, 0.5);
  EXPECT_NEAR(RotationAngle(a.linear(), mid.linear()), 0.4, kTol);
  EXPECT_LT((mid.translation() - a.translation() - Eigen::Vector3d(1, 0, 0)).norm(), kTol);
}

TEST(SE3, UmeyamaRecoversKnownSimilarity) {
  Random random(4);
  const SE3 T_true = RandomPose(random);
  const double scale_true = 1.7;
  std::vector<Eigen::Vector3d> src, dst;
  for (int i = 0; i < 30; ++i) {
    src.emplace_back(random.Uniform(-5, 5), random.Uniform(-5, 5), random.Uniform(-5, 5));
    dst.push_back(T_true.linear() * (scale_true * src.back()) + T_true.translation());
  }
  const Alignment sim = AlignUmeyama(src, dst, /*with_scale=*/true);
  EXPECT_NEAR(sim.scale, scale_true, 1e-9);
  EXPECT_TRUE(sim.T_dst_src.isApprox(T_true, 1e-9));
  // Without scale, a rigid motion of unscaled points is recovered exactly too.
  for (size_t i = 0; i < src.size(); ++i) dst[i] = T_true * src[i];
  EXPECT_TRUE(AlignUmeyama(src, dst, false).T_dst_src.isApprox(T_true, 1e-9));
}

}  // namespace
}  // namespace semroad
