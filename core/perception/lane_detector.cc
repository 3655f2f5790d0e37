#include "core/perception/lane_detector.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "core/common/check.h"
#include "core/perception/components.h"

namespace semroad {
namespace {

// Bilinear grey value at a sub-pixel position (clamped to the image).
double Sample(const cv::Mat& gray, const Eigen::Vector2d& p) {
  const double x = std::clamp(p.x(), 0.0, gray.cols - 1.001),
               y = std::clamp(p.y(), 0.0, gray.rows - 1.001);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  const auto at = [&](int r, int c) { return static_cast<double>(gray.at<float>(r, c)); };
  return (1 - fy) * ((1 - fx) * at(y0, x0) + fx * at(y0, x0 + 1)) +
         fy * ((1 - fx) * at(y0 + 1, x0) + fx * at(y0 + 1, x0 + 1));
}

// Where an edge lies along `inward` (unit, towards the paint) from p: the centroid of the grey's
// rise within +-3 px, more precise than its steepest point, measured again about the edge found
// until it stays (a rise the window cuts pulls its centroid towards the window's centre). With a
// `spread` (along the edge) the profile is the mean of those through p - spread, p, p + spread.
double EdgeOffset(const cv::Mat& gray,
                  const Eigen::Vector2d& p,
                  const Eigen::Vector2d& inward,
                  const Eigen::Vector2d& spread = Eigen::Vector2d::Zero()) {
  constexpr double kStep = 0.25, kReach = 3.0;
  constexpr int n = static_cast<int>(2 * kReach / kStep) + 1;
  const int lines = spread.isZero() ? 0 : 1;
  const auto centroid = [&](double offset) {
    double values[n + 2] = {};
    for (int i = 0; i < n + 2; ++i) {
      for (int k = -lines; k <= lines; ++k)
        values[i] += Sample(gray, p + k * spread + (offset - kReach + (i - 1) * kStep) * inward);
    }
    double rises[n];
    int best = 0;
    for (int i = 0; i < n; ++i) {
      rises[i] = values[i + 2] - values[i];
      if (rises[i] > rises[best]) best = i;
    }
    if (rises[best] <= 0.0) return offset;
    // The rise about the steepest point, down to a third of it.
    int first = best, last = best;
    while (first > 0 && rises[first - 1] > rises[best] / 3) --first;
    while (last < n - 1 && rises[last + 1] > rises[best] / 3) ++last;
    double sum = 0.0, moment = 0.0;
    for (int i = first; i <= last; ++i) {
      sum += rises[i];
      moment += rises[i] * (-kReach + i * kStep);
    }
    return offset + moment / sum;
  };
  double offset = 0.0;
  for (int pass = 0; pass < 3; ++pass) {
    const double next = std::clamp(centroid(offset), -kReach, kReach);
    const bool settled = std::abs(next - offset) < 0.05;
    offset = next;
    if (settled) break;
  }
  return offset;
}

}  // namespace

std::string LaneDetectorOptions::Check() const {
  if (!(near_m > 0.0 && far_m > near_m + 1.0)) return "near_m, far_m: expected 0 < near < far - 1";
  if (!(half_width_m > 1.0)) return "half_width_m: expected > 1 m";
  if (!(cell_m > 0.005 && cell_m < 0.5)) return "cell_m: expected 0.005 to 0.5 m";
  if (!(min_paint_width_m > 0.0 && max_paint_width_m > min_paint_width_m &&
        max_double_line_width_m >= max_paint_width_m))
    return "paint widths: expected 0 < min < max <= max_double_line";
  if (!(max_dash_width_m > min_paint_width_m))
    return "max_dash_width_m: expected > min_paint_width_m";
  if (!(min_cut_length_m > 0.0 && min_length_m >= min_cut_length_m &&
        dashed_max_length_m > min_length_m))
    return "lengths: expected 0 < min_cut_length <= min_length < dashed_max_length";
  if (!(min_contrast_floor_dn > 0.0 && min_contrast_dn >= min_contrast_floor_dn))
    return "min_contrast_floor_dn, min_contrast_dn: expected 0 < floor <= min";
  if (!(paint_contrast_fraction > 0.0)) return "paint_contrast_fraction: expected > 0";
  if (!(min_dash_gap_m > 0.0)) return "min_dash_gap_m: expected > 0";
  if (!(side_gap_m >= 0.0)) return "side_gap_m: expected >= 0";
  if (!(sample_step_m >= cell_m)) return "sample_step_m: expected at least one cell";
  if (!(ray_angle_rad >= 0.0 && ray_angle_rad < 0.5)) return "ray_angle_rad: expected 0 to 0.5";
  if (!(min_two_line_rows > 0.0 && min_two_line_rows <= 1.0))
    return "min_two_line_rows: expected in (0, 1]";
  if (!(max_ray_offset_m >= 0.0)) return "max_ray_offset_m: expected >= 0";
  if (!(edge_line_min_length_m > 0.0 && edge_line_min_offset_m >= 0.0 && edge_line_reach_m >= 0.0 &&
        edge_line_slope_m > 0.0 && beyond_edge_line_m >= 0.0))
    return "edge line: expected min_length > 0, min_offset, reach, beyond >= 0, slope > 0";
  if (!(own_lane_middle_m >= 0.0)) return "own_lane_middle_m: expected >= 0";
  return "";
}

LaneDetector::LaneDetector(const PinholeRadtanCamera& camera,
                           const SE3& T_body_cam,
                           const LaneDetectorOptions& options,
                           const std::vector<double>& inverse_response)
    : options_(options),
      ground_(
          camera, T_body_cam, options.near_m, options.far_m, options.half_width_m, options.cell_m),
      linear_light_(1, 256, CV_32F) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  SEMROAD_CHECK(inverse_response.empty() || inverse_response.size() == 256)
      << "inverse_response: expected 256 values, got " << inverse_response.size();
  for (int i = 0; i < 256; ++i) {
    linear_light_.at<float>(i) = static_cast<float>(
        inverse_response.empty() ? 255.0 * std::pow(i / 255.0, 2.2) : inverse_response[i]);
  }
}

void LaneDetector::Detect(const cv::Mat& image_bgr, FrameDetections* out) const {
  SEMROAD_CHECK(image_bgr.type() == CV_8UC3 && image_bgr.cols == camera().width &&
                image_bgr.rows == camera().height)
      << "expected a " << camera().width << "x" << camera().height << " BGR frame";
  // Edges are placed in linear light, where the blur that spreads them is symmetric about them:
  // the camera's response compresses bright light, which moves a bright edge's rise outwards
  // (0.4 px at a dash's end in grey values, 0.2 px with sRGB's gamma undone).
  cv::Mat gray8, light;
  cv::cvtColor(image_bgr, gray8, cv::COLOR_BGR2GRAY);
  cv::LUT(gray8, linear_light_, light);
  // Paint is segmented in the brightest channel (HSV's value): yellow paint is as bright there
  // as white paint, where the grey's weights make it dim (far away at dusk, no brighter than
  // the asphalt's grain).
  const cv::Mat ground = [&] {
    cv::Mat channels[3], value;
    cv::split(image_bgr, channels);
    cv::max(channels[0], channels[1], value);
    cv::max(value, channels[2], value);
    return ground_.Warp(value);
  }();
  // Colour is looked at only on and beside the pieces of paint found in the value channel.
  const cv::Mat framed_bgr = ImageResampler::Frame(image_bgr);

  // Paint: brighter than the asphalt beside it, narrower than the top-hat's window (which
  // holds a double centre line whole: further away than about 10 m the gap between its lines
  // blurs, and the two become one piece).
  const int window = static_cast<int>(std::ceil(
                         std::max(options_.max_paint_width_m, options_.max_double_line_width_m) /
                         options_.cell_m)) +
                     1;
  cv::Mat top_hat, paint;
  cv::morphologyEx(ground, top_hat, cv::MORPH_TOPHAT,
                   cv::getStructuringElement(cv::MORPH_RECT, {window, 1}));
  // Rain and dusk dim the paint: the threshold falls with the frame's brightest paint (the
  // top-hat's top half percent of the cells in view), down to a floor above the asphalt's grain.
  const double contrast_dn = [&] {
    cv::Mat histogram;  // CV_32F, 256 bins of the top-hat over the cells in view
    const int channels[] = {0}, bins[] = {256};
    const float range[] = {0.0f, 256.0f};
    const float* ranges[] = {range};
    cv::calcHist(&top_hat, 1, channels, ground_.seen(), histogram, 1, bins, ranges);
    const double seen = cv::countNonZero(ground_.seen());
    double above = 0.0;
    int level = 255;
    while (level > 0 && (above += histogram.at<float>(level)) < std::floor(seen / 200)) --level;
    return std::clamp(options_.paint_contrast_fraction * level, options_.min_contrast_floor_dn,
                      options_.min_contrast_dn);
  }();
  cv::threshold(top_hat, paint, contrast_dn, 255, cv::THRESH_BINARY);
  const Components components = LabelComponents(paint);
  const cv::Mat& labels = components.labels;

  const int step_rows =
      std::max(1, static_cast<int>(std::lround(options_.sample_step_m / options_.cell_m)));
  std::vector<Piece> pieces;
  for (int k = 1; k < components.count(); ++k) {
    const cv::Rect& box = components.boxes[k];
    const int top = box.y, height = box.height, left = box.x, width = box.width;
    const double length_m = height * options_.cell_m;
    // A dash's far end just ahead of the car shows as a short piece the image's bottom cuts.
    const int below = top + height;
    const bool cut_near = below >= ground_.rows() || !ground_.Sees(below, left + width / 2);
    if (length_m < (cut_near ? options_.min_cut_length_m : options_.min_length_m)) continue;
    // Paint is as wide as it is above half its contrast: a fixed threshold meets a blurred edge
    // further out the stronger the paint (white paint 0.15 m wide by day measured 0.32-0.42 m).
    // One pass over the box: each row's cells of the piece (its span) and its strongest paint.
    struct Span {
      int first = -1, last = -1;  // of the piece's cells; -1 where the row has none
    };
    std::vector<Span> spans(height);
    std::vector<uint8_t> peaks;
    for (int r = top; r < top + height; ++r) {
      const int* l = labels.ptr<int>(r);
      const uint8_t* t = top_hat.ptr<uint8_t>(r);
      Span& span = spans[r - top];
      uint8_t peak = 0;
      for (int c = left; c < left + width; ++c) {
        if (l[c] != k) continue;
        if (span.first < 0) span.first = c;
        span.last = c;
        peak = std::max(peak, t[c]);
      }
      if (peak > 0) peaks.push_back(peak);
    }
    std::nth_element(peaks.begin(), peaks.begin() + peaks.size() / 2, peaks.end());
    const uint8_t half = static_cast<uint8_t>(std::max(contrast_dn, 0.5 * peaks[peaks.size() / 2]));
    const auto is_paint = [&](int r, int c) {
      return labels.at<int>(r, c) == k && top_hat.at<uint8_t>(r, c) >= half;
    };
    // The paint of each row: its cells, its runs (two where a double line shows both lines),
    // the first and last of them (the core, without the blurred edges).
    struct Core {
      int first = -1, last = -1, runs = 0;
    };
    std::vector<Core> cores(height);
    int paint_cells = 0, paint_rows = 0, two_run_rows = 0;
    for (int r = top; r < top + height; ++r) {
      const Span& span = spans[r - top];
      Core& core = cores[r - top];
      bool inside = false;
      for (int c = span.first; span.first >= 0 && c <= span.last; ++c) {
        const bool p = is_paint(r, c);
        core.runs += p && !inside ? 1 : 0;
        inside = p;
        if (!p) continue;
        ++paint_cells;
        if (core.first < 0) core.first = c;
        core.last = c;
      }
      paint_rows += core.runs > 0 ? 1 : 0;
      two_run_rows += core.runs == 2 ? 1 : 0;
    }
    const double mean_width_m = paint_cells * options_.cell_m / height;
    if (mean_width_m < options_.min_paint_width_m ||
        mean_width_m > options_.max_double_line_width_m)
      continue;
    constexpr int kSideCells = 4;  // the asphalt beside paint, below
    cv::Mat hsv;
    const cv::Rect hsv_cells = cv::Rect(left - kSideCells, top, width + 2 * kSideCells, height) &
                               cv::Rect(0, 0, ground_.cols(), ground_.rows());
    cv::cvtColor(ground_.WarpCells(framed_bgr, hsv_cells), hsv, cv::COLOR_BGR2HSV);
    const auto hsv_at = [&](int r, int c) {
      return hsv.at<cv::Vec3b>(r - hsv_cells.y, c - hsv_cells.x);
    };
    // Two lines side by side, where the view resolves them (their colour may be lost in haze):
    // rows of two runs of paint with asphalt between.
    const bool two_lines = two_run_rows >= options_.min_two_line_rows * paint_rows;
    // Yellow paint (centre lines) may be two lines seen as one.
    const bool yellow = !two_lines && [&] {
      int yellow_cells = 0;
      for (int r = top; r < top + height; ++r) {
        const Core& core = cores[r - top];
        for (int c = core.first; core.first >= 0 && c <= core.last; ++c) {
          if (!is_paint(r, c)) continue;
          const cv::Vec3b h = hsv_at(r, c);
          yellow_cells += h[0] >= 15 && h[0] <= 35 && h[1] >= 60 ? 1 : 0;
        }
      }
      return yellow_cells > paint_cells / 2;
    }();
    const double max_width_m =
        yellow || two_lines ? options_.max_double_line_width_m : options_.max_paint_width_m;
    if (mean_width_m > max_width_m) continue;
    // The stripe's edges row by row (cell boundaries), where it is one narrow run; its width
    // is that above half the paint's contrast.
    struct Row {
      int row, first, last, width;
    };
    std::vector<Row> rows;
    for (int r = top; r < top + height; ++r) {
      const Span& span = spans[r - top];
      const Core& core = cores[r - top];
      const int core_width = core.first >= 0 ? core.last - core.first + 1 : 0;
      // Rows of the blurred ends (below half the contrast) have no width; they keep the ends.
      if (span.first >= 0 && core_width * options_.cell_m <= max_width_m)
        rows.push_back({r, span.first, span.last, core_width});
    }
    if (rows.size() < 3) continue;
    // Paint has one width along a line: a stripe whose rows vary much is something else (an
    // arrow, a vehicle's edge, a patch of light).
    std::vector<int> widths;
    for (const Row& row : rows) {
      if (row.width > 0) widths.push_back(row.width);
    }
    if (widths.size() < 3) continue;
    std::nth_element(widths.begin(), widths.begin() + widths.size() / 2, widths.end());
    const int median_width = widths[widths.size() / 2];
    // Far away one line of a double centre line fades from the paint in some rows: there, rows
    // one line wide are as steady as those two lines wide.
    const int single_width = [&] {
      std::vector<int> narrow;
      for (int w : widths) {
        if (w <= median_width / 2 + 1) narrow.push_back(w);
      }
      if (!(yellow || two_lines) || narrow.empty()) return -100;
      std::nth_element(narrow.begin(), narrow.begin() + narrow.size() / 2, narrow.end());
      return narrow[narrow.size() / 2];
    }();
    const size_t steady = std::count_if(rows.begin(), rows.end(), [&](const Row& row) {
      return std::abs(row.width - median_width) <= 2 || std::abs(row.width - single_width) <= 2;
    });
    if (steady < 0.8 * widths.size()) continue;
    // A vertical edge (a window's frame, a pole, a vehicle's corner) lies on the grid along a
    // ray from the camera's foot; paint along the road does so only straight ahead.
    const bool vertical_edge = [&] {
      const auto centre = [&](const Row& row) {
        return ground_.GroundOfCell(row.row + 0.5, 0.5 * (row.first + row.last + 1));
      };
      const Eigen::Vector2d near = centre(rows.back()), far = centre(rows.front());
      const Eigen::Vector2d along = (far - near).normalized();
      const Eigen::Vector2d ray = (0.5 * (near + far) - ground_.CameraFoot()).normalized();
      return std::abs(near.y() - ground_.CameraFoot().y()) > options_.max_ray_offset_m &&
             std::abs(along.x() * ray.y() - along.y() * ray.x()) < std::sin(options_.ray_angle_rad);
    }();
    if (vertical_edge) continue;
    // Paint lies on asphalt: grey (unsaturated) and darker on both sides. Poles seen against
    // grass, kerbs and vehicles' edges fail this.
    double side_saturation[2] = {0, 0}, side_value[2] = {0, 0}, paint_value = 0;
    int side_count[2] = {0, 0}, paint_count = 0;
    for (const Row& row : rows) {
      for (int c = row.first; c <= row.last; ++c) {
        paint_value += ground.at<uint8_t>(row.row, c);
        ++paint_count;
      }
      for (int side = 0; side < 2; ++side) {
        for (int d = 2; d <= kSideCells; ++d) {
          const int c = side == 0 ? row.first - d : row.last + d;
          // Other paint beside (the second line of a double centre line) is not the asphalt.
          if (c < 0 || c >= ground_.cols() || paint.at<uint8_t>(row.row, c) != 0) continue;
          side_saturation[side] += hsv_at(row.row, c)[1];
          side_value[side] += ground.at<uint8_t>(row.row, c);
          ++side_count[side];
        }
      }
    }
    bool on_asphalt = paint_count > 0;
    for (int side = 0; side < 2 && on_asphalt; ++side) {
      on_asphalt = side_count[side] > 0 &&
                   side_saturation[side] / side_count[side] < options_.max_asphalt_saturation &&
                   paint_value / paint_count - side_value[side] / side_count[side] > contrast_dn;
    }
    if (!on_asphalt) continue;
    // A double centre line seen as one piece is solid paint broken by the view, not dashes.
    const bool double_line = mean_width_m > options_.max_paint_width_m;
    const bool dashed = !double_line && length_m < options_.dashed_max_length_m;
    // Far away an image row smears each end over its footprint on the ground.
    const double length_tolerance_m =
        options_.dash_length_tolerance_m +
        0.5 * (ground_.RowFootprintM(ground_.GroundOfCell(top, 0).x()) +
               ground_.RowFootprintM(ground_.GroundOfCell(top + height, 0).x()));
    const bool standard_dash =
        std::any_of(options_.dash_lengths_m.begin(), options_.dash_lengths_m.end(),
                    [&](double l) { return std::abs(length_m - l) <= length_tolerance_m; });
    // A short stripe wider than paint and not of a dash's length is an arrow's stem.
    if (dashed && !standard_dash && median_width * options_.cell_m > options_.max_dash_width_m)
      continue;
    const SemanticClass type = dashed ? SemanticClass::kLaneDashed : SemanticClass::kLaneSolid;
    std::vector<Eigen::Vector2d> left_side, right_side;  // on the ground, row by row
    for (const Row& row : rows) {
      left_side.push_back(ground_.GroundOfCell(row.row + 0.5, row.first));
      right_side.push_back(ground_.GroundOfCell(row.row + 0.5, row.last + 1.0));
    }
    // A car drives between lines, not along one: paint wholly under its middle and clear of the
    // view's near edge is the gap under the vehicle ahead, bright between its wheels' shadows
    // (a line the car crosses changing lanes reaches the near edge).
    const auto under_middle = [&](const Eigen::Vector2d& p) {
      return std::abs(p.y()) < options_.own_lane_middle_m;
    };
    if (!cut_near && std::all_of(left_side.begin(), left_side.end(), under_middle) &&
        std::all_of(right_side.begin(), right_side.end(), under_middle))
      continue;
    Piece& piece = pieces.emplace_back();
    piece.left = std::move(left_side);
    piece.right = std::move(right_side);
    piece.edge_line = !dashed && !double_line && !yellow && !two_lines &&
                      length_m >= options_.edge_line_min_length_m &&
                      piece.left.back().y() < -options_.edge_line_min_offset_m;
    LaneDetection* contours = piece.contours;
    for (int side = 0; side < 2; ++side) {
      contours[side].semantic_class = type;
      contours[side].sigma_px = options_.sigma_px;
      contours[side].left_edge = side == 0;  // the smaller column is the left in the image
    }
    for (const Row& row : rows) {
      if ((row.row - top) % step_rows != 0) continue;
      const Eigen::Vector2d left_edge = ground_.GroundOfCell(row.row + 0.5, row.first);
      const Eigen::Vector2d right_edge = ground_.GroundOfCell(row.row + 0.5, row.last + 1.0);
      const auto centre = ground_.PixelOfGround(0.5 * (left_edge + right_edge));
      for (int side = 0; side < 2; ++side) {
        const auto p = ground_.PixelOfGround(side == 0 ? left_edge : right_edge);
        if (!p || !centre || !camera().InImage(*p, 2.0)) continue;
        const Eigen::Vector2d to_centre = *centre - *p;
        // Refined along the image direction towards the paint's centre (across the stripe).
        if (to_centre.norm() < 1e-3) continue;
        const Eigen::Vector2d inward = to_centre.normalized();
        contours[side].samples.push_back(*p + EdgeOffset(light, *p, inward) * inward);
      }
    }
    // An end cut by the searched area's border or by the image's edge is not a dash's end.
    const auto end_in_view = [&](bool near_end) {
      const Row& row = near_end ? rows.back() : rows.front();
      const int beyond = near_end ? row.row + 2 : row.row - 2;
      return beyond >= 0 && beyond < ground_.rows() && row.first >= 2 &&
             row.last <= ground_.cols() - 3 && ground_.Sees(beyond, row.first) &&
             ground_.Sees(beyond, row.last);
    };
    const bool in_view[2] = {end_in_view(true), end_in_view(false)};
    // Dash ends give corner pairs: both ends of a piece of a dash's length, and the end in view
    // of a piece the view cuts that is no longer than a dash.
    const double longest_dash_m =
        *std::max_element(options_.dash_lengths_m.begin(), options_.dash_lengths_m.end()) +
        length_tolerance_m;
    const bool cut_dash = dashed && in_view[0] != in_view[1] && length_m <= longest_dash_m;
    if (!dashed || !(standard_dash || cut_dash)) continue;
    for (const bool near_end : {true, false}) {
      const Row& row = near_end ? rows.back() : rows.front();
      if (!in_view[near_end ? 0 : 1]) continue;
      // Bare asphalt beyond the end (dash gaps are 4 m and more), or the piece is a fragment
      // (of a line the segmentation breaks far away).
      bool gap = true;
      const int reach = static_cast<int>(options_.min_dash_gap_m / options_.cell_m);
      const int side = ground_.GroundOfCell(row.row, 0).x() > options_.side_gap_from_m
                           ? static_cast<int>(std::lround(options_.side_gap_m / options_.cell_m))
                           : 0;
      const int first = std::max(0, row.first - side),
                last = std::min(ground_.cols() - 1, row.last + side);
      for (int d = 2; d <= reach && gap; ++d) {
        const int r = near_end ? row.row + d : row.row - d;
        if (r < 0 || r >= ground_.rows()) break;
        for (int c = first; c <= last && gap; ++c) gap = paint.at<uint8_t>(r, c) == 0;
      }
      if (!gap) continue;
      const double end_row = near_end ? row.row + 1.0 : row.row;
      if (ground_.GroundOfCell(end_row, 0).x() > options_.corner_far_m) continue;
      const auto a = ground_.PixelOfGround(ground_.GroundOfCell(end_row, row.first));
      const auto b = ground_.PixelOfGround(ground_.GroundOfCell(end_row, row.last + 1.0));
      if (!a || !b || !camera().InImage(*a, 8.0) || !camera().InImage(*b, 8.0)) continue;
      // The cascaded stage: a 64x64 patch about the pair, where the corners are placed on the
      // image's edges: the end on the rise of the light along the dash (the segmentation's
      // threshold, a quarter of the paint's contrast, lies outside it on the blurred end), each
      // corner's side on the rise across the dash just inside the end. cv::cornerSubPix, which
      // this replaces, needs a window within the dash (0.15 m: 4 px wide at 15 m).
      const Eigen::Vector2d mid = 0.5 * (*a + *b);
      // Cut by the image's border near the car (the corners themselves lie 8 px inside it).
      const cv::Rect patch =
          cv::Rect(static_cast<int>(mid.x()) - 32, static_cast<int>(mid.y()) - 32, 64, 64) &
          cv::Rect(0, 0, light.cols, light.rows);
      const double inward_rows =
          (near_end ? -1.0 : 1.0) * options_.corner_inset_m / options_.cell_m;
      const auto mid_in = ground_.PixelOfGround(
          ground_.GroundOfCell(end_row + inward_rows, 0.5 * (row.first + row.last + 1.0)));
      if (!mid_in || (*mid_in - mid).norm() < 1e-3) continue;
      const Eigen::Vector2d inset = *mid_in - mid, along = inset.normalized();  // into the dash
      const cv::Mat patch_light = light(patch);
      const Eigen::Vector2d origin(patch.x, patch.y);
      const Eigen::Vector2d across = (*b - *a).normalized();
      const Eigen::Vector2d end_shift =
          EdgeOffset(patch_light, mid - origin, along, 0.25 * (*b - *a).norm() * across) * along;
      Eigen::Vector2d corners[2] = {*a + end_shift, *b + end_shift};
      for (int i = 0; i < 2; ++i) {
        const Eigen::Vector2d to_centre = i == 0 ? across : Eigen::Vector2d(-across);
        const Eigen::Vector2d side = corners[i] + inset - origin;
        corners[i] += EdgeOffset(patch_light, side, to_centre, 0.5 * inset) * to_centre;
      }
      LaneCornerPair pair;
      // Seen from outside a dash its end's left corner is 0: from the camera for the near end,
      // from beyond the dash for the far one, where it is the right corner in the image.
      const int index_a = near_end ? 0 : 1, index_b = near_end ? 1 : 0;
      pair.corners = {KeypointDetection{index_a, corners[0], options_.corner_sigma_px},
                      KeypointDetection{index_b, corners[1], options_.corner_sigma_px}};
      piece.corner_pairs.push_back(pair);
    }
  }
  const std::vector<bool> beyond = BeyondEdgeLine(pieces);
  for (size_t i = 0; i < pieces.size(); ++i) {
    if (beyond[i]) continue;
    int ids[2] = {-1, -1};
    for (int side = 0; side < 2; ++side) {
      LaneDetection& contour = pieces[i].contours[side];
      if (contour.samples.size() < 3) continue;
      ids[side] = static_cast<int>(out->lanes.size());
      contour.lane_id = ids[side];
      out->lanes.push_back(std::move(contour));
    }
    for (LaneCornerPair& pair : pieces[i].corner_pairs) {
      pair.lane_id = ids[0];
      out->corner_pairs.push_back(pair);
    }
  }
}

std::vector<bool> LaneDetector::BeyondEdgeLine(const std::vector<Piece>& pieces) const {
  // An edge line's centre y at x: between its rows as they are (x forward, y left; rows share
  // the bird's-eye view's x), beyond its ends on the slope of its last metres, up to a reach.
  struct Edge {
    size_t piece;
    std::vector<Eigen::Vector2d> centre;  // by x, near to far
    double near_slope = 0.0, far_slope = 0.0;
    std::optional<double> YAt(double x, double reach_m) const {
      const Eigen::Vector2d &near = centre.front(), &far = centre.back();
      if (x < near.x() - reach_m || x > far.x() + reach_m) return std::nullopt;
      if (x <= near.x()) return near.y() + near_slope * (x - near.x());
      if (x >= far.x()) return far.y() + far_slope * (x - far.x());
      const auto it =
          std::lower_bound(centre.begin(), centre.end(), x,
                           [](const Eigen::Vector2d& c, double v) { return c.x() < v; });
      const Eigen::Vector2d &a = *(it - 1), &b = *it;
      return a.y() + (b.y() - a.y()) * (x - a.x()) / (b.x() - a.x());
    }
  };
  // The slope from an end to the centre point slope_m in from it.
  const auto end_slope = [&](const std::vector<Eigen::Vector2d>& centre,
                             const Eigen::Vector2d& end) {
    const Eigen::Vector2d& in =
        *std::min_element(centre.begin(), centre.end(), [&](const auto& a, const auto& b) {
          return std::abs(std::abs(a.x() - end.x()) - options_.edge_line_slope_m) <
                 std::abs(std::abs(b.x() - end.x()) - options_.edge_line_slope_m);
        });
    return std::abs(in.x() - end.x()) > 1e-6 ? (in.y() - end.y()) / (in.x() - end.x()) : 0.0;
  };
  std::vector<Edge> edges;
  for (size_t i = 0; i < pieces.size(); ++i) {
    if (!pieces[i].edge_line) continue;
    Edge edge{i, {}};
    for (size_t r = 0; r < pieces[i].left.size(); ++r)
      edge.centre.push_back(0.5 * (pieces[i].left[r] + pieces[i].right[r]));
    std::sort(edge.centre.begin(), edge.centre.end(),
              [](const auto& a, const auto& b) { return a.x() < b.x(); });
    edge.near_slope = end_slope(edge.centre, edge.centre.front());
    edge.far_slope = end_slope(edge.centre, edge.centre.back());
    edges.push_back(std::move(edge));
  }
  std::vector<bool> beyond(pieces.size(), false);
  for (size_t i = 0; i < pieces.size() && !edges.empty(); ++i) {
    int overlapping = 0, outside = 0;
    for (const Eigen::Vector2d& p : pieces[i].left) {
      bool overlaps = false, out = false;
      for (const Edge& edge : edges) {
        if (edge.piece == i) continue;
        const auto y = edge.YAt(p.x(), options_.edge_line_reach_m);
        if (!y) continue;
        overlaps = true;
        out = out || p.y() < *y - options_.beyond_edge_line_m;
      }
      overlapping += overlaps ? 1 : 0;
      outside += out ? 1 : 0;
    }
    beyond[i] = overlapping >= 3 && 2 * outside >= overlapping;
  }
  return beyond;
}

}  // namespace semroad
