#include "core/estimation/gnss_track.h"

#include <Eigen/QR>
#include <algorithm>
#include <sstream>

#include "core/common/check.h"
#include "core/geometry/geodesy.h"

namespace semroad {

std::string GnssTrackOptions::Check() const {
  if (!(window_s > 0.0)) return "window_s must be > 0";
  if (min_fixes < 3) return "min_fixes must be >= 3 (a parabola has three parameters)";
  if (!(max_reach_s >= 0.5 * window_s)) return "max_reach_s must be >= window_s / 2";
  return "";
}

GnssTrack::GnssTrack(const Dataset& dataset, const GnssTrackOptions& options) : options_(options) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  const LocalEnu enu(dataset.origin);
  for (const GnssMeasurement& g : dataset.gnss) {
    if (g.fix == FixType::kNone) continue;
    fixes_.push_back({g.t_ns, enu.ToEnu(g.position), g.covariance_enu_m2, g.fix});
  }
}

Result<GnssMotion> GnssTrack::MotionAt(int64_t t_ns) const {
  const auto time_less = [](const EnuFix& f, int64_t t) { return f.t_ns < t; };
  const auto less_time = [](int64_t t, const EnuFix& f) { return t < f.t_ns; };
  const int64_t half = static_cast<int64_t>(std::llround(0.5e9 * options_.window_s));
  size_t first =
      std::lower_bound(fixes_.begin(), fixes_.end(), t_ns - half, time_less) - fixes_.begin();
  size_t last =
      std::upper_bound(fixes_.begin(), fixes_.end(), t_ns + half, less_time) - fixes_.begin();
  const size_t min_fixes = static_cast<size_t>(options_.min_fixes);
  while (last - first < min_fixes && (first > 0 || last < fixes_.size())) {
    // Take the nearer of the two neighbours outside the window.
    const bool take_before = last == fixes_.size() || (first > 0 && t_ns - fixes_[first - 1].t_ns <=
                                                                        fixes_[last].t_ns - t_ns);
    take_before ? --first : ++last;
  }
  const double reach_s = last > first ? std::max(SecondsFromNs(t_ns - fixes_[first].t_ns),
                                                 SecondsFromNs(fixes_[last - 1].t_ns - t_ns))
                                      : 0.0;
  if (last - first < min_fixes || reach_s > options_.max_reach_s) {
    std::ostringstream why;
    why << "fewer than " << min_fixes << " GNSS fixes within " << options_.max_reach_s << " s of "
        << t_ns << " ns";
    return Error{why.str()};
  }
  Eigen::MatrixX3d design(last - first, 3);
  Eigen::MatrixX3d positions(last - first, 3);
  for (size_t i = first; i < last; ++i) {
    const double dt = SecondsFromNs(fixes_[i].t_ns - t_ns);
    design.row(i - first) << 1.0, dt, 0.5 * dt * dt;
    positions.row(i - first) = fixes_[i].p_world.transpose();
  }
  const Eigen::Matrix3d fit = design.colPivHouseholderQr().solve(positions);
  GnssMotion m;
  m.p_world = fit.row(0).transpose();
  m.v_world = fit.row(1).transpose();
  m.a_world = fit.row(2).transpose();
  return m;
}

}  // namespace semroad
