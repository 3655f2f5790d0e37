#include "core/geometry/geodesy.h"

#include <gtest/gtest.h>

namespace semroad {
namespace {

TEST(LocalEnu, OriginIsZeroAndRoundTripIsExact) {
  const LocalEnu enu({30.274, 120.155, 10.0});
  EXPECT_LT(enu.ToEnu(enu.origin()).norm(), 1e-9);
  const Eigen::Vector3d p(1234.5, -567.25, 42.0);
  const GeodeticPosition g = enu.ToGeodetic(p);
  EXPECT_LT((enu.ToEnu(g) - p).norm(), 1e-6);  // um: GeographicLib's round trip
  // North is +y: a point north of the origin has a larger latitude.
  EXPECT_GT(enu.ToGeodetic(Eigen::Vector3d(0, 1000, 0)).latitude_deg, 30.274);
  // 1 degree of latitude is about 110.8 km at 30 deg N.
  EXPECT_NEAR(enu.ToEnu({31.274, 120.155, 10.0}).y(), 110.8e3, 0.3e3);
}

TEST(LocalEnu, CopiesAreIndependent) {
  LocalEnu a({30.0, 120.0, 0.0});
  const LocalEnu b({10.0, 10.0, 0.0});
  a = b;
  EXPECT_EQ(a.origin().latitude_deg, 10.0);
  EXPECT_LT(a.ToEnu(b.origin()).norm(), 1e-9);
}

}  // namespace
}  // namespace semroad
