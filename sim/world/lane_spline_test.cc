// Lane splines (Sec. II-E) fitted to the world generator's lane contours, against the exact
// contours: the consensus initialization and refinement of core/mapping.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <tuple>

#include "core/geometry/ground_plane.h"
#include "core/mapping/spline_initialization.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/world_job.h"
#include "tests/test_support.h"

namespace semroad::sim {
namespace {

const World& ScenarioWorld(const std::string& name) {
  static std::map<std::string, World> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    const Scenario s = LoadScenario(testing::SourcePath("scenarios/" + name + ".yaml")).value();
    it = cache.emplace(name, GenerateWorld(s.world)).first;
  }
  return it->second;
}

// The two longest edge lines of each loop: curved (arcs, clothoids), on hills, with crossfall.
std::vector<const LaneMarking*> TestLanes() {
  std::vector<const LaneMarking*> lanes;
  for (const char* name : {"town_loop", "hills"}) {
    const World& w = ScenarioWorld(name);
    std::vector<const LaneMarking*> edges;
    for (const LaneMarking& m : w.lanes) {
      if (m.road_id == 0 && m.semantic_class == SemanticClass::kLaneSolid && !m.yellow)
        edges.push_back(&m);
    }
    std::sort(edges.begin(), edges.end(), [](auto* a, auto* b) {
      return a->s_end_m - a->s_begin_m > b->s_end_m - b->s_begin_m ||
             (a->s_end_m - a->s_begin_m == b->s_end_m - b->s_begin_m &&
              a->instance_id < b->instance_id);
    });
    lanes.insert(lanes.end(), edges.begin(), edges.begin() + 2);
  }
  return lanes;
}

double PolylineLength(const std::vector<Eigen::Vector3d>& line) {
  double length = 0.0;
  for (size_t i = 1; i < line.size(); ++i) length += (line[i] - line[i - 1]).norm();
  return length;
}

// RMS distance from the true contour (its 0.5 m samples) to the spline, over the part that was
// observed (a data point within 1 m) and that the spline covers; `coverage` receives that
// part's share of the observed contour.
double RmsAgainstTruth(const CatmullRomSpline& spline,
                       const std::vector<Eigen::Vector3d>& contour,
                       const std::vector<Eigen::Vector3d>& data,
                       double* coverage) {
  std::set<std::tuple<int, int, int>> cells;  // 1 m voxels holding data
  const auto voxel = [](const Eigen::Vector3d& p) {
    return std::tuple<int, int, int>(std::floor(p.x()), std::floor(p.y()), std::floor(p.z()));
  };
  for (const auto& q : data) cells.insert(voxel(q));
  const auto observed = [&](const Eigen::Vector3d& p) { return cells.count(voxel(p)) > 0; };
  double sum2 = 0.0;
  int n = 0, total = 0;
  for (const Eigen::Vector3d& p : contour) {
    if (!observed(p)) continue;
    ++total;
    const CurveClosestPoint c = spline.ClosestPoint(p);
    if (c.t <= spline.t_min() + 1e-9 || c.t >= spline.t_max() - 1e-9) continue;  // beyond an end
    sum2 += c.distance_m * c.distance_m;
    ++n;
  }
  *coverage = static_cast<double>(n) / total;
  return std::sqrt(sum2 / std::max(n, 1));
}

struct FitResult {
  double rms_m = 0, coverage = 0, length_m = 0;
  bool converged = false;
};

FitResult FitAndMeasure(const std::vector<Eigen::Vector3d>& points,
                        const std::vector<Eigen::Vector3d>& truth,
                        const SplineFitOptions& options) {
  SplineFitSummary summary;
  const std::optional<CatmullRomSpline> spline = FitSpline(points, options, &summary);
  SEMROAD_CHECK(spline.has_value()) << "no spline";
  FitResult r;
  r.rms_m = RmsAgainstTruth(*spline, truth, points, &r.coverage);
  r.length_m = PolylineLength(truth);
  r.converged = summary.converged;
  std::printf(
      "  fit: %d points, %d sequences, %d control points, %d iterations, inliers %.3f, rms %.4f m, "
      "coverage %.3f\n",
      summary.points, summary.sequences, summary.control_points, summary.refine_iterations,
      summary.inlier_fraction, r.rms_m, r.coverage);
  return r;
}

TEST(LaneSpline, NoiseFreeContoursFitWithinOneCentimetre) {
  double total_m = 0.0;
  for (const LaneMarking* m : TestLanes()) {
    // Every other 0.5 m sample of the left contour: 1 m spacing.
    std::vector<Eigen::Vector3d> points;
    for (size_t i = 0; i < m->left_contour.size(); i += 2) points.push_back(m->left_contour[i]);
    const FitResult r = FitAndMeasure(points, m->left_contour, SplineFitOptions{});
    EXPECT_LT(r.rms_m, 0.01) << "lane " << m->instance_id;     // the 1 cm
    EXPECT_GT(r.coverage, 0.98) << "lane " << m->instance_id;  // reaches the lane's ends
    EXPECT_TRUE(r.converged) << "lane " << m->instance_id;
    total_m += r.length_m;
  }
  EXPECT_GT(total_m, 500.0);
}

// Points as the mapping will make them: pixels of the contour seen from the drive's camera, with
// 0.5 px of noise, back to 3D through the true ground plane at each point.
std::vector<Eigen::Vector3d> BackProjectedPoints(const LaneMarking& m,
                                                 double pixel_sigma,
                                                 Random& random) {
  const sensors::Rig rig = sensors::DefaultRig();
  const PinholeRadtanCamera camera = rig.camera.Scaled(0.5);  // 640x400, as the scenarios
  const World* world = nullptr;
  for (const char* name : {"town_loop", "hills"}) {
    for (const LaneMarking& l : ScenarioWorld(name).lanes) {
      if (&l == &m) world = &ScenarioWorld(name);
    }
  }
  const Road& road = world->road(m.road_id);
  // Drive the near lane along the marking, one camera frame every 2 m.
  RouteOptions route;
  route.name = "along";
  route.road = road.name;
  route.forward = m.lateral_m < 0;
  route.lane = road.lanes_forward - 1;
  route.start_s_m = route.forward ? m.s_begin_m : road.WrapS(m.s_end_m);
  route.length_m = m.s_end_m - m.s_begin_m - 1.0;
  const RoutePath path = LayRoute(*world, route).value();
  std::vector<Eigen::Vector3d> points;
  for (size_t f = 0; f < path.points.size(); f += 2) {
    const size_t next = std::min(f + 1, path.points.size() - 1), prev = next - 1;
    SE3 T_world_body = SE3::Identity();
    const Eigen::Vector3d x = (path.points[next] - path.points[prev]).normalized();
    const Eigen::Vector3d y = path.normals[f].cross(x).normalized();
    T_world_body.linear() << x, y, x.cross(y);
    T_world_body.translation() = path.points[f];
    const SE3 T_world_cam = T_world_body * rig.T_body_cam;
    const SE3 T_cam_world = Inverse(T_world_cam);
    for (size_t i = 0; i < m.left_contour.size(); i += 2) {
      const Eigen::Vector3d& p = m.left_contour[i];
      const Eigen::Vector3d p_cam = T_cam_world * p;
      if (p_cam.z() < 4.0 || p_cam.z() > 25.0) continue;  // what a detector resolves at 640x400
      const auto pixel = camera.Project(p_cam);
      if (!pixel || !camera.InImage(*pixel)) continue;
      const Eigen::Vector2d noisy =
          *pixel + Eigen::Vector2d(random.Gaussian(pixel_sigma), random.Gaussian(pixel_sigma));
      // The true ground plane at the point, in the camera frame (Eq. 1).
      const Eigen::Vector3d n_cam =
          T_cam_world.linear() *
          road.surface.Normal(road.WrapS(m.s_begin_m + 0.5 * i), m.lateral_m);
      const GroundPlane plane = GroundPlane::FromNormalPoint(n_cam, p_cam);
      const Eigen::Vector3d ray = camera.Unproject(noisy);
      const std::optional<double> depth = plane.IntersectRay(Eigen::Vector3d::Zero(), ray);
      if (depth) points.push_back(T_world_cam * (*depth * ray));
    }
  }
  return points;
}

TEST(LaneSpline, BackProjectedNoisyPixelsFitWithinThreeCentimetres) {
  double total_m = 0.0;
  Random random(17);
  for (const LaneMarking* m : TestLanes()) {
    const std::vector<Eigen::Vector3d> points = BackProjectedPoints(*m, 0.5, random);
    const FitResult r = FitAndMeasure(points, m->left_contour, SplineFitOptions{});
    EXPECT_LT(r.rms_m, 0.03) << "lane " << m->instance_id << " from " << points.size() << " points";
    EXPECT_GT(r.coverage, 0.95) << "lane " << m->instance_id;
    EXPECT_TRUE(r.converged) << "lane " << m->instance_id;
    total_m += r.length_m;
  }
  EXPECT_GT(total_m, 500.0);
}

TEST(LaneSpline, TenPercentOutliersLeaveTheFitWithinFiveCentimetres) {
  Random random(23);
  for (const LaneMarking* m : TestLanes()) {
    std::vector<Eigen::Vector3d> points = BackProjectedPoints(*m, 0.5, random);
    const size_t inliers = points.size();
    // 10 % of the points 1-5 m off the lane, sideways on the road surface.
    for (size_t i = 0; i < inliers / 9; ++i) {
      const Eigen::Vector3d& p = points[random.UniformInt(0, static_cast<int>(inliers) - 1)];
      const double angle = random.Uniform(0, 2 * M_PI);
      points.push_back(p + random.Uniform(1.0, 5.0) *
                               Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0));
    }
    const FitResult r = FitAndMeasure(points, m->left_contour, SplineFitOptions{});
    EXPECT_LT(r.rms_m, 0.05) << "lane " << m->instance_id;
    EXPECT_GT(r.coverage, 0.95) << "lane " << m->instance_id;
  }
}

}  // namespace
}  // namespace semroad::sim
