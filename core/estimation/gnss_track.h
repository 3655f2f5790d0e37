#pragma once

// The GNSS fixes of a drive in the local ENU frame, and the antenna's velocity and acceleration
// from them: a least-squares parabola through the fixes around a time.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/io/dataset.h"

namespace semroad {

struct GnssTrackOptions {
  double window_s = 2.0;     // fixes within +-half of it enter the fit...
  int min_fixes = 5;         // ...and the window grows to hold this many (1 Hz receivers)...
  double max_reach_s = 3.0;  // ...up to this far from the time asked for
  std::string Check() const;
};

/// The antenna's motion at one time, from the fit.
struct GnssMotion {
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();  // m, ENU
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();  // m/s
  Eigen::Vector3d a_world = Eigen::Vector3d::Zero();  // m/s^2
};

/// A fix in the ENU frame.
struct EnuFix {
  int64_t t_ns = 0;
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance_m2 = Eigen::Matrix3d::Identity();
  FixType fix = FixType::kFixed;
};

class GnssTrack {
 public:
  /// Keeps the fixes that carry a position (fix type other than none).
  GnssTrack(const Dataset& dataset, const GnssTrackOptions& options = {});

  const std::vector<EnuFix>& fixes() const { return fixes_; }
  /// Fails when fewer than min_fixes lie within max_reach_s of t.
  Result<GnssMotion> MotionAt(int64_t t_ns) const;

 private:
  GnssTrackOptions options_;
  std::vector<EnuFix> fixes_;
};

}  // namespace semroad
