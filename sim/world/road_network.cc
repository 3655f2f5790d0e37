// Roads and junctions of the generated world: a loop and straight cross streets.

#include <algorithm>
#include <cmath>

#include "core/common/check.h"
#include "sim/world/generator_internal.h"

namespace semroad::sim::internal {
namespace {

// A symmetric corner turning by `turn_rad`: clothoid 0 -> 1/R, arc, clothoid 1/R -> 0.
std::vector<PlanPrimitive> CornerPrimitives(double turn_rad, double radius_m, double clothoid_m) {
  const double kappa = 1.0 / radius_m;
  // The two clothoids turn by kappa * clothoid_m together; keep at least 20 % for the arc.
  clothoid_m = std::min(clothoid_m, 0.8 * turn_rad / kappa);
  const double arc_m = (turn_rad - kappa * clothoid_m) / kappa;
  return {PlanPrimitive::Clothoid(clothoid_m, 0.0, kappa), PlanPrimitive::Arc(arc_m, kappa),
          PlanPrimitive::Clothoid(clothoid_m, kappa, 0.0)};
}

// Distance from a corner's start to the intersection of its entry and exit tangents.
double TangentLength(const std::vector<PlanPrimitive>& corner, double turn_rad) {
  const ReferenceLine line(Eigen::Vector2d::Zero(), 0.0, corner);
  const Eigen::Vector2d end = line.Evaluate(line.length_m()).position_m;
  return end.y() / std::sin(turn_rad);
}

double WrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

Road MakeLoop(const WorldOptions& o, Random& random) {
  std::vector<Eigen::Vector2d> v = {{-o.loop_width_m / 2, -o.loop_height_m / 2},
                                    {o.loop_width_m / 2, -o.loop_height_m / 2},
                                    {o.loop_width_m / 2, o.loop_height_m / 2},
                                    {-o.loop_width_m / 2, o.loop_height_m / 2}};
  for (auto& p : v) {
    p += Eigen::Vector2d(random.Uniform(-1, 1), random.Uniform(-1, 1)) * o.corner_jitter_m;
  }
  const int n = static_cast<int>(v.size());
  std::vector<std::vector<PlanPrimitive>> corners(n);
  std::vector<double> tangent(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d in = v[i] - v[(i + n - 1) % n];
    const Eigen::Vector2d out = v[(i + 1) % n] - v[i];
    const double turn = WrapAngle(std::atan2(out.y(), out.x()) - std::atan2(in.y(), in.x()));
    SEMROAD_CHECK(turn > 0.1) << "loop corner " << i << " turns by " << turn << " rad";
    corners[i] = CornerPrimitives(turn, o.corner_radius_m, o.corner_clothoid_m);
    tangent[i] = TangentLength(corners[i], turn);
  }
  // Edge i runs from corner i to corner i + 1; its straight part is what the corners leave.
  std::vector<double> straight(n);
  for (int i = 0; i < n; ++i) {
    straight[i] = (v[(i + 1) % n] - v[i]).norm() - tangent[i] - tangent[(i + 1) % n];
    SEMROAD_CHECK(straight[i] > 50.0)
        << "loop edge " << i << " leaves only " << straight[i]
        << " m of straight road: make the loop larger or the corner radius smaller";
  }
  // Start a quarter into edge 0's straight, away from junctions at the edges' middles.
  const Eigen::Vector2d dir0 = (v[1] - v[0]).normalized();
  const double first = 0.25 * straight[0];
  std::vector<PlanPrimitive> primitives = {PlanPrimitive::Straight(straight[0] - first)};
  for (int k = 1; k <= n; ++k) {
    const int i = k % n;
    primitives.insert(primitives.end(), corners[i].begin(), corners[i].end());
    primitives.push_back(PlanPrimitive::Straight(i == 0 ? first : straight[i]));
  }
  Road road;
  road.name = "loop";
  road.closed = true;
  road.lanes_forward = road.lanes_backward = o.lanes_per_direction;
  road.lane_width_m = o.lane_width_m;
  road.surface.plan =
      ReferenceLine(v[0] + dir0 * (tangent[0] + first), std::atan2(dir0.y(), dir0.x()), primitives);
  return road;
}

// Straight streets through the middles of opposite loop edges (straight parts), extended beyond.
std::vector<Road> MakeCrossStreets(const WorldOptions& o, const Road& loop) {
  std::vector<Road> streets;
  const ReferenceLine& plan = loop.surface.plan;
  // Primitive 0 is the rest of edge 0; the straights of edges 1, 2, 3 are primitives 4, 8, 12,
  // and primitive 16 is the first part of edge 0.
  const auto mid = [&](int primitive) {
    return plan
        .Evaluate(plan.PrimitiveStart(primitive) + 0.5 * plan.primitives()[primitive].length_m)
        .position_m;
  };
  // Edge 0's straight is split by s = 0: primitive 16 then primitive 0.
  const Eigen::Vector2d edge0_mid =
      plan.Evaluate(0.5 * (plan.primitives()[0].length_m - plan.primitives()[16].length_m))
          .position_m;
  const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> ends = {{edge0_mid, mid(8)},
                                                                         {mid(4), mid(12)}};
  for (int k = 0; k < o.cross_streets; ++k) {
    const Eigen::Vector2d a = ends[k].first, b = ends[k].second;
    const Eigen::Vector2d dir = (b - a).normalized();
    Road road;
    road.name = "cross_" + std::to_string(k);
    road.lanes_forward = road.lanes_backward = o.cross_lanes_per_direction;
    road.lane_width_m = o.lane_width_m;
    road.surface.plan =
        ReferenceLine(a - dir * o.cross_street_overhang_m, std::atan2(dir.y(), dir.x()),
                      {PlanPrimitive::Straight((b - a).norm() + 2 * o.cross_street_overhang_m)});
    streets.push_back(std::move(road));
  }
  return streets;
}

struct Crossing {
  double s_a, s_b;
  Eigen::Vector2d point;
};

// Crossings of two roads' reference lines, from 1 m polylines (exact on straights, where
// junctions are placed).
std::vector<Crossing> FindCrossings(const Road& a, const Road& b) {
  const auto sample = [](const Road& r, std::vector<double>* s, std::vector<Eigen::Vector2d>* p) {
    const int n = static_cast<int>(std::ceil(r.length_m()));
    for (int i = 0; i <= n; ++i) {
      s->push_back(r.length_m() * i / n);
      p->push_back(r.surface.plan.Evaluate(s->back()).position_m);
    }
  };
  std::vector<double> sa, sb;
  std::vector<Eigen::Vector2d> pa, pb;
  sample(a, &sa, &pa);
  sample(b, &sb, &pb);
  Eigen::AlignedBox2d box_b;
  for (const auto& p : pb) box_b.extend(p);
  std::vector<Crossing> out;
  for (size_t i = 0; i + 1 < pa.size(); ++i) {
    if (box_b.exteriorDistance(pa[i]) > 2.0) continue;
    const Eigen::Vector2d d1 = pa[i + 1] - pa[i];
    for (size_t j = 0; j + 1 < pb.size(); ++j) {
      const Eigen::Vector2d d2 = pb[j + 1] - pb[j];
      const double denom = d1.x() * d2.y() - d1.y() * d2.x();
      if (std::abs(denom) < 1e-12) continue;
      const Eigen::Vector2d w = pb[j] - pa[i];
      const double t = (w.x() * d2.y() - w.y() * d2.x()) / denom;
      const double u = (w.x() * d1.y() - w.y() * d1.x()) / denom;
      if (t < 0 || t >= 1 || u < 0 || u >= 1) continue;
      out.push_back(
          {sa[i] + t * (sa[i + 1] - sa[i]), sb[j] + u * (sb[j + 1] - sb[j]), pa[i] + t * d1});
    }
  }
  return out;
}

// Hills or dips with net zero rise, placed in the loop's junction-free stretches.
SmoothStepProfile MakeGradeProfile(const WorldOptions& o,
                                   const World& world,
                                   const Road& road,
                                   Random& random) {
  std::vector<SmoothStepProfile::Step> steps;
  if (o.hills == 0 || o.max_grade == 0.0) return SmoothStepProfile(0.0);
  // Profiles live on [0, length]: split stretches that wrap around a closed road's start.
  std::vector<std::pair<double, double>> free;
  for (const auto& [begin, end] : FreeIntervals(world, road.id, 40.0)) {
    if (end <= road.length_m()) {
      free.push_back({begin, end});
    } else {
      free.push_back({begin, road.length_m()});
      free.push_back({0.0, end - road.length_m()});
    }
  }
  for (int h = 0; h < o.hills; ++h) {
    // The longest free stretch that is left.
    auto best = std::max_element(free.begin(), free.end(), [](const auto& x, const auto& y) {
      return x.second - x.first < y.second - y.first;
    });
    if (best == free.end()) break;
    const double lv = o.vertical_curve_m;
    const double available = best->second - best->first - 20.0;
    const double lc = std::min(random.Uniform(20.0, 60.0), 0.5 * (available - 4 * lv));
    if (lc < 0.0) break;
    const double length = 4 * lv + 2 * lc;
    const double start = best->first + 10.0 + random.Uniform(0.0, available - length);
    const double grade =
        (random.Bernoulli(0.5) ? 1.0 : -1.0) * o.max_grade * random.Uniform(0.7, 1.0);
    steps.push_back({start, lv, grade});
    steps.push_back({start + lv + lc, 2 * lv, -2 * grade});
    steps.push_back({start + 3 * lv + 2 * lc, lv, grade});
    // Split the used stretch; what is left on either side may take another hill.
    const std::pair<double, double> before{best->first, start}, after{start + length, best->second};
    *best = before;
    free.push_back(after);
  }
  std::sort(steps.begin(), steps.end(),
            [](const auto& x, const auto& y) { return x.start_m < y.start_m; });
  return SmoothStepProfile(0.0, steps);
}

// Superelevation through the loop's corners, tilted towards the inside of the turn.
SmoothStepProfile MakeCrossfallProfile(const WorldOptions& o, const Road& road) {
  std::vector<SmoothStepProfile::Step> steps;
  const ReferenceLine& plan = road.surface.plan;
  if (o.max_crossfall == 0.0) return SmoothStepProfile(0.0);
  for (size_t i = 0; i + 2 < plan.primitives().size(); ++i) {
    const PlanPrimitive& entry = plan.primitives()[i];
    if (!(entry.curvature_start_per_m == 0.0 && entry.curvature_end_per_m != 0.0)) continue;
    const PlanPrimitive& arc = plan.primitives()[i + 1];
    // Left turns (kappa > 0) lower the left side: z = ... + crossfall * l with crossfall < 0.
    const double c = (arc.curvature_start_per_m > 0 ? -1.0 : 1.0) * o.max_crossfall;
    const double s0 = plan.PrimitiveStart(static_cast<int>(i));
    steps.push_back({s0, entry.length_m, c});
    steps.push_back({s0 + entry.length_m + arc.length_m, plan.primitives()[i + 2].length_m, -c});
  }
  return SmoothStepProfile(0.0, steps);
}

}  // namespace

void BuildRoads(const WorldOptions& options, Random& random, World* world) {
  world->roads.push_back(MakeLoop(options, random));
  for (Road& street : MakeCrossStreets(options, world->roads[0]))
    world->roads.push_back(std::move(street));
  for (size_t i = 0; i < world->roads.size(); ++i) world->roads[i].id = static_cast<int>(i);

  for (size_t a = 0; a < world->roads.size(); ++a) {
    for (size_t b = a + 1; b < world->roads.size(); ++b) {
      const Road& ra = world->roads[a];
      const Road& rb = world->roads[b];
      for (const Crossing& c : FindCrossings(ra, rb)) {
        Junction j;
        j.id = static_cast<int>(world->junctions.size());
        j.road_a = ra.id;
        j.road_b = rb.id;
        j.s_a_m = c.s_a;
        j.s_b_m = c.s_b;
        const double angle = std::abs(WrapAngle(ra.surface.plan.Evaluate(c.s_a).heading_rad -
                                                rb.surface.plan.Evaluate(c.s_b).heading_rad));
        const double sin_angle = std::max(std::abs(std::sin(angle)), 0.3);
        const double cot_angle = std::abs(std::cos(angle)) / sin_angle;
        constexpr double kMarginM = 1.0;
        j.half_length_a_m = rb.HalfWidth() / sin_angle + ra.HalfWidth() * cot_angle + kMarginM;
        j.half_length_b_m = ra.HalfWidth() / sin_angle + rb.HalfWidth() * cot_angle + kMarginM;
        j.position_m = Eigen::Vector3d(c.point.x(), c.point.y(), 0.0);
        world->junctions.push_back(j);
      }
    }
  }
  // Only the loop gets hills and crossfall: junctions stay flat at z = 0, where roads meet.
  Road& loop = world->roads[0];
  loop.surface.grade = MakeGradeProfile(options, *world, loop, random);
  loop.surface.crossfall = MakeCrossfallProfile(options, loop);
}

std::vector<std::pair<double, double>> FreeIntervals(const World& world,
                                                     int road_id,
                                                     double margin_m) {
  const Road& road = world.road(road_id);
  std::vector<std::pair<double, double>> blocked;  // [begin, end] in s
  for (const Junction& j : world.junctions) {
    if (j.road_a == road_id)
      blocked.push_back(
          {j.s_a_m - j.half_length_a_m - margin_m, j.s_a_m + j.half_length_a_m + margin_m});
    if (j.road_b == road_id)
      blocked.push_back(
          {j.s_b_m - j.half_length_b_m - margin_m, j.s_b_m + j.half_length_b_m + margin_m});
  }
  std::sort(blocked.begin(), blocked.end());
  std::vector<std::pair<double, double>> free;
  const double length = road.length_m();
  if (blocked.empty()) return {{0.0, length}};
  if (road.closed) {
    // Between consecutive boxes, the last one wrapping around to the first.
    for (size_t i = 0; i < blocked.size(); ++i) {
      const double begin = blocked[i].second;
      const double end = i + 1 < blocked.size() ? blocked[i + 1].first : blocked[0].first + length;
      if (end > begin) free.push_back({begin, end});
    }
    return free;
  }
  double cursor = 0.0;
  for (const auto& b : blocked) {
    if (b.first > cursor) free.push_back({cursor, b.first});
    cursor = std::max(cursor, b.second);
  }
  if (cursor < length) free.push_back({cursor, length});
  return free;
}

}  // namespace semroad::sim::internal
