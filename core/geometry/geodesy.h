#pragma once

#include <Eigen/Core>
#include <memory>

namespace semroad {

/// A geodetic position: WGS84 latitude and longitude in degrees, ellipsoidal altitude in metres.
struct GeodeticPosition {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;
};

/// East-North-Up coordinates about an origin (GeographicLib::LocalCartesian). The world frame of
/// every map and trajectory of the project is the LocalEnu of its scenario's origin.
class LocalEnu {
 public:
  explicit LocalEnu(const GeodeticPosition& origin);
  ~LocalEnu();
  LocalEnu(const LocalEnu& other);
  LocalEnu& operator=(const LocalEnu& other);

  const GeodeticPosition& origin() const { return origin_; }
  Eigen::Vector3d ToEnu(const GeodeticPosition& position) const;
  GeodeticPosition ToGeodetic(const Eigen::Vector3d& p_enu) const;

 private:
  struct Impl;
  GeodeticPosition origin_;
  std::unique_ptr<Impl> impl_;
};

/// Magnitude of normal gravity (WGS84 ellipsoid, GeographicLib::NormalGravity) at a position,
/// m/s^2: 9.7913 at 30.27 N, 10 m.
double NormalGravityMagnitude(const GeodeticPosition& position);

}  // namespace semroad
