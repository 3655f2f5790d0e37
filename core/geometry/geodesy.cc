#include "core/geometry/geodesy.h"

#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/NormalGravity.hpp>
#include <cmath>

namespace semroad {

struct LocalEnu::Impl {
  GeographicLib::LocalCartesian projection;
};

LocalEnu::LocalEnu(const GeodeticPosition& origin)
    : origin_(origin),
      impl_(new Impl{GeographicLib::LocalCartesian(
          origin.latitude_deg, origin.longitude_deg, origin.altitude_m)}) {}
LocalEnu::~LocalEnu() = default;
LocalEnu::LocalEnu(const LocalEnu& other) : LocalEnu(other.origin_) {}
LocalEnu& LocalEnu::operator=(const LocalEnu& other) {
  if (this != &other) {
    origin_ = other.origin_;
    impl_ = std::make_unique<Impl>(*other.impl_);
  }
  return *this;
}

Eigen::Vector3d LocalEnu::ToEnu(const GeodeticPosition& position) const {
  Eigen::Vector3d p;
  impl_->projection.Forward(position.latitude_deg, position.longitude_deg, position.altitude_m,
                            p.x(), p.y(), p.z());
  return p;
}

GeodeticPosition LocalEnu::ToGeodetic(const Eigen::Vector3d& p_enu) const {
  GeodeticPosition g;
  impl_->projection.Reverse(p_enu.x(), p_enu.y(), p_enu.z(), g.latitude_deg, g.longitude_deg,
                            g.altitude_m);
  return g;
}

double NormalGravityMagnitude(const GeodeticPosition& position) {
  double gamma_y = 0, gamma_z = 0;
  GeographicLib::NormalGravity::WGS84().Gravity(position.latitude_deg, position.altitude_m, gamma_y,
                                                gamma_z);
  return std::hypot(gamma_y, gamma_z);
}

}  // namespace semroad
