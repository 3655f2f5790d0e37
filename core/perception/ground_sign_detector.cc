#include "core/perception/ground_sign_detector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <vector>

#include "core/common/check.h"
#include "core/geometry/marking_shapes.h"
#include "core/perception/components.h"

namespace semroad {
namespace {

// A rectangle on the ground: centre, unit axis along its length, sizes in metres.
struct GroundRect {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero(), axis = Eigen::Vector2d::UnitX();
  double length = 0.0, width = 0.0, fill = 0.0;
  Eigen::Vector2d normal() const { return {-axis.y(), axis.x()}; }
};

// A shape's placement on the ground: shape frame (x along travel, y left) to body ground.
struct Placement {
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  double heading = 0.0;
  Eigen::Vector2d operator()(const Eigen::Vector2d& p) const {
    const double c = std::cos(heading), s = std::sin(heading);
    return t + Eigen::Vector2d(c * p.x() - s * p.y(), s * p.x() + c * p.y());
  }
};

struct ShapeTemplate {
  SemanticClass semantic_class;
  GroundSignShape shape;
  Eigen::Vector2d centroid;  // of the painted area, shape frame
  double length;             // along x
};

Eigen::Vector2d AreaCentroid(const GroundSignShape& shape) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double area = 0.0;
  for (const auto& piece : shape.pieces) {
    for (size_t i = 0; i < piece.size(); ++i) {
      const Eigen::Vector2d& a = piece[i];
      const Eigen::Vector2d& b = piece[(i + 1) % piece.size()];
      const double cross = a.x() * b.y() - b.x() * a.y();
      area += cross / 2;
      sum += cross * (a + b) / 6;
    }
  }
  return sum / area;
}

std::vector<ShapeTemplate> ArrowAndDiamondTemplates() {
  std::vector<ShapeTemplate> out;
  const auto add = [&](SemanticClass c, GroundSignShape s) {
    const Eigen::Vector2d centroid = AreaCentroid(s);
    double x0 = 0.0, x1 = 0.0;
    for (const Eigen::Vector2d& k : s.keypoints) {
      x0 = std::min(x0, k.x());
      x1 = std::max(x1, k.x());
    }
    out.push_back({c, std::move(s), centroid, x1 - x0});
  };
  for (double length : {kShortArrowLengthM, kLongArrowLengthM}) {
    add(SemanticClass::kArrowStraight, StraightArrowShape(length));
    add(SemanticClass::kArrowLeft, TurnArrowShape(length, true));
    add(SemanticClass::kArrowRight, TurnArrowShape(length, false));
  }
  add(SemanticClass::kDiamond, DiamondShape(kDiamondLengthM, kDiamondWidthM));
  return out;
}

// The share of box a's area (u_min, v_min, u_max, v_max, inclusive pixels) inside box b.
double BoxShareInside(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  const double w = std::min(a[2], b[2]) - std::max(a[0], b[0]) + 1.0;
  const double h = std::min(a[3], b[3]) - std::max(a[1], b[1]) + 1.0;
  if (w <= 0.0 || h <= 0.0) return 0.0;
  return w * h / ((a[2] - a[0] + 1.0) * (a[3] - a[1] + 1.0));
}

// The smallest rectangle around the set cells (each a cell_m square) of a mask laid over the
// view at `origin` (cell), and how much of it they fill. The rectangle is that of their ground
// points' hull, whose corners are among each row's first and last cells: only those are
// passed to OpenCV (a lane line's piece has thousands of cells, two per row of them).
GroundRect FitCells(const GroundView& view,
                    const cv::Mat& mask,
                    const cv::Point& origin,
                    double cell_m) {
  std::vector<cv::Point2f> ends;
  int cells = 0;
  const auto add = [&](int r, int c) {
    const Eigen::Vector2d g = view.GroundOfCell(origin.y + r + 0.5, origin.x + c + 0.5);
    ends.emplace_back(static_cast<float>(g.x()), static_cast<float>(g.y()));
  };
  for (int r = 0; r < mask.rows; ++r) {
    const uint8_t* m = mask.ptr<uint8_t>(r);
    int first = -1, last = -1;
    for (int c = 0; c < mask.cols; ++c) {
      if (!m[c]) continue;
      if (first < 0) first = c;
      last = c;
      ++cells;
    }
    if (first < 0) continue;
    add(r, first);
    if (last != first) add(r, last);
  }
  GroundRect rect;
  if (cells < 3) return rect;
  const cv::RotatedRect r = cv::minAreaRect(ends);
  const double w = r.size.width + cell_m, h = r.size.height + cell_m;
  const double angle = r.angle * M_PI / 180.0;
  Eigen::Vector2d along(std::cos(angle), std::sin(angle));  // the side of size.width
  if (h > w) along = Eigen::Vector2d(-along.y(), along.x());
  rect.centre = {r.center.x, r.center.y};
  rect.axis = along;
  rect.length = std::max(w, h);
  rect.width = std::min(w, h);
  rect.fill = cells * cell_m * cell_m / (rect.length * rect.width);
  return rect;
}

// The shape rasterized into cells of a mask laid over the view at `origin`: the cells it covers
// are set, the others of the returned rectangle (clipped to the mask) cleared; cells outside
// that rectangle are left as they were (the template search rasterizes thousands of
// placements, each a small part of the mask).
cv::Rect Rasterize(const GroundView& view,
                   const GroundSignShape& shape,
                   const Placement& placement,
                   const cv::Point& origin,
                   cv::Mat* mask) {
  constexpr int kShift = 4;  // sub-cell vertex positions, 1/16 cell
  std::vector<std::vector<cv::Point>> polygons;
  cv::Point lo(std::numeric_limits<int>::max(), std::numeric_limits<int>::max());
  cv::Point hi(std::numeric_limits<int>::min(), std::numeric_limits<int>::min());
  for (const auto& piece : shape.pieces) {
    std::vector<cv::Point>& polygon = polygons.emplace_back();
    for (const Eigen::Vector2d& p : piece) {
      const Eigen::Vector2d cell = view.CellOfGround(placement(p));
      // Cell (r, c) covers [c, c + 1): its centre is at c + 0.5, pixel centres at integers.
      const cv::Point& v =
          polygon.emplace_back(static_cast<int>(std::lround((cell.y() - origin.x - 0.5) * 16)),
                               static_cast<int>(std::lround((cell.x() - origin.y - 0.5) * 16)));
      lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)};
      hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
    }
  }
  // A cell beyond the vertices' rounded extent on each side: the fill never reaches further.
  const auto floor_cell = [](int v) { return v >> kShift; };  // arithmetic shift: a floor
  const cv::Rect drawn = cv::Rect(cv::Point(floor_cell(lo.x) - 1, floor_cell(lo.y) - 1),
                                  cv::Point(floor_cell(hi.x) + 3, floor_cell(hi.y) + 3)) &
                         cv::Rect(0, 0, mask->cols, mask->rows);
  if (drawn.empty()) return drawn;
  (*mask)(drawn).setTo(0);
  for (const auto& polygon : polygons)
    cv::fillConvexPoly(*mask, polygon, cv::Scalar(255), cv::LINE_8, kShift);
  return drawn;
}

// Intersection over union of a placed shape and the paint (`paint_cells` of them, all seen),
// over the cells the camera sees.
double PlacementIou(const GroundView& view,
                    const GroundSignShape& shape,
                    const Placement& placement,
                    const cv::Mat& paint,
                    int paint_cells,
                    const cv::Mat& seen,
                    const cv::Point& origin,
                    cv::Mat* scratch) {
  const cv::Rect drawn = Rasterize(view, shape, placement, origin, scratch);
  int shape_cells = 0, inter = 0;
  for (int r = drawn.y; r < drawn.y + drawn.height; ++r) {
    const uint8_t* s = scratch->ptr<uint8_t>(r);
    const uint8_t* v = seen.ptr<uint8_t>(r);
    const uint8_t* p = paint.ptr<uint8_t>(r);
    for (int c = drawn.x; c < drawn.x + drawn.width; ++c) {  // the masks are 0 or 255
      shape_cells += (s[c] & v[c]) >> 7;
      inter += (s[c] & v[c] & p[c]) >> 7;
    }
  }
  const int uni = shape_cells + paint_cells - inter;
  return uni > 0 ? static_cast<double>(inter) / uni : 0.0;
}

// The image box around the set cells of a mask laid over the view at `origin`.
std::optional<std::array<double, 4>> CellsBox(const GroundView& view,
                                              const cv::Mat& mask,
                                              const cv::Point& origin) {
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  for (int r = 0; r < mask.rows; ++r) {
    for (int c = 0; c < mask.cols; ++c) {
      if (!mask.at<uint8_t>(r, c) || !view.Sees(origin.y + r, origin.x + c)) continue;
      const Eigen::Vector2d p = view.PixelOfCell(origin.y + r, origin.x + c);
      u0 = std::min(u0, p.x());
      v0 = std::min(v0, p.y());
      u1 = std::max(u1, p.x());
      v1 = std::max(v1, p.y());
    }
  }
  if (!(u1 >= u0 && v1 >= v0)) return std::nullopt;
  return std::array<double, 4>{u0, v0, u1, v1};
}

// The image box of the part in view of a convex polygon on the ground.
std::optional<std::array<double, 4>> VisibleBox(const GroundView& view,
                                                const std::vector<Eigen::Vector2d>& polygon) {
  std::vector<cv::Point> vertices;
  for (const Eigen::Vector2d& g : polygon) {
    const Eigen::Vector2d c = view.CellOfGround(g);  // row, col
    vertices.emplace_back(static_cast<int>(std::lround((c.y() - 0.5) * 16)),
                          static_cast<int>(std::lround((c.x() - 0.5) * 16)));
  }
  const cv::Rect bounds = cv::boundingRect(vertices);
  const cv::Rect roi = cv::Rect(bounds.x / 16 - 1, bounds.y / 16 - 1, bounds.width / 16 + 3,
                                bounds.height / 16 + 3) &
                       cv::Rect(0, 0, view.cols(), view.rows());
  if (roi.empty()) return std::nullopt;
  for (cv::Point& v : vertices) v -= cv::Point(roi.x * 16, roi.y * 16);
  cv::Mat mask(roi.size(), CV_8U, cv::Scalar(0));
  cv::fillConvexPoly(mask, vertices, cv::Scalar(255), cv::LINE_8, 4);
  return CellsBox(view, mask, roi.tl());
}

// Whether the ground around a point (a disc of `radius_m`) is seen: a shape's end near the
// border of the view is not known to be its end.
bool SeenAround(const GroundView& view, const Eigen::Vector2d& g, double radius_m) {
  for (int k = 0; k < 8; ++k) {
    const double a = k * M_PI / 4;
    const Eigen::Vector2d cell =
        view.CellOfGround(g + radius_m * Eigen::Vector2d(std::cos(a), std::sin(a)));
    if (!view.Sees(static_cast<int>(std::floor(cell.x())), static_cast<int>(std::floor(cell.y()))))
      return false;
  }
  return true;
}

// Yellow paint's hue (OpenCV's HSV, hue 0-180).
bool YellowHue(const cv::Vec3b& hsv) { return hsv[0] >= 15 && hsv[0] <= 40; }

}  // namespace

std::string GroundSignDetectorOptions::Check() const {
  if (!(near_m > 0.0 && far_m > near_m + 1.0)) return "near_m, far_m: expected 0 < near < far - 1";
  if (!(cell_m > 0.005 && cell_m < 0.2)) return "cell_m: expected 0.005 to 0.2 m";
  if (!(background_m > 4 * cell_m)) return "background_m: expected several cells";
  if (!(min_contrast_dn > 0.0)) return "min_contrast_dn: expected > 0";
  if (!(min_template_iou > 0.0 && min_template_iou < 1.0))
    return "min_template_iou: expected (0, 1)";
  if (!(shape_smear_rows >= 0.0)) return "shape_smear_rows: expected >= 0";
  if (!(bar_smear_rows >= 0.0)) return "bar_smear_rows: expected >= 0";
  if (!(bar_smear_far_m >= 0.0)) return "bar_smear_far_m: expected >= 0";
  if (!(smeared_stop_line_max_side_m > 0.0)) return "smeared_stop_line_max_side_m: expected > 0";
  return "";
}

GroundSignDetector::GroundSignDetector(const PinholeRadtanCamera& camera,
                                       const SE3& T_body_cam,
                                       const GroundSignDetectorOptions& options)
    : options_(options),
      ground_(
          camera, T_body_cam, options.near_m, options.far_m, options.half_width_m, options.cell_m) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
}

void GroundSignDetector::Detect(const cv::Mat& image_bgr, FrameDetections* out) const {
  SEMROAD_CHECK(image_bgr.type() == CV_8UC3) << "expected an 8-bit BGR frame";
  const double cell = options_.cell_m;
  const cv::Mat& seen = ground_.seen();
  // Paint: brighter than the asphalt around it, and white (yellow lines join the turn arrows
  // that reach towards them). Cells outside the image are set bright so that they never lower
  // the asphalt estimate next to the border.
  const cv::Mat ground_bgr = ground_.Warp(image_bgr);
  cv::Mat ground, hsv, white;
  cv::cvtColor(ground_bgr, ground, cv::COLOR_BGR2GRAY);
  cv::cvtColor(ground_bgr, hsv, cv::COLOR_BGR2HSV);
  cv::extractChannel(hsv, white, 1);
  white = white <= options_.max_white_saturation;
  ground.setTo(255, ~seen);
  const int window = static_cast<int>(std::lround(options_.background_m / cell)) | 1;
  cv::Mat contrast, paint;
  cv::morphologyEx(ground, contrast, cv::MORPH_TOPHAT,
                   cv::getStructuringElement(cv::MORPH_RECT, {window, window}));
  cv::threshold(contrast, paint, options_.min_contrast_dn, 255, cv::THRESH_BINARY);
  paint &= seen & white;
  const Components components = LabelComponents(paint);
  const cv::Mat& labels = components.labels;

  // What lies at a ground point: white paint, yellow paint (the centre line), bare asphalt, or
  // something else (a vehicle standing on the road, out of view) that may hide a sign's end.
  const auto cell_at = [&](const Eigen::Vector2d& g, int* r, int* c) {
    const Eigen::Vector2d cell = ground_.CellOfGround(g);
    *r = static_cast<int>(std::floor(cell.x()));
    *c = static_cast<int>(std::floor(cell.y()));
    return ground_.Sees(*r, *c);
  };
  const auto is_paint = [&](const Eigen::Vector2d& g) {
    int r, c;
    return cell_at(g, &r, &c) && paint.at<uint8_t>(r, c);
  };
  const auto is_yellow = [&](const Eigen::Vector2d& g) {
    int r, c;
    if (!cell_at(g, &r, &c)) return false;
    const cv::Vec3b h = hsv.at<cv::Vec3b>(r, c);
    return contrast.at<uint8_t>(r, c) >= options_.min_contrast_dn && YellowHue(h) &&
           h[1] > options_.max_white_saturation;
  };
  // Whether yellow paint (the centre line) lies within `reach` of a point along `direction`.
  const auto yellow_towards = [&](const Eigen::Vector2d& g, const Eigen::Vector2d& direction,
                                  double reach) {
    for (double t = 0.0; t <= reach; t += 0.5 * cell) {
      if (is_yellow(g + t * direction)) return true;
    }
    return false;
  };
  const auto is_road = [&](const Eigen::Vector2d& g) {
    int r, c;
    if (!cell_at(g, &r, &c)) return false;
    const cv::Vec3b h = hsv.at<cv::Vec3b>(r, c);
    const bool bright = contrast.at<uint8_t>(r, c) >= options_.min_contrast_dn;
    return bright ? (h[1] <= options_.max_white_saturation || YellowHue(h))
                  : h[1] <= options_.max_asphalt_saturation;
  };

  static const std::vector<ShapeTemplate> templates = ArrowAndDiamondTemplates();
  const int bar_width = static_cast<int>(std::lround(options_.min_bar_width_m / cell));
  const cv::Mat bar_element = cv::getStructuringElement(cv::MORPH_RECT, {bar_width, bar_width});
  const int margin = static_cast<int>(std::lround(1.0 / cell));
  const int ring_width = 2 * static_cast<int>(std::lround(0.25 / cell)) + 1;

  std::vector<GroundRect> bars;
  const cv::Rect bounds(0, 0, paint.cols, paint.rows);
  for (int k = 1; k < components.count(); ++k) {
    if (components.areas[k] * cell * cell < 0.15) continue;
    const cv::Rect& box = components.boxes[k];
    const auto grown = [&](int cells) {
      return (box + cv::Size(2 * cells, 2 * cells) - cv::Point(cells, cells)) & bounds;
    };
    // The piece alone and what bars it holds, in its box and as far beyond as the opening
    // below reaches (most pieces are lane lines: this is most of the time a frame takes).
    const cv::Rect near = grown(bar_width + 1);
    // The piece's own paint at half its contrast: edges where a blurred step is halfway.
    const cv::Mat near_piece = labels(near) == k;
    std::vector<uint8_t> values;
    for (int r = 0; r < near.height; ++r) {
      const uint8_t* m = near_piece.ptr<uint8_t>(r);
      const uint8_t* v = contrast.ptr<uint8_t>(near.y + r) + near.x;
      for (int c = 0; c < near.width; ++c) {
        if (m[c]) values.push_back(v[c]);
      }
    }
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    const double half = std::max(options_.min_contrast_dn, 0.5 * values[values.size() / 2]);
    const cv::Mat near_sharp = (contrast(near) >= half) & near_piece;

    // Bars (stop lines, crosswalk stripes): what stays of the piece without its thin lines,
    // straight or curved.
    cv::Mat wide, bar_labels;
    cv::morphologyEx(near_sharp, wide, cv::MORPH_OPEN, bar_element);
    const int bar_count =
        cv::countNonZero(wide) > 0 ? cv::connectedComponents(wide, bar_labels, 8, CV_32S) : 1;
    for (int b = 1; b < bar_count; ++b) {
      const GroundRect rect = FitCells(ground_, bar_labels == b, near.tl(), cell);
      // Far away, one image row covers much ground along x: bars seen across grow deeper.
      const double smear = ground_.RowFootprintM(rect.centre.x()) * std::abs(rect.axis.y());
      if (rect.length >= 1.0 && rect.width >= 0.25 && rect.width <= 0.7 + smear &&
          rect.fill >= options_.min_bar_fill)
        bars.push_back(rect);
    }

    // Arrows and diamonds: the shape whose placement covers the piece best. They fill at most
    // half their bounding rectangle (bars fill it), and lie on bare asphalt: the ring around
    // the piece is dark. Things above the road (vehicles) smear over the ground view and fail.
    const GroundRect extent = FitCells(ground_, near_sharp, near.tl(), cell);
    const double extent_smear = options_.shape_smear_rows *
                                ground_.RowFootprintM(extent.centre.x()) *
                                std::abs(extent.axis.y());
    if (extent.length < 1.2 || extent.length > 7.0 || extent.width - extent_smear < 0.45 ||
        extent.width > 2.2 || extent.fill > 0.65 || extent.centre.x() > options_.shape_far_m)
      continue;  // no shape, cut or not (most pieces are lane lines: the ring below costs)
    // A shape may reach beyond the piece: it is placed in a metre's margin around it.
    const cv::Rect roi = grown(margin);
    cv::Mat piece(roi.size(), CV_8U, cv::Scalar(0)), sharp(roi.size(), CV_8U, cv::Scalar(0));
    near_piece.copyTo(piece(near - roi.tl()));
    near_sharp.copyTo(sharp(near - roi.tl()));
    cv::Mat ring;
    cv::dilate(piece, ring, cv::getStructuringElement(cv::MORPH_ELLIPSE, {ring_width, ring_width}));
    ring &= ~piece;
    // A piece cut by the border of the view may be any part of a shape.
    const bool cut = cv::countNonZero(ring & ~seen(roi)) > 0;
    ring &= seen(roi);
    if (extent.length < (cut ? 1.2 : 2.4) ||
        cv::mean(contrast(roi), ring)[0] > options_.max_ring_contrast * half * 2)
      continue;
    const cv::Mat seen_roi = seen(roi);
    const int sharp_cells = cv::countNonZero(sharp);  // all seen: of the paint
    cv::Mat scratch(roi.size(), CV_8U);
    struct Candidate {
      const ShapeTemplate* shape;
      Placement placement;
      double iou;
    };
    std::vector<Candidate> candidates;
    // Headings to start from: along the piece's long side, and along the road (signs are laid
    // along the lanes we drive; a turn arrow's long side is not its stem).
    const double axis_heading = std::atan2(extent.axis.y(), extent.axis.x());
    for (const ShapeTemplate& t : templates) {
      for (double heading : {axis_heading, axis_heading + M_PI, 0.0, M_PI}) {
        // A cut piece is some part of the shape: slide the shape along itself.
        const double reach = cut ? 0.5 * t.length : 0.0;
        for (double shift = -reach; shift <= reach; shift += 0.5) {
          Placement p;
          p.heading = heading;
          p.t = extent.centre - (p(t.centroid + Eigen::Vector2d(shift, 0.0)) - p.t);
          candidates.push_back({&t, p,
                                PlacementIou(ground_, t.shape, p, sharp, sharp_cells, seen_roi,
                                             roi.tl(), &scratch)});
        }
      }
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& a, const Candidate& b) { return a.iou > b.iou; });
    candidates.resize(std::min<size_t>(3, candidates.size()));
    // Coordinate descent on the placement, from 16 cm and 4 degrees down to 5 mm.
    for (Candidate& c : candidates) {
      for (double step = 0.16; step >= 0.005; step /= 2) {
        for (int parameter = 0; parameter < 3; ++parameter) {
          for (double sign : {1.0, -1.0}) {
            while (true) {
              Placement p = c.placement;
              if (parameter < 2)
                p.t[parameter] += sign * step;
              else
                p.heading += sign * step * 0.4363;  // 0.16 m <-> 4 degrees
              const double iou = PlacementIou(ground_, c.shape->shape, p, sharp, sharp_cells,
                                              seen_roi, roi.tl(), &scratch);
              if (iou <= c.iou) break;
              c.iou = iou;
              c.placement = p;
            }
          }
        }
      }
    }
    const auto best =
        std::max_element(candidates.begin(), candidates.end(),
                         [](const Candidate& a, const Candidate& b) { return a.iou < b.iou; });
    if (best == candidates.end() || best->iou < options_.min_template_iou) continue;
    ObjectDetection d;
    d.semantic_class = best->shape->semantic_class;
    d.score = best->iou;
    // The box of the shape's part in view (a label's box holds the pixels one sees).
    scratch.setTo(0);
    Rasterize(ground_, best->shape->shape, best->placement, roi.tl(), &scratch);
    scratch &= seen_roi;
    const auto image_box = CellsBox(ground_, scratch, roi.tl());
    if (!image_box) continue;
    d.box = *image_box;
    const auto& keypoints = best->shape->shape.keypoints;
    // A diamond looks the same both ways: it faces us unless the centre line lies between.
    bool turn_around = false;
    if (d.semantic_class == SemanticClass::kDiamond) {
      const Eigen::Vector2d centre = best->placement(0.5 * (keypoints[0] + keypoints[2]));
      const bool beyond_centre_line = yellow_towards(
          centre, Eigen::Vector2d(0.0, centre.y() > 0 ? -1.0 : 1.0), std::abs(centre.y()));
      turn_around = (std::cos(best->placement.heading) > 0.0) == beyond_centre_line;
    }
    for (size_t i = 0; i < keypoints.size(); ++i) {
      const Eigen::Vector2d g = best->placement(keypoints[i]);
      const auto px = ground_.PixelOfGround(g);
      const int index = turn_around ? static_cast<int>((i + 2) % 4) : static_cast<int>(i);
      if (px && SeenAround(ground_, g, 0.1)) d.keypoints.push_back({index, *px, options_.sigma_px});
    }
    out->objects.push_back(std::move(d));
  }

  // Stripes are bars along the crosswalk's depth, a stripe pitch apart; lone long bars are
  // stop lines.
  // A stripe may be cut by the border of the view; a crosswalk needs one whole stripe, or
  // three cut ones.
  // Far off a stripe grows by the rows' smear (a row's ground, times the share of it along
  // `along_x`): across it for the stripes of a crossing road's crosswalk, along it for ours.
  const auto smear = [&](const GroundRect& r, double along_x) {
    return r.centre.x() <= options_.bar_smear_far_m ? ground_.RowFootprintM(r.centre.x()) * along_x
                                                    : 0.0;
  };
  const auto is_stripe = [&](const GroundRect& r) {
    return r.length < kCrosswalkDepthM + 0.8 + smear(r, std::abs(r.axis.x())) && r.width > 0.3 &&
           r.width < 0.6 + options_.bar_smear_rows * smear(r, std::abs(r.axis.y()));
  };
  const auto is_whole_stripe = [&](const GroundRect& r) {
    return is_stripe(r) &&
           std::abs(r.length - kCrosswalkDepthM) < 0.8 + smear(r, std::abs(r.axis.x()));
  };
  const double pitch = kStripeWidthM + kStripeGapM;
  std::vector<bool> used(bars.size(), false);
  struct Crosswalk {
    std::vector<GroundRect> stripes;
  };
  std::vector<Crosswalk> crosswalks;
  for (size_t i = 0; i < bars.size(); ++i) {
    if (used[i] || !is_stripe(bars[i])) continue;
    Crosswalk cw;
    cw.stripes.push_back(bars[i]);
    used[i] = true;
    // Grow the row both ways: a stripe parallel to the last one, one pitch further across.
    for (bool grown = true; grown;) {
      grown = false;
      for (size_t j = 0; j < bars.size(); ++j) {
        if (used[j] || !is_stripe(bars[j])) continue;
        for (const GroundRect& s : cw.stripes) {
          const Eigen::Vector2d d = bars[j].centre - s.centre;
          const double across = std::abs(d.dot(s.normal())), along = std::abs(d.dot(s.axis));
          if (std::abs(bars[j].axis.dot(s.axis)) > std::cos(0.2) && along < 1.0 &&
              std::abs(across - pitch) < 0.25 * pitch + smear(s, std::abs(s.axis.y()))) {
            cw.stripes.push_back(bars[j]);
            used[j] = grown = true;
            break;
          }
        }
      }
    }
    if (cw.stripes.size() >= 2 &&
        (cw.stripes.size() >= 3 ||
         std::any_of(cw.stripes.begin(), cw.stripes.end(), is_whole_stripe))) {
      crosswalks.push_back(std::move(cw));
    } else {
      used[i] = false;
    }
  }
  // A row broken in two, where a stripe between is hidden or too smeared to be one, is one
  // crosswalk: parallel stripes side by side, at most two pitches and a half apart.
  const auto one_row = [&](const Crosswalk& a, const Crosswalk& b) {
    for (const GroundRect& s : a.stripes) {
      for (const GroundRect& t : b.stripes) {
        const Eigen::Vector2d d = t.centre - s.centre;
        if (std::abs(t.axis.dot(s.axis)) > std::cos(0.2) && std::abs(d.dot(s.axis)) < 1.0 &&
            std::abs(d.dot(s.normal())) < 2.5 * pitch)
          return true;
      }
    }
    return false;
  };
  for (size_t a = 0; a < crosswalks.size(); ++a) {
    for (size_t b = a + 1; b < crosswalks.size();) {
      if (!one_row(crosswalks[a], crosswalks[b])) {
        ++b;
        continue;
      }
      for (const GroundRect& t : crosswalks[b].stripes) crosswalks[a].stripes.push_back(t);
      crosswalks.erase(crosswalks.begin() + static_cast<std::ptrdiff_t>(b));
      b = a + 1;
    }
  }
  // A sign faces the driver approaching it; `away` is its travel direction on the ground.
  struct StopLine {
    Eigen::Vector2d centre, away;
    double depth, y_right, y_left;  // across `away`, to its left
    bool right_known, left_known;
  };
  std::vector<StopLine> stop_lines;
  for (size_t i = 0; i < bars.size(); ++i) {
    // Stop lines of our road lie across it (those of crossing roads, seen from the junction,
    // are left alone: they are seen lengthwise and thin).
    // Smeared, a stop line measures 0.64-1.14 m deep 12-23 m ahead (summer_noon), and so do a
    // crossing road's dash and a lone stripe of its crosswalk: a bar deeper than a stop line
    // must span most of a lane, on our road.
    const GroundRect& bar = bars[i];
    if (used[i] || bar.length < 2.0 || std::abs(bar.axis.x()) > 0.5 ||
        bar.width > 0.6 + options_.bar_smear_rows * smear(bar, std::abs(bar.axis.y())) ||
        (bar.width > 0.6 &&
         (bar.length < 3.0 || std::abs(bar.centre.y()) > options_.smeared_stop_line_max_side_m)))
      continue;
    Eigen::Vector2d away = bar.normal();
    if (away.dot(bar.centre) < 0) away = -away;
    Eigen::Vector2d left(-away.y(), away.x());
    // Each end: lines the bar runs into are cut off (where paint reaches beyond its depth, or
    // crosses it at a slant and leaves it part bare); the end is known when the ground beyond it
    // is road in view, not a vehicle or the border.
    const double reach = 0.5 * bar.width + 0.12 + ground_.RowFootprintM(bar.centre.x());
    const auto band_fill = [&](const Eigen::Vector2d& at) {
      int painted = 0, looked = 0;
      for (double u = -0.5 * bar.width + cell; u <= 0.5 * bar.width - cell; u += cell, ++looked)
        painted += is_paint(at + u * away) ? 1 : 0;
      return looked > 0 ? static_cast<double>(painted) / looked : 0.0;
    };
    const auto end = [&](double direction, bool* known) {
      double t = 0.5 * bar.length;
      for (; t > 0.5 * bar.length - 0.8; t -= 0.5 * cell) {
        const Eigen::Vector2d at = bar.centre + direction * t * left;
        if (band_fill(at) >= 0.85 && !is_paint(at + reach * away) && !is_paint(at - reach * away))
          break;
      }
      const Eigen::Vector2d beyond = bar.centre + direction * (t + 0.25) * left;
      *known = SeenAround(ground_, beyond, 0.2) && is_road(beyond) &&
               is_road(beyond + 0.15 * away) && is_road(beyond - 0.15 * away);
      return t;
    };
    StopLine line;
    const double y = bar.centre.dot(left);
    line.y_right = y - end(-1.0, &line.right_known);
    line.y_left = y + end(1.0, &line.left_known);
    // A stop line across the lanes ahead of us ends at the centre line on its left; one across
    // the opposite lanes ends there on its right (as we see it), and faces the other way.
    // Without a centre line in view: ours spans our path, its right end is on our right.
    const Eigen::Vector2d right_end = bar.centre + (line.y_right - y) * left;
    const Eigen::Vector2d left_end = bar.centre + (line.y_left - y) * left;
    const bool yellow_right = yellow_towards(right_end, -left, 0.5);
    const bool yellow_left = yellow_towards(left_end, left, 0.5);
    const bool opposite =
        yellow_right != yellow_left ? yellow_right : line.right_known && right_end.y() > 0.0;
    if (opposite) {
      away = -away;
      left = -left;
      std::swap(line.y_right, line.y_left);
      line.y_right = -line.y_right;
      line.y_left = -line.y_left;
      std::swap(line.right_known, line.left_known);
    }
    line.centre = bar.centre;
    line.away = away;
    line.depth = std::min(bar.width, kStopLineDepthM);  // the smear is no paint
    stop_lines.push_back(line);
  }

  // Keypoints of a rectangle in its sign frame: 0 near-right, 1 far-right, 2 far-left, 3
  // near-left, for x from x0 to x1 along `away` and y from y_right to y_left across.
  const auto rect_sign = [&](SemanticClass cls, const Eigen::Vector2d& away, double x0, double x1,
                             double y_right, double y_left, const std::array<bool, 4>& known) {
    const Eigen::Vector2d left(-away.y(), away.x());
    const Eigen::Vector2d corners[4] = {x0 * away + y_right * left, x1 * away + y_right * left,
                                        x1 * away + y_left * left, x0 * away + y_left * left};
    ObjectDetection d;
    d.semantic_class = cls;
    const auto box = VisibleBox(ground_, {corners, corners + 4});
    if (!box) return;
    d.box = *box;
    for (int i = 0; i < 4; ++i) {
      const auto px = ground_.PixelOfGround(corners[i]);
      if (known[i] && px) d.keypoints.push_back({i, *px, options_.sigma_px});
    }
    out->objects.push_back(std::move(d));
  };

  for (const StopLine& line : stop_lines) {
    const double x = line.centre.dot(line.away);
    const std::array<bool, 4> known = {line.right_known, line.right_known, line.left_known,
                                       line.left_known};
    rect_sign(SemanticClass::kStopLine, line.away, x - 0.5 * line.depth, x + 0.5 * line.depth,
              line.y_right, line.y_left, known);
  }

  // Largest rows first: a row seen within another's box (below) is dropped, not that one.
  std::stable_sort(
      crosswalks.begin(), crosswalks.end(),
      [](const Crosswalk& a, const Crosswalk& b) { return a.stripes.size() > b.stripes.size(); });
  const std::ptrdiff_t first_crosswalk = static_cast<std::ptrdiff_t>(out->objects.size());
  for (const Crosswalk& cw : crosswalks) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const GroundRect& s : cw.stripes) mean += s.centre;
    mean /= static_cast<double>(cw.stripes.size());
    Eigen::Vector2d away = cw.stripes.front().axis;
    if (away.dot(mean) < 0) away = -away;
    // The crosswalk of our approach has its lane lines and stop line before it and the bare
    // junction beyond; the oncoming approach's crosswalk has them beyond and faces the other way.
    const auto paint_share = [&](double from, double to) {
      int painted = 0, looked = 0;
      const Eigen::Vector2d across = Eigen::Vector2d(-away.y(), away.x());
      const double half_width = 0.5 * (cw.stripes.size() + 1) * pitch;
      for (double u = from; u <= to; u += 0.25) {
        for (double v = -half_width; v <= half_width; v += 0.25) {
          const Eigen::Vector2d g = mean + u * away + v * across;
          int r, c;
          if (!cell_at(g, &r, &c)) continue;
          ++looked;
          painted += paint.at<uint8_t>(r, c) ? 1 : 0;
        }
      }
      return looked >= 50 ? static_cast<double>(painted) / looked : -1.0;
    };
    // With the ground before it out of view we are about to cross it: it is ours.
    const double half_depth = 0.5 * kCrosswalkDepthM;
    const double before = paint_share(-half_depth - 7.0, -half_depth - 1.0);
    if (before >= 0.0 && paint_share(half_depth + 1.0, half_depth + 7.0) > before) away = -away;
    const Eigen::Vector2d left(-away.y(), away.x());
    std::vector<double> x_near, x_far, ys;
    for (const GroundRect& s : cw.stripes) {
      const double x = s.centre.dot(away), y = s.centre.dot(left);
      // Stripe ends at the border of the view are not the crosswalk's edges.
      if (SeenAround(ground_, (x - 0.5 * s.length) * away + y * left, 0.2))
        x_near.push_back(x - 0.5 * s.length);
      if (SeenAround(ground_, (x + 0.5 * s.length) * away + y * left, 0.2))
        x_far.push_back(x + 0.5 * s.length);
      ys.push_back(y);
    }
    const auto median = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v[v.size() / 2];
    };
    const bool near_known = !x_near.empty(), far_known = !x_far.empty();
    const double x0 = near_known ? median(x_near) : median(x_far) - kCrosswalkDepthM;
    const double x1 = far_known ? median(x_far) : x0 + kCrosswalkDepthM;
    const double xm = 0.5 * (x0 + x1);
    // Walk outwards a pitch at a time over stripes the piece missed (cut short by the border of
    // the view, merged with other paint): the row ends at bare asphalt in view. Where it runs out
    // of view its end is unknown, and the box reaches the border.
    const auto walk = [&](double y, double direction, bool* known) {
      for (int step = 0; step < 30; ++step) {
        const Eigen::Vector2d next = xm * away + (y + direction * pitch) * left;
        if (!SeenAround(ground_, next, 0.3)) {
          *known = false;
          return y + direction * 30.0;
        }
        if (!is_paint(next)) {
          *known = is_road(next);  // or hidden behind a vehicle
          return y;
        }
        y += direction * pitch;
      }
      *known = false;
      return y;
    };
    bool right_known = false, left_known = false;
    const double y_right =
        walk(*std::min_element(ys.begin(), ys.end()), -1.0, &right_known) - 0.5 * kStripeWidthM;
    const double y_left =
        walk(*std::max_element(ys.begin(), ys.end()), 1.0, &left_known) + 0.5 * kStripeWidthM;
    const std::array<bool, 4> known = {right_known && near_known, right_known && far_known,
                                       left_known && far_known, left_known && near_known};
    const size_t before_count = out->objects.size();
    rect_sign(SemanticClass::kCrosswalk, away, x0, x1, y_right, y_left, known);
    // A row the image shows within a larger one (most of its box inside that one's) is part
    // of it seen askew, or paint beside it.
    if (out->objects.size() > before_count &&
        std::any_of(out->objects.begin() + first_crosswalk, out->objects.begin() + before_count,
                    [&](const ObjectDetection& o) {
                      return BoxShareInside(out->objects.back().box, o.box) > 0.5;
                    }))
      out->objects.pop_back();
  }
}

}  // namespace semroad
