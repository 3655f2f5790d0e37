#include "sim/trajectory/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/scenario/scenario.h"
#include "sim/scenario/world_job.h"
#include "tests/test_support.h"

namespace semroad::sim {
namespace {

struct Drive {
  World world;
  RoutePath path;
  std::unique_ptr<Trajectory> trajectory;
  SpeedOptions speed;
};

const Drive& GetDrive(const std::string& scenario_name, const std::string& drive_name) {
  static std::map<std::string, Drive> cache;
  const std::string key = scenario_name + "/" + drive_name;
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const Result<Scenario> s =
      LoadScenario(testing::SourcePath("scenarios/" + scenario_name + ".yaml"));
  SEMROAD_CHECK(s.ok()) << s.error().message;
  Drive d;
  d.world = GenerateWorld(s->world);
  const DriveOptions& drive = *s->FindDrive(drive_name);
  d.path = LayRoute(d.world, *s->FindRoute(drive.route)).value();
  d.speed = drive.speed;
  d.trajectory = std::make_unique<Trajectory>(d.path, drive.speed);
  return cache.emplace(key, std::move(d)).first->second;
}

// |numeric - analytic| <= kRelTol * (|analytic| + floor): relative where the value is large,
// absolute (floor in the value's unit) near zero, where a relative error means nothing.
constexpr double kRelTol = 1e-6;
void ExpectClose(const Eigen::Vector3d& numeric,
                 const Eigen::Vector3d& analytic,
                 double floor,
                 const std::string& what,
                 double t) {
  EXPECT_LE((numeric - analytic).norm(), kRelTol * (analytic.norm() + floor))
      << what << " at t=" << t;
}

class TrajectoryTest : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(TrajectoryTest, NumericDerivativesMatchTheAnalyticOnes) {
  const Trajectory& tr = *GetDrive(GetParam().first, GetParam().second).trajectory;
  // Central differences with h = 1e-4 s: truncation ~h^2 * jerk ~ 1e-8, round-off ~1e-16 * 1e3 m
  // / h ~ 1e-9 m/s, both far below the tolerance; knots of the splines are stepped over (the
  // third derivative jumps there).
  constexpr double kH = 1e-4;
  for (double t = 0.37; t < tr.duration_s() - 0.5; t += 1.013) {
    if (std::abs(std::remainder(t, 0.5)) < 2 * kH) continue;  // a knot of the time spline
    const Eigen::Vector3d v_num =
        (tr.Pose(t + kH).translation() - tr.Pose(t - kH).translation()) / (2 * kH);
    ExpectClose(v_num, tr.VelocityWorld(t), 1.0, "velocity", t);
    const Eigen::Vector3d a_num = (tr.VelocityWorld(t + kH) - tr.VelocityWorld(t - kH)) / (2 * kH);
    ExpectClose(a_num, tr.AccelerationWorld(t), 1.0, "acceleration", t);
    const Eigen::Matrix3d dR = (tr.Pose(t + kH).linear() - tr.Pose(t - kH).linear()) / (2 * kH);
    const Eigen::Vector3d w_num = Vee(tr.Pose(t).linear().transpose() * dR);
    ExpectClose(w_num, tr.AngularVelocityBody(t), 0.1, "angular velocity", t);
  }
}

TEST_P(TrajectoryTest, IsContinuousAndFollowsTheLane) {
  const Drive& d = GetDrive(GetParam().first, GetParam().second);
  const Trajectory& tr = *d.trajectory;
  std::vector<Eigen::Vector2d> lane;
  for (const auto& p : d.path.points) lane.push_back(p.head<2>());
  constexpr double kDt = 0.01;
  SE3 previous = tr.Pose(0.0);
  Eigen::Vector3d previous_a = tr.AccelerationWorld(0.0);
  double max_speed = 0.0, max_accel_jump = 0.0, max_lane_offset = 0.0;
  for (double t = kDt; t <= tr.duration_s(); t += kDt) {
    const SE3 T = tr.Pose(t);
    // Rotation stays orthonormal; steps stay small (continuity at 10 ms).
    EXPECT_LT((T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-9);
    EXPECT_LT((T.translation() - previous.translation()).norm(),
              d.speed.cruise_speed_mps * kDt * 1.02);
    EXPECT_LT(RotationAngle(T.linear(), previous.linear()), 0.01);
    const Eigen::Vector3d a = tr.AccelerationWorld(t);
    max_accel_jump = std::max(max_accel_jump, (a - previous_a).norm());
    max_speed = std::max(max_speed, tr.VelocityWorld(t).norm());
    max_lane_offset =
        std::max(max_lane_offset, testing::PlanDistanceToPolyline(T.translation().head<2>(), lane));
    previous = T;
    previous_a = a;
  }
  EXPECT_LE(max_speed, d.speed.cruise_speed_mps * 1.01);
  EXPECT_GT(max_speed, 0.9 * d.speed.cruise_speed_mps);
  // C2: acceleration changes by at most jerk * dt between 10 ms samples (jerk < 5 m/s^3 here).
  EXPECT_LT(max_accel_jump, 5.0 * kDt);
  // The B-spline through 1 m samples of the lane centre deviates by kappa h^2 / 6: under 5 mm on
  // the roads' curves, more in the tight turns at junctions.
  double max_kappa = 0.0;
  for (double k : d.path.curvature_per_m) max_kappa = std::max(max_kappa, std::abs(k));
  EXPECT_LT(max_lane_offset, max_kappa * RoutePath::kStepM * RoutePath::kStepM / 6.0 + 0.002);
  // At rest at both ends.
  EXPECT_LT(tr.VelocityWorld(0.0).norm(), 1e-9);
  EXPECT_LT(tr.VelocityWorld(tr.duration_s()).norm(), 1e-9);
}

TEST_P(TrajectoryTest, StopsAtStopLinesAndKeepsTheBodyOnTheSurface) {
  const Drive& d = GetDrive(GetParam().first, GetParam().second);
  const Trajectory& tr = *d.trajectory;
  // For each stop line on the route, some time has the vehicle at rest within 0.5 m of it.
  for (double stop_m : d.path.stops_m) {
    bool stopped = false;
    for (double t = 0.0; t < tr.duration_s() && !stopped; t += 0.05) {
      stopped = std::abs(tr.Distance(t) - stop_m) < 0.5 && tr.VelocityWorld(t).norm() < 0.05;
    }
    EXPECT_TRUE(stopped) << "no stop at route distance " << stop_m;
  }
  // Body z follows the surface normal (pitch with grades, roll with crossfall): within 0.2 deg.
  for (double t = 0.0; t < tr.duration_s(); t += 2.0) {
    const double sigma = tr.Distance(t);
    const size_t i = std::min(d.path.normals.size() - 1,
                              static_cast<size_t>(std::lround(sigma / RoutePath::kStepM)));
    const double angle =
        std::acos(std::clamp(tr.Pose(t).linear().col(2).dot(d.path.normals[i]), -1.0, 1.0));
    EXPECT_LT(angle, 0.2 * M_PI / 180.0) << "t=" << t;
  }
  // Lateral acceleration stays near the curve limit.
  for (double t = 0.0; t < tr.duration_s(); t += 0.5) {
    const Eigen::Vector3d a_body = tr.Pose(t).linear().transpose() * tr.AccelerationWorld(t);
    EXPECT_LT(std::abs(a_body.y()), 1.25 * d.speed.max_lateral_accel_mps2) << "t=" << t;
  }
}

INSTANTIATE_TEST_SUITE_P(Drives,
                         TrajectoryTest,
                         ::testing::Values(std::make_pair("town_loop", "map_summer"),
                                           std::make_pair("town_loop", "loc_cross"),
                                           std::make_pair("town_loop", "loc_turns"),
                                           std::make_pair("hills", "loc_reverse")));

TEST(Route, RefusesWhatDoesNotFit) {
  const World world = GenerateWorld(WorldOptions{});
  RouteOptions r;
  r.name = "r";
  r.road = "nowhere";
  EXPECT_EQ(LayRoute(world, r).error().message, "route 'r': road: no road named 'nowhere'");
  r.road = "loop";
  r.lane = 3;
  EXPECT_NE(LayRoute(world, r).error().message.find("lane 3 does not exist"), std::string::npos);
  r.road = "cross_0";
  r.lane = 0;
  r.laps = 1;
  EXPECT_NE(LayRoute(world, r).error().message.find("not a loop"), std::string::npos);
  r.laps = 0;
  r.length_m = 1e5;
  EXPECT_NE(LayRoute(world, r).error().message.find("runs off the end"), std::string::npos);
  // Turns name a road that meets this one at a junction ahead.
  r.road = "loop";
  r.length_m = 20;
  r.turns = {{"nowhere", true, 0, 100}};
  EXPECT_EQ(LayRoute(world, r).error().message,
            "route 'r': turns[0].road: no road named 'nowhere'");
  r.turns = {{"loop", true, 0, 100}};
  EXPECT_NE(LayRoute(world, r).error().message.find("meets no junction with road 'loop'"),
            std::string::npos);
  r.turns = {{"cross_0", true, 0, 100}};
  EXPECT_TRUE(LayRoute(world, r).ok()) << LayRoute(world, r).error().message;
}

}  // namespace
}  // namespace semroad::sim
