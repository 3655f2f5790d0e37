#include "core/geometry/random.h"

#include <gtest/gtest.h>

#include <cmath>

namespace semroad {
namespace {

TEST(Random, SameSeedSameSequenceOtherSeedOther) {
  Random a(42), b(42), c(43);
  bool any_difference = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.Gaussian(1.0);
    EXPECT_EQ(x, b.Gaussian(1.0));
    any_difference |= (x != c.Gaussian(1.0));
  }
  EXPECT_TRUE(any_difference);
}

TEST(Random, MomentsOfGaussianAndUniform) {
  Random random(7);
  constexpr int kN = 200000;
  double sum = 0, sum2 = 0, usum = 0;
  for (int i = 0; i < kN; ++i) {
    const double g = random.Gaussian(2.0);
    sum += g;
    sum2 += g * g;
    usum += random.Uniform(1.0, 3.0);
  }
  // 5 standard errors of the estimates at this sample size.
  EXPECT_NEAR(sum / kN, 0.0, 5 * 2.0 / std::sqrt(kN));
  EXPECT_NEAR(std::sqrt(sum2 / kN), 2.0, 5 * 2.0 / std::sqrt(2.0 * kN));
  EXPECT_NEAR(usum / kN, 2.0, 5 * (2.0 / std::sqrt(12.0)) / std::sqrt(kN));
}

TEST(Random, UniformIntCoversRangeInclusive) {
  Random random(9);
  int counts[4] = {0, 0, 0, 0};
  for (int i = 0; i < 4000; ++i) ++counts[random.UniformInt(1, 4) - 1];
  for (int c : counts) EXPECT_GT(c, 800);  // expected 1000 each
}

TEST(Random, ForksAreIndependentAndDeterministic) {
  const Random root(5);
  Random f1 = root.Fork(1), f1b = root.Fork(1), f2 = root.Fork(2);
  const double x = f1.Uniform();
  EXPECT_EQ(x, f1b.Uniform());
  EXPECT_NE(x, f2.Uniform());
}

}  // namespace
}  // namespace semroad
