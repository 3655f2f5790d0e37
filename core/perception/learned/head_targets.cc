#include "core/perception/learned/head_targets.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"
#include "core/perception/learned/head_layout.h"

namespace semroad::learned {
namespace {

int Round(double cell) { return static_cast<int>(std::floor(cell + 0.5)); }

// A Gaussian peak of value 1 at cell (cx, cy), kept where it is the larger.
void DrawPeak(HeadMaps* maps, int channel, int cx, int cy, double sigma) {
  const int r = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  for (int y = std::max(0, cy - r); y <= std::min(maps->height - 1, cy + r); ++y) {
    for (int x = std::max(0, cx - r); x <= std::min(maps->width - 1, cx + r); ++x) {
      const double d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
      float& h = maps->Heat(channel, y, x);
      h = std::max(h, static_cast<float>(std::exp(-d2 / (2.0 * sigma * sigma))));
    }
  }
}

bool Inside(const HeadMaps& maps, int x, int y) {
  return x >= 0 && y >= 0 && x < maps.width && y < maps.height;
}

// An object's centre is a Gaussian stretched like its box (TTFNet's), so that the centre of a
// tall pole, which only its far ends define, is a ridge along it rather than a cell. Every cell
// where that Gaussian reaches `object_regression_min` carries the box's regressions, so that a
// peak off the centre still finds the box; their weights sum to 1 per object (large objects
// would otherwise outweigh small ones), and where two objects overlap the nearer centre's wins.
void EncodeObject(const ObjectLabel& o,
                  const TargetOptions& options,
                  HeadMaps* maps,
                  std::vector<float>* owner) {
  const int channel = ObjectChannel(o.semantic_class);
  if (channel < 0) return;
  const int visible = static_cast<int>(std::count_if(
      o.keypoints.begin(), o.keypoints.end(), [](const KeypointLabel& k) { return k.visible; }));
  if (o.visible_px < options.min_visible_px || visible < options.min_visible_keypoints) return;
  const double w = o.box[2] - o.box[0] + 1.0, h = o.box[3] - o.box[1] + 1.0;
  if (w <= 0.0 || h <= 0.0) return;
  const double cu = 0.5 * (o.box[0] + o.box[2]), cv = 0.5 * (o.box[1] + o.box[3]);
  const double cx = CellOf(cu), cy = CellOf(cv);
  const int ix = Round(cx), iy = Round(cy);
  if (!Inside(*maps, ix, iy)) return;
  const double sx =
      std::max(options.min_object_sigma_cells, options.object_sigma_per_extent * w / kOutputStride);
  const double sy =
      std::max(options.min_object_sigma_cells, options.object_sigma_per_extent * h / kOutputStride);
  const int rx = std::max(1, static_cast<int>(std::ceil(3.0 * sx)));
  const int ry = std::max(1, static_cast<int>(std::ceil(3.0 * sy)));
  const int x0 = std::max(0, ix - rx), x1 = std::min(maps->width - 1, ix + rx);
  const int y0 = std::max(0, iy - ry), y1 = std::min(maps->height - 1, iy + ry);
  const auto gaussian = [&](int x, int y) {
    const double dx = (x - ix) / sx, dy = (y - iy) / sy;
    return static_cast<float>(std::exp(-0.5 * (dx * dx + dy * dy)));
  };
  double weight_sum = 0.0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (gaussian(x, y) >= options.object_regression_min) weight_sum += gaussian(x, y);

  std::array<const KeypointLabel*, kKeypointSlots> slots{};
  for (const KeypointLabel& k : o.keypoints)
    if (k.visible && k.index >= 0 && k.index < KeypointSlotsOf(o.semantic_class))
      slots[k.index] = &k;
  const double extent = std::max(w, h);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const float g = gaussian(x, y);
      float& heat = maps->Heat(kObjectHeat + channel, y, x);
      heat = std::max(heat, g);
      float& own = (*owner)[static_cast<size_t>(y) * maps->width + x];
      if (g < options.object_regression_min || g <= own) continue;
      own = g;
      const auto set = [&](int c, double value, bool known = true) {
        maps->SetRegression(c, y, x, known ? static_cast<float>(value) : 0.0f,
                            known ? static_cast<float>(g / weight_sum) : 0.0f);
      };
      set(kBoxSize + 0, std::log(w / kOutputStride));
      set(kBoxSize + 1, std::log(h / kOutputStride));
      set(kCentreOffset + 0, cx - x);
      set(kCentreOffset + 1, cy - y);
      for (int slot = 0; slot < kKeypointSlots; ++slot) {
        const KeypointLabel* k = slots[slot];
        set(kKeypointFromCentre + 2 * slot, k ? (k->pixel.x() - cu) / extent : 0.0, k);
        set(kKeypointFromCentre + 2 * slot + 1, k ? (k->pixel.y() - cv) / extent : 0.0, k);
      }
    }
  }
  for (const KeypointLabel* k : slots) {
    if (!k) continue;
    const double kx = CellOf(k->pixel.x()), ky = CellOf(k->pixel.y());
    const int kix = Round(kx), kiy = Round(ky);
    if (!Inside(*maps, kix, kiy)) continue;
    DrawPeak(maps, kKeypointHeat + k->index, kix, kiy, options.keypoint_sigma_cells);
    maps->SetRegression(kKeypointOffset + 0, kiy, kix, static_cast<float>(kx - kix));
    maps->SetRegression(kKeypointOffset + 1, kiy, kix, static_cast<float>(ky - kiy));
  }
}

// A contour is found where it crosses each row of cells: a peak along the row at the crossing,
// with the crossing's sub-cell offset.
void EncodeLane(const LaneLabel& lane, const TargetOptions& options, HeadMaps* maps) {
  const int channel = kLaneHeat + LaneChannel(lane.semantic_class == SemanticClass::kLaneDashed,
                                              lane.left == ContourRecedes(lane));
  const double sigma = options.lane_sigma_cells;
  const int r = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  for (const auto& run : VisibleRuns(lane, options.min_lane_samples, options.max_lane_depth_m)) {
    for (size_t i = 1; i < run.size(); ++i) {
      const double ya = CellOf(run[i - 1].pixel.y()), yb = CellOf(run[i].pixel.y());
      const double xa = CellOf(run[i - 1].pixel.x()), xb = CellOf(run[i].pixel.x());
      const double lo = std::min(ya, yb), hi = std::max(ya, yb);
      for (int y = std::max(0, static_cast<int>(std::ceil(lo)));
           y <= std::min(maps->height - 1, static_cast<int>(std::floor(hi))); ++y) {
        if (y == hi && hi != lo) continue;  // the next segment's first row
        const double t = hi > lo ? (y - ya) / (yb - ya) : 0.0;
        const double x = xa + t * (xb - xa);
        const int ix = Round(x);
        if (!Inside(*maps, ix, y)) continue;
        for (int xx = std::max(0, ix - r); xx <= std::min(maps->width - 1, ix + r); ++xx) {
          float& h = maps->Heat(channel, y, xx);
          h = std::max(h,
                       static_cast<float>(std::exp(-(xx - ix) * (xx - ix) / (2 * sigma * sigma))));
        }
        maps->SetRegression(kLaneOffset + (channel - kLaneHeat), y, ix, static_cast<float>(x - ix));
      }
    }
  }
}

void EncodeCorners(const FrameLabels& labels, const TargetOptions& options, HeadMaps* maps) {
  for (const CornerLabel& a : labels.corners) {
    if (!a.point.visible || a.point.depth_m > options.max_lane_depth_m) continue;
    const int partner = a.corner ^ 1;  // 0-1 and 2-3 share an end
    const auto b =
        std::find_if(labels.corners.begin(), labels.corners.end(), [&](const CornerLabel& c) {
          return c.lane_id == a.lane_id && c.dash == a.dash && c.corner == partner &&
                 c.point.visible;
        });
    if (b == labels.corners.end()) continue;
    const bool left = a.point.pixel.x() <= b->point.pixel.x();
    const bool near_end = DashCornerIndex(left ? a.corner : b->corner) == 0;
    const int channel = CornerChannel(near_end, left);
    const double x = CellOf(a.point.pixel.x()), y = CellOf(a.point.pixel.y());
    const int ix = Round(x), iy = Round(y);
    if (!Inside(*maps, ix, iy)) continue;
    DrawPeak(maps, kCornerHeat + channel, ix, iy, options.keypoint_sigma_cells);
    maps->SetRegression(kCornerOffset + 2 * channel, iy, ix, static_cast<float>(x - ix));
    maps->SetRegression(kCornerOffset + 2 * channel + 1, iy, ix, static_cast<float>(y - iy));
  }
}

}  // namespace

HeadMaps::HeadMaps(int w, int h)
    : width(w),
      height(h),
      heat(static_cast<size_t>(kHeatChannels) * w * h, 0.0f),
      regression(static_cast<size_t>(kRegressionChannels) * w * h, 0.0f),
      regression_weight(static_cast<size_t>(kRegressionChannels) * w * h, 0.0f) {}

void HeadMaps::SetRegression(int c, int y, int x, float value, float weight) {
  const size_t i = (static_cast<size_t>(c) * height + y) * width + x;
  regression[i] = value;
  regression_weight[i] = weight;
}

HeadMaps EncodeTargets(const FrameLabels& labels,
                       int image_width,
                       int image_height,
                       const TargetOptions& options) {
  SEMROAD_CHECK(image_width % kInputMultiple == 0 && image_height % kInputMultiple == 0)
      << image_width << "x" << image_height;
  HeadMaps maps(image_width / kOutputStride, image_height / kOutputStride);
  std::vector<float> owner(static_cast<size_t>(maps.width) * maps.height, 0.0f);
  for (const ObjectLabel& o : labels.objects) EncodeObject(o, options, &maps, &owner);
  for (const LaneLabel& l : labels.lanes) EncodeLane(l, options, &maps);
  EncodeCorners(labels, options, &maps);
  return maps;
}

}  // namespace semroad::learned
