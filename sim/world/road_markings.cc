// Road surfaces, terrain, painted lines and ground signs.

#include <algorithm>
#include <cmath>

#include "core/common/check.h"
#include "sim/world/generator_internal.h"
#include "sim/world/keypoints.h"

namespace semroad::sim::internal {
namespace {

constexpr double kSurfaceStepM = 1.0;
constexpr double kTerrainWidthM = 40.0;
constexpr double kTerrainDropM = 0.05;  // below the road, so roads win where they overlap
constexpr double kCentreGapM = 0.15;    // between the two lines of a double centre line
// Ground-sign layout before a stop line, along travel (metres).
constexpr double kCrosswalkStartM = 1.9;  // from the stop line's near edge
constexpr double kArrowTipsM[2] = {-6.0, -35.0};
constexpr double kDiamondNearM = -63.0;
// The painted lines stop this far beyond a junction box (stop line and crosswalk lie there).
constexpr double kMarkingGapM = 6.9;

// Arc lengths from begin to end in steps of at most step_m, the end included.
std::vector<double> Steps(double begin, double end, double step_m) {
  const int n = std::max(1, static_cast<int>(std::ceil((end - begin) / step_m - 1e-9)));
  std::vector<double> s(n + 1);
  for (int i = 0; i <= n; ++i) s[i] = begin + (end - begin) * i / n;
  return s;
}

Eigen::Vector3d PaintPoint(const Road& road, double s, double l) {
  const double ws = road.WrapS(s);
  return road.surface.Point(ws, l) + kPaintLiftM * road.surface.Normal(ws, l);
}

// A strip over [s_begin, s_end] x [l_right, l_left] following the surface, `across` quads wide,
// lifted by kPaintLiftM along the normal when it is paint.
void AddStrip(const Road& road,
              double s_begin,
              double s_end,
              double l_right,
              double l_left,
              double step_m,
              bool paint,
              Mesh* mesh,
              int across = 1) {
  const std::vector<double> s = Steps(s_begin, s_end, step_m);
  const uint32_t first = static_cast<uint32_t>(mesh->positions.size());
  const uint32_t row = static_cast<uint32_t>(across + 1);
  for (double si : s) {
    const double ws = road.WrapS(si);
    for (int k = 0; k <= across; ++k) {
      const double l = l_right + (l_left - l_right) * k / across;
      const Eigen::Vector3d n = road.surface.Normal(ws, l);
      mesh->positions.push_back(road.surface.Point(ws, l) + (paint ? kPaintLiftM : 0.0) * n);
      mesh->normals.push_back(n.cast<float>());
    }
  }
  for (uint32_t i = 0; i + 1 < s.size(); ++i) {
    for (uint32_t k = 0; k < row - 1; ++k) {
      const uint32_t a = first + i * row + k;  // (s_i, l_k); a + 1 is one step left
      mesh->indices.insert(mesh->indices.end(), {a, a + row, a + row + 1, a, a + row + 1, a + 1});
    }
  }
}

struct LineSpec {
  double lateral_m;
  bool dashed;
  bool yellow;
};

std::vector<LineSpec> LinesOf(const Road& road, double paint_width_m) {
  std::vector<LineSpec> lines;
  const double w = road.lane_width_m;
  if (road.lanes_forward > 0 && road.lanes_backward > 0) {
    const double offset = 0.5 * (kCentreGapM + paint_width_m);
    lines.push_back({-offset, false, true});
    lines.push_back({offset, false, true});
  }
  for (int k = 1; k < road.lanes_forward; ++k) lines.push_back({-k * w, true, false});
  for (int k = 1; k < road.lanes_backward; ++k) lines.push_back({k * w, true, false});
  lines.push_back({-road.lanes_forward * w, false, false});
  lines.push_back({road.lanes_backward * w, false, false});
  return lines;
}

// Arc length along a line at constant l, tabulated over s, to place dashes by their true length.
class LineArcLength {
 public:
  LineArcLength(const Road& road, double s_begin, double s_end, double l) {
    s_ = Steps(s_begin, s_end, 0.25);
    lambda_.push_back(0.0);
    Eigen::Vector3d prev = road.surface.Point(road.WrapS(s_[0]), l);
    for (size_t i = 1; i < s_.size(); ++i) {
      const Eigen::Vector3d p = road.surface.Point(road.WrapS(s_[i]), l);
      lambda_.push_back(lambda_.back() + (p - prev).norm());
      prev = p;
    }
  }
  double total() const { return lambda_.back(); }
  double SAt(double lambda) const {
    const auto it = std::lower_bound(lambda_.begin(), lambda_.end(), lambda);
    const size_t i = std::clamp<size_t>(it - lambda_.begin(), 1, lambda_.size() - 1);
    const double f = (lambda - lambda_[i - 1]) / (lambda_[i] - lambda_[i - 1]);
    return s_[i - 1] + f * (s_[i] - s_[i - 1]);
  }

 private:
  std::vector<double> s_, lambda_;
};

LaneMarking MakeLine(const Road& road,
                     const LineSpec& spec,
                     double s_begin,
                     double s_end,
                     const WorldOptions& options) {
  LaneMarking m;
  m.semantic_class = spec.dashed ? SemanticClass::kLaneDashed : SemanticClass::kLaneSolid;
  m.road_id = road.id;
  m.yellow = spec.yellow;
  m.lateral_m = spec.lateral_m;
  m.width_m = options.PaintWidth();
  m.s_begin_m = s_begin;
  m.s_end_m = s_end;
  const double half = 0.5 * m.width_m;
  for (double s : Steps(s_begin, s_end, kContourStepM)) {
    m.left_contour.push_back(PaintPoint(road, s, spec.lateral_m + half));
    m.right_contour.push_back(PaintPoint(road, s, spec.lateral_m - half));
  }
  if (!spec.dashed) {
    AddStrip(road, s_begin, s_end, spec.lateral_m - half, spec.lateral_m + half, kSurfaceStepM,
             true, &m.mesh);
    return m;
  }
  const LineArcLength arc(road, s_begin, s_end, spec.lateral_m);
  const double period = options.DashLength() + options.GapLength();
  // Centre the pattern in the interval so both ends get a partial gap.
  const int count = static_cast<int>((arc.total() + options.GapLength()) / period);
  const double offset = 0.5 * (arc.total() - (count * period - options.GapLength()));
  for (int k = 0; k < count; ++k) {
    const double a = arc.SAt(offset + k * period);
    const double b = arc.SAt(offset + k * period + options.DashLength());
    m.dash_s_m.push_back({a, b});
    m.dash_corners.push_back(
        {PaintPoint(road, a, spec.lateral_m + half), PaintPoint(road, a, spec.lateral_m - half),
         PaintPoint(road, b, spec.lateral_m - half), PaintPoint(road, b, spec.lateral_m + half)});
    AddStrip(road, a, b, spec.lateral_m - half, spec.lateral_m + half, 0.5, true, &m.mesh);
  }
  return m;
}

// Places ground signs in the frame of an approach: x along travel from the stop line's near
// edge, y to the driver's left from the reference line.
struct Approach {
  const Road* road;
  double s_stop_m;
  int direction;  // +1 travelling +s, -1 travelling -s
  int lanes;
  int opposite_lanes;
  int index;  // counts approaches, to vary arrow types
  Eigen::Vector3d Point(const Eigen::Vector2d& xy) const {
    return PaintPoint(*road, s_stop_m + direction * xy.x(), direction * xy.y());
  }
};

Entity MakeGroundSign(const Approach& a,
                      SemanticClass cls,
                      const std::vector<std::vector<Eigen::Vector2d>>& pieces,
                      const std::vector<Eigen::Vector2d>& keypoints,
                      const Eigen::Vector2d& origin) {
  Entity e;
  e.semantic_class = cls;
  e.road_id = a.road->id;
  for (const auto& piece : pieces) {
    std::vector<Eigen::Vector3d> polygon;
    for (const auto& p : piece) polygon.push_back(a.Point(origin + p));
    e.mesh.AddConvexPolygon(polygon);
  }
  for (size_t i = 0; i < keypoints.size(); ++i) {
    e.keypoints.push_back({static_cast<int>(i), a.Point(origin + keypoints[i])});
  }
  return e;
}

std::vector<Entity> ApproachSigns(const Approach& a,
                                  const WorldOptions& options,
                                  const std::vector<std::pair<double, double>>& free) {
  std::vector<Entity> out;
  const double w = a.road->lane_width_m;
  const double right = -a.lanes * w + 0.5 * options.PaintWidth() + 0.05;
  const double left = -0.5 * kCentreGapM - options.PaintWidth() - 0.05;
  const auto rect = [](double x0, double x1, double y0, double y1) {
    return std::vector<Eigen::Vector2d>{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  };
  // Keep a sign only when its whole extent along the road is free of junction boxes.
  const auto is_free = [&](double x0, double x1) {
    const double s0 = a.s_stop_m + a.direction * x0, s1 = a.s_stop_m + a.direction * x1;
    const double lo = std::min(s0, s1), hi = std::max(s0, s1);
    const double length = a.road->length_m();
    for (const auto& f : free) {
      for (double shift : {0.0, length, -length}) {
        if (!a.road->closed && shift != 0.0) continue;
        if (lo >= f.first + shift && hi <= f.second + shift) return true;
      }
    }
    return false;
  };

  const auto stop = rect(0, kStopLineDepthM, right, left);
  out.push_back(MakeGroundSign(a, SemanticClass::kStopLine, {stop}, stop, Eigen::Vector2d::Zero()));

  Entity crosswalk;
  crosswalk.semantic_class = SemanticClass::kCrosswalk;
  crosswalk.road_id = a.road->id;
  const double y_right = -a.lanes * w + 0.1, y_left = a.opposite_lanes * w - 0.1;
  const double x0 = kCrosswalkStartM, x1 = kCrosswalkStartM + kCrosswalkDepthM;
  const int stripes =
      static_cast<int>((y_left - y_right + kStripeGapM) / (kStripeWidthM + kStripeGapM));
  const double used = stripes * (kStripeWidthM + kStripeGapM) - kStripeGapM;
  const double y_start = y_right + 0.5 * ((y_left - y_right) - used);
  for (int k = 0; k < stripes; ++k) {
    const double y0 = y_start + k * (kStripeWidthM + kStripeGapM);
    std::vector<Eigen::Vector3d> polygon;
    for (const auto& p : rect(x0, x1, y0, y0 + kStripeWidthM)) polygon.push_back(a.Point(p));
    crosswalk.mesh.AddConvexPolygon(polygon);
  }
  const auto outline = rect(x0, x1, y_start, y_start + used);
  for (size_t i = 0; i < outline.size(); ++i) {
    crosswalk.keypoints.push_back({static_cast<int>(i), a.Point(outline[i])});
  }
  out.push_back(std::move(crosswalk));

  const double arrow_length =
      options.design_speed_kmh >= 60.0 ? kLongArrowLengthM : kShortArrowLengthM;
  for (int lane = 0; lane < a.lanes; ++lane) {
    const double y = -(lane + 0.5) * w;
    SemanticClass cls = SemanticClass::kArrowStraight;
    if (a.lanes >= 2 && lane == 0) cls = SemanticClass::kArrowLeft;
    if (a.lanes >= 2 && lane == a.lanes - 1 && (a.lanes >= 3 || a.index % 2 == 1)) {
      cls = SemanticClass::kArrowRight;
    }
    const GroundSignShape shape =
        cls == SemanticClass::kArrowStraight
            ? StraightArrowShape(arrow_length)
            : TurnArrowShape(arrow_length, cls == SemanticClass::kArrowLeft);
    for (double tip : kArrowTipsM) {
      if (!is_free(tip - arrow_length, tip)) continue;
      out.push_back(MakeGroundSign(a, cls, shape.pieces, shape.keypoints,
                                   Eigen::Vector2d(tip - arrow_length, y)));
    }
    if (is_free(kDiamondNearM, kDiamondNearM + kDiamondLengthM)) {
      const GroundSignShape diamond = DiamondShape(kDiamondLengthM, kDiamondWidthM);
      out.push_back(MakeGroundSign(a, SemanticClass::kDiamond, diamond.pieces, diamond.keypoints,
                                   Eigen::Vector2d(kDiamondNearM, y)));
    }
  }
  return out;
}

}  // namespace

void BuildSurfaces(World* world, int* next_id) {
  for (const Road& road : world->roads) {
    Entity surface;
    surface.instance_id = (*next_id)++;
    surface.semantic_class = SemanticClass::kRoad;
    surface.road_id = road.id;
    surface.subtype = road.name;
    const double hw = road.HalfWidth();
    // About 1 m quads: the surface's crossfall and grade change along s, so wide quads would
    // leave paint in or millimetres above their chords.
    AddStrip(road, 0.0, road.length_m(), -hw, hw, kSurfaceStepM, false, &surface.mesh,
             static_cast<int>(std::ceil(2.0 * hw)));
    world->entities.push_back(std::move(surface));

    for (int side : {-1, 1}) {
      Entity terrain;
      terrain.instance_id = (*next_id)++;
      terrain.semantic_class = SemanticClass::kTerrain;
      terrain.road_id = road.id;
      const std::vector<double> s = Steps(0.0, road.length_m(), 2.0 * kSurfaceStepM);
      for (double si : s) {
        const PlanPose pose = road.surface.plan.Evaluate(si);
        const Eigen::Vector3d edge = road.surface.Point(si, side * hw);
        for (double reach : {0.0, kTerrainWidthM}) {
          const Eigen::Vector2d xy = edge.head<2>() + side * reach * pose.Left();
          terrain.mesh.positions.emplace_back(xy.x(), xy.y(), edge.z() - kTerrainDropM);
          terrain.mesh.normals.emplace_back(0.f, 0.f, 1.f);
        }
      }
      for (uint32_t i = 0; i + 1 < s.size(); ++i) {
        const uint32_t a = 2 * i;  // a: at the road edge, a + 1: far out
        if (side > 0)
          terrain.mesh.indices.insert(terrain.mesh.indices.end(),
                                      {a, a + 2, a + 3, a, a + 3, a + 1});
        else
          terrain.mesh.indices.insert(terrain.mesh.indices.end(),
                                      {a, a + 1, a + 3, a, a + 3, a + 2});
      }
      world->entities.push_back(std::move(terrain));
    }
  }
}

void BuildMarkings(World* world, int* next_id) {
  const WorldOptions& options = world->options;
  int approach_index = 0;
  for (const Road& road : world->roads) {
    const auto intervals = FreeIntervals(*world, road.id, kMarkingGapM - 1.0);
    for (const LineSpec& spec : LinesOf(road, options.PaintWidth())) {
      for (const auto& [begin, end] : intervals) {
        if (end - begin < 5.0) continue;
        LaneMarking m = MakeLine(road, spec, begin, end, options);
        m.instance_id = (*next_id)++;
        world->lanes.push_back(std::move(m));
      }
    }
    // Ground signs on every approach to every junction of this road.
    const auto free = FreeIntervals(*world, road.id, kMarkingGapM);
    for (const Junction& j : world->junctions) {
      if (j.road_a != road.id && j.road_b != road.id) continue;
      const double s_j = j.road_a == road.id ? j.s_a_m : j.s_b_m;
      const double half = j.road_a == road.id ? j.half_length_a_m : j.half_length_b_m;
      for (int direction : {1, -1}) {
        const int lanes = direction > 0 ? road.lanes_forward : road.lanes_backward;
        if (lanes == 0) continue;
        Approach a{&road,
                   s_j - direction * (half + kMarkingGapM),
                   direction,
                   lanes,
                   direction > 0 ? road.lanes_backward : road.lanes_forward,
                   approach_index++};
        if (!road.closed && (a.s_stop_m < 1.0 || a.s_stop_m > road.length_m() - 1.0)) continue;
        a.s_stop_m = road.WrapS(a.s_stop_m);
        for (Entity& e : ApproachSigns(a, options, free)) {
          e.instance_id = (*next_id)++;
          world->entities.push_back(std::move(e));
        }
        world->stops.push_back({road.id, direction > 0, a.s_stop_m});
      }
    }
  }
}

}  // namespace semroad::sim::internal
