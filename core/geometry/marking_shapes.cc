#include "core/geometry/marking_shapes.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/check.h"

namespace semroad {
namespace {

constexpr double kStemWidthM = 0.22;
constexpr double kHeadWidthM = 0.65;
constexpr double kHeadLengthM = 1.3;

}  // namespace

GroundSignShape StraightArrowShape(double length_m) {
  const double sw = kStemWidthM / 2, hw = kHeadWidthM / 2, stem = length_m - kHeadLengthM;
  GroundSignShape shape;
  shape.keypoints = {{0, -sw},   {stem, -sw}, {stem, -hw}, {length_m, 0},
                     {stem, hw}, {stem, sw},  {0, sw}};
  shape.pieces = {{{0, -sw}, {stem, -sw}, {stem, sw}, {0, sw}},
                  {{stem, -hw}, {length_m, 0}, {stem, hw}}};
  return shape;
}

GroundSignShape TurnArrowShape(double length_m, bool left) {
  // A stem along x, then a bar towards the turn side ending in a head pointing that way.
  const double sw = kStemWidthM, stem = length_m - kHeadLengthM;
  const double bar = 0.9;          // bar reach beyond the stem, metres
  const double c = stem - sw / 2;  // bar centre line (x)
  const double hw = kHeadWidthM / 2, hl = 0.8;
  GroundSignShape shape;
  shape.keypoints = {{0, -sw / 2},     {stem, -sw / 2},     {stem, bar},
                     {c + hw, bar},    {c, bar + hl},       {c - hw, bar},
                     {stem - sw, bar}, {stem - sw, sw / 2}, {0, sw / 2}};
  shape.pieces = {{{0, -sw / 2}, {stem - sw, -sw / 2}, {stem - sw, sw / 2}, {0, sw / 2}},
                  {{stem - sw, -sw / 2}, {stem, -sw / 2}, {stem, bar}, {stem - sw, bar}},
                  {{c + hw, bar}, {c, bar + hl}, {c - hw, bar}}};
  if (!left) {
    for (auto& p : shape.keypoints) p.y() = -p.y();
    for (auto& piece : shape.pieces) {
      for (auto& p : piece) p.y() = -p.y();
      std::reverse(piece.begin(), piece.end());  // keep counter-clockwise
    }
  }
  return shape;
}

GroundSignShape DiamondShape(double length_m, double width_m) {
  GroundSignShape shape;
  shape.keypoints = {
      {0, 0}, {length_m / 2, -width_m / 2}, {length_m, 0}, {length_m / 2, width_m / 2}};
  shape.pieces = {shape.keypoints};
  return shape;
}

std::vector<Eigen::Vector2d> PanelOutline(const std::string& shape, double size_m) {
  const double r = size_m / 2;
  if (shape == "circle") return {{0, r}, {r, 0}, {0, -r}, {-r, 0}};
  if (shape == "triangle") {
    // Point up, centroid at the origin.
    const double h = size_m * std::sqrt(3.0) / 2;
    return {{0, 2 * h / 3}, {r, -h / 3}, {-r, -h / 3}};
  }
  if (shape == "rectangle")
    return {{-r * 1.25, r * 0.8}, {r * 1.25, r * 0.8}, {r * 1.25, -r * 0.8}, {-r * 1.25, -r * 0.8}};
  if (shape == "octagon") {
    std::vector<Eigen::Vector2d> v;
    for (int i = 0; i < 8; ++i) {
      // Vertices at 112.5, 67.5, 22.5, ... degrees: the first two bound the top edge, clockwise.
      const double angle = (112.5 - 45.0 * i) * M_PI / 180.0;
      v.emplace_back(r / std::cos(M_PI / 8) * std::cos(angle),
                     r / std::cos(M_PI / 8) * std::sin(angle));
    }
    return v;
  }
  SEMROAD_CHECK(false) << "unknown panel shape '" << shape << "'";
  return {};
}

std::vector<Eigen::Vector2d> PanelPolygon(const std::string& shape, double size_m) {
  if (shape != "circle") return PanelOutline(shape, size_m);
  std::vector<Eigen::Vector2d> v;
  for (int i = 0; i < 24; ++i) {
    const double angle = M_PI / 2 - 2 * M_PI * i / 24;  // clockwise from the top
    v.emplace_back(size_m / 2 * std::cos(angle), size_m / 2 * std::sin(angle));
  }
  return v;
}

}  // namespace semroad
