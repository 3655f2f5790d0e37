#include "core/perception/learned/head_decoder.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/perception/learned/head_layout.h"

namespace semroad::learned {
namespace {

struct Peak {
  float score;
  int x, y;
};

// Whether (x, y) holds the largest value of its 3x3 neighbourhood (ties go to the first in
// row-major order, so that a plateau gives one peak).
bool IsPeak(const HeadMaps& maps, int channel, int x, int y) {
  const float v = maps.Heat(channel, y, x);
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const int xx = x + dx, yy = y + dy;
      if ((dx == 0 && dy == 0) || xx < 0 || yy < 0 || xx >= maps.width || yy >= maps.height)
        continue;
      const float n = maps.Heat(channel, yy, xx);
      const bool before = dy < 0 || (dy == 0 && dx < 0);
      if (n > v || (before && n == v)) return false;
    }
  }
  return true;
}

std::vector<Peak> Peaks(const HeadMaps& maps, int channel, double threshold) {
  std::vector<Peak> out;
  for (int y = 0; y < maps.height; ++y)
    for (int x = 0; x < maps.width; ++x)
      if (maps.Heat(channel, y, x) >= threshold && IsPeak(maps, channel, x, y))
        out.push_back({maps.Heat(channel, y, x), x, y});
  return out;
}

bool InImage(const Eigen::Vector2d& p, int width, int height) {
  return p.x() >= -0.5 && p.y() >= -0.5 && p.x() < width - 0.5 && p.y() < height - 0.5;
}

// The strongest peak of a keypoint slot within `radius` cells of (cx, cy), if any reaches the
// threshold.
std::optional<Eigen::Vector2d> KeypointNear(
    const HeadMaps& maps, int slot, double cx, double cy, double radius, double threshold) {
  const int channel = kKeypointHeat + slot;
  float best = static_cast<float>(threshold);
  std::optional<Eigen::Vector2d> found;
  const int r = static_cast<int>(std::ceil(radius));
  const int x0 = static_cast<int>(std::lround(cx)), y0 = static_cast<int>(std::lround(cy));
  for (int y = std::max(0, y0 - r); y <= std::min(maps.height - 1, y0 + r); ++y) {
    for (int x = std::max(0, x0 - r); x <= std::min(maps.width - 1, x0 + r); ++x) {
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > radius * radius) continue;
      const float v = maps.Heat(channel, y, x);
      if (v < best || !IsPeak(maps, channel, x, y)) continue;
      best = v;
      found = Eigen::Vector2d(PixelOf(x + maps.Regression(kKeypointOffset, y, x)),
                              PixelOf(y + maps.Regression(kKeypointOffset + 1, y, x)));
    }
  }
  return found;
}

void DecodeObjects(const HeadMaps& maps,
                   int width,
                   int height,
                   const DecodeOptions& options,
                   FrameDetections* out) {
  std::vector<std::pair<Peak, int>> peaks;  // with the object channel
  for (int c = 0; c < kObjectChannels; ++c)
    for (const Peak& p : Peaks(maps, kObjectHeat + c, options.object_threshold))
      peaks.push_back({p, c});
  std::stable_sort(peaks.begin(), peaks.end(),
                   [](const auto& a, const auto& b) { return a.first.score > b.first.score; });
  if (static_cast<int>(peaks.size()) > options.max_objects) peaks.resize(options.max_objects);
  // A tall pole's centre is uncertain along it: its heatmap may peak more than once. Of boxes of
  // one class that overlap, the surest is kept.
  const auto overlaps = [&](const ObjectDetection& a, const ObjectDetection& b) {
    const double m = options.box_margin_px;
    const double iw = std::min(a.box[2], b.box[2]) - std::max(a.box[0], b.box[0]) + 2 * m;
    const double ih = std::min(a.box[3], b.box[3]) - std::max(a.box[1], b.box[1]) + 2 * m;
    if (iw <= 0 || ih <= 0) return false;
    const auto area = [&](const ObjectDetection& o) {
      return (o.box[2] - o.box[0] + 2 * m) * (o.box[3] - o.box[1] + 2 * m);
    };
    return iw * ih / (area(a) + area(b) - iw * ih) > options.max_box_overlap;
  };
  for (const auto& [p, channel] : peaks) {
    ObjectDetection d;
    d.semantic_class = kObjectClasses[channel];
    d.score = p.score;
    const double cx = p.x + maps.Regression(kCentreOffset, p.y, p.x);
    const double cy = p.y + maps.Regression(kCentreOffset + 1, p.y, p.x);
    const Eigen::Vector2d centre(PixelOf(cx), PixelOf(cy));
    if (!InImage(centre, width, height)) continue;
    const double w = kOutputStride * std::exp(maps.Regression(kBoxSize, p.y, p.x));
    const double h = kOutputStride * std::exp(maps.Regression(kBoxSize + 1, p.y, p.x));
    d.box = {std::max(0.0, centre.x() - 0.5 * (w - 1.0)),
             std::max(0.0, centre.y() - 0.5 * (h - 1.0)),
             std::min(width - 1.0, centre.x() + 0.5 * (w - 1.0)),
             std::min(height - 1.0, centre.y() + 0.5 * (h - 1.0))};
    if (std::any_of(out->objects.begin(), out->objects.end(), [&](const ObjectDetection& o) {
          return o.semantic_class == d.semantic_class && overlaps(o, d);
        }))
      continue;
    const double extent = std::max(w, h);
    const double radius = options.keypoint_search_cells + 0.1 * extent / kOutputStride;
    for (int slot = 0; slot < KeypointSlotsOf(d.semantic_class); ++slot) {
      const double ku =
          centre.x() + extent * maps.Regression(kKeypointFromCentre + 2 * slot, p.y, p.x);
      const double kv =
          centre.y() + extent * maps.Regression(kKeypointFromCentre + 2 * slot + 1, p.y, p.x);
      const std::optional<Eigen::Vector2d> k =
          KeypointNear(maps, slot, CellOf(ku), CellOf(kv), radius, options.keypoint_threshold);
      if (k && InImage(*k, width, height))
        d.keypoints.push_back({slot, *k, options.object_sigma_px});
    }
    out->objects.push_back(std::move(d));
  }
}

// Contours, row by row from the bottom: each row's peaks along the row join the contour whose
// last sample (a row or two below) they continue, nearest first.
void DecodeLanes(const HeadMaps& maps,
                 int width,
                 int height,
                 const DecodeOptions& options,
                 FrameDetections* out) {
  struct Contour {
    int channel;
    std::vector<Eigen::Vector2d> cells;  // (x, y)
    double slope = 0.0;                  // x per row upwards
    bool open = true;
  };
  for (int lc = 0; lc < 4; ++lc) {
    const int channel = kLaneHeat + lc;
    std::vector<Contour> contours;
    for (int y = maps.height - 1; y >= 0; --y) {
      std::vector<Peak> row;
      for (int x = 0; x < maps.width; ++x) {
        const float v = maps.Heat(channel, y, x);
        if (v < options.lane_threshold) continue;
        if (x > 0 && maps.Heat(channel, y, x - 1) > v) continue;
        if (x + 1 < maps.width && maps.Heat(channel, y, x + 1) >= v) continue;
        row.push_back({v, x, y});
      }
      // Each peak continues the contour it lies nearest (in the order of all such distances),
      // or starts one.
      struct Link {
        double distance;
        int peak, contour;
      };
      std::vector<Link> links;
      std::vector<double> xs(row.size());
      for (size_t k = 0; k < row.size(); ++k) {
        xs[k] = row[k].x + maps.Regression(kLaneOffset + lc, y, row[k].x);
        for (size_t i = 0; i < contours.size(); ++i) {
          const Contour& c = contours[i];
          if (!c.open) continue;
          const Eigen::Vector2d& last = c.cells.back();
          const double rows = last.y() - y;
          if (rows < 1 || rows > 1 + options.lane_max_gap_rows) continue;
          // A contour of one cell has no slope yet: near the camera a line crosses several
          // cells a row.
          const double reach =
              c.cells.size() == 1 ? options.lane_first_link_cells : options.lane_link_cells;
          const double d = std::abs(last.x() + c.slope * rows - xs[k]);
          if (d <= reach) links.push_back({d, static_cast<int>(k), static_cast<int>(i)});
        }
      }
      std::stable_sort(links.begin(), links.end(),
                       [](const Link& a, const Link& b) { return a.distance < b.distance; });
      std::vector<bool> peak_used(row.size(), false), contour_used(contours.size(), false);
      for (const Link& l : links) {
        if (peak_used[l.peak] || contour_used[l.contour]) continue;
        peak_used[l.peak] = contour_used[l.contour] = true;
        Contour& c = contours[l.contour];
        const Eigen::Vector2d& last = c.cells.back();
        const double step = (xs[l.peak] - last.x()) / (last.y() - y);
        c.slope = c.cells.size() == 1 ? step : 0.5 * (c.slope + step);
        c.cells.emplace_back(xs[l.peak], y);
      }
      for (size_t k = 0; k < row.size(); ++k)
        if (!peak_used[k]) contours.push_back({lc, {Eigen::Vector2d(xs[k], y)}});
      for (Contour& c : contours)
        if (c.open && c.cells.back().y() - y > options.lane_max_gap_rows) c.open = false;
    }
    for (const Contour& c : contours) {
      if (static_cast<int>(c.cells.size()) < options.min_lane_samples) continue;
      LaneDetection d;
      d.semantic_class = lc >= 2 ? SemanticClass::kLaneDashed : SemanticClass::kLaneSolid;
      d.left_edge = lc % 2 == 0;
      d.sigma_px = options.lane_sigma_px;
      for (const Eigen::Vector2d& cell : c.cells) {
        const Eigen::Vector2d p(PixelOf(cell.x()), PixelOf(cell.y()));
        if (InImage(p, width, height)) d.samples.push_back(p);
      }
      if (static_cast<int>(d.samples.size()) < options.min_lane_samples) continue;
      d.lane_id = static_cast<int>(out->lanes.size());
      out->lanes.push_back(std::move(d));
    }
  }
}

// Left and right corners of one end side by side on one row, mutually nearest: the two corners
// of a dash end, the left one of index 0 at the near end, 1 at the far end.
void DecodeCorners(const HeadMaps& maps,
                   int width,
                   int height,
                   const DecodeOptions& options,
                   FrameDetections* out) {
  const auto lane_near = [&](const Eigen::Vector2d& p) {
    int best = -1;
    double best_d = 2.0 * kOutputStride;
    for (const LaneDetection& l : out->lanes) {
      if (l.semantic_class != SemanticClass::kLaneDashed) continue;
      for (const Eigen::Vector2d& s : l.samples) {
        const double d = (s - p).norm();
        if (d < best_d) best_d = d, best = l.lane_id;
      }
    }
    return best;
  };
  for (const bool near_end : {true, false}) {
    std::vector<Eigen::Vector2d> corners[2];  // left, right
    for (int side = 0; side < 2; ++side) {
      const int c = CornerChannel(near_end, side == 0);
      for (const Peak& p : Peaks(maps, kCornerHeat + c, options.corner_threshold)) {
        const Eigen::Vector2d px(
            PixelOf(p.x + maps.Regression(kCornerOffset + 2 * c, p.y, p.x)),
            PixelOf(p.y + maps.Regression(kCornerOffset + 2 * c + 1, p.y, p.x)));
        if (InImage(px, width, height)) corners[side].push_back(px);
      }
    }
    struct Candidate {
      double distance;
      int left, right;
    };
    std::vector<Candidate> candidates;
    for (size_t a = 0; a < corners[0].size(); ++a) {
      for (size_t b = 0; b < corners[1].size(); ++b) {
        const Eigen::Vector2d d = corners[1][b] - corners[0][a];
        if (d.x() < 0.0 || d.x() > options.corner_pair_max_px ||
            std::abs(d.y()) > std::max(2.5, d.x()))
          continue;
        candidates.push_back({d.norm(), static_cast<int>(a), static_cast<int>(b)});
      }
    }
    std::stable_sort(
        candidates.begin(), candidates.end(),
        [](const Candidate& x, const Candidate& y) { return x.distance < y.distance; });
    std::vector<bool> left_used(corners[0].size(), false), right_used(corners[1].size(), false);
    for (const Candidate& c : candidates) {
      if (left_used[c.left] || right_used[c.right]) continue;
      left_used[c.left] = right_used[c.right] = true;
      LaneCornerPair pair;
      const int left_index = near_end ? 0 : 1;
      pair.corners = {
          KeypointDetection{left_index, corners[0][c.left], options.corner_sigma_px},
          KeypointDetection{1 - left_index, corners[1][c.right], options.corner_sigma_px}};
      pair.lane_id = lane_near(0.5 * (corners[0][c.left] + corners[1][c.right]));
      out->corner_pairs.push_back(pair);
    }
  }
}

}  // namespace

std::string DecodeOptions::Check() const {
  for (double t : {object_threshold, keypoint_threshold, lane_threshold, corner_threshold})
    if (!(t > 0.0 && t < 1.0)) return "thresholds: expected in (0, 1)";
  if (!(keypoint_search_cells > 0 && lane_link_cells > 0 && corner_pair_max_px > 0))
    return "distances: expected > 0";
  if (lane_max_gap_rows < 0 || min_lane_samples < 1 || max_objects < 1)
    return "counts: expected a gap >= 0, >= 1 lane sample, >= 1 object";
  return "";
}

FrameDetections DecodeHeads(const HeadMaps& maps,
                            int image_width,
                            int image_height,
                            const DecodeOptions& options) {
  FrameDetections out;
  DecodeObjects(maps, image_width, image_height, options, &out);
  DecodeLanes(maps, image_width, image_height, options, &out);
  DecodeCorners(maps, image_width, image_height, options, &out);
  return out;
}

}  // namespace semroad::learned
