#include "core/eval/perception_eval.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/check.h"
#include "core/common/file_io.h"
#include "core/eval/tracking_eval.h"
#include "core/geometry/polyline.h"
#include "core/io/dataset.h"
#include "core/tracking/frame_motion.h"
#include "core/tracking/frame_tracker.h"

namespace semroad {
namespace {

// IoU of two boxes each grown by `margin` pixels: the box of a thin pole is a few pixels wide,
// and one pixel of box error must not decide whether it was found.
double Iou(std::array<double, 4> a, std::array<double, 4> b, double margin) {
  for (std::array<double, 4>* box : {&a, &b}) {
    (*box)[0] -= margin;
    (*box)[1] -= margin;
    (*box)[2] += margin;
    (*box)[3] += margin;
  }
  const double w = std::min(a[2], b[2]) - std::max(a[0], b[0]) + 1.0;
  const double h = std::min(a[3], b[3]) - std::max(a[1], b[1]) + 1.0;
  if (w <= 0.0 || h <= 0.0) return 0.0;
  const double area_a = (a[2] - a[0] + 1.0) * (a[3] - a[1] + 1.0);
  const double area_b = (b[2] - b[0] + 1.0) * (b[3] - b[1] + 1.0);
  return w * h / (area_a + area_b - w * h);
}

// Distance from a point to a set of polylines (a single point counts as a polyline).
double PolylinesDistance(const Eigen::Vector2d& p,
                         const std::vector<std::vector<Eigen::Vector2d>>& lines) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& line : lines) best = std::min(best, PolylineDistance(p, line));
  return best;
}

// Objects worth asking for and those too small or hidden to count either way.
struct ObjectTruths {
  std::vector<const ObjectLabel*> asked, ignored;
};

ObjectTruths SplitObjectLabels(const FrameLabels& labels, const PerceptionEvalOptions& options) {
  ObjectTruths out;
  for (const ObjectLabel& o : labels.objects) {
    const int visible = static_cast<int>(std::count_if(
        o.keypoints.begin(), o.keypoints.end(), [](const KeypointLabel& k) { return k.visible; }));
    (o.visible_px >= options.min_visible_px && visible >= options.min_visible_keypoints
         ? out.asked
         : out.ignored)
        .push_back(&o);
  }
  return out;
}

std::array<double, 4> BoxOf(const ObjectLabel& o) {
  return {static_cast<double>(o.box[0]), static_cast<double>(o.box[1]),
          static_cast<double>(o.box[2]), static_cast<double>(o.box[3])};
}

// Greedy matching by IoU within a class, highest first: for each asked label, its detection or
// -1.
std::vector<int> MatchObjects(const std::vector<const ObjectLabel*>& truths,
                              const FrameDetections& detections,
                              const PerceptionEvalOptions& options) {
  struct Pair {
    double iou;
    size_t truth, detection;
  };
  std::vector<Pair> pairs;
  for (size_t t = 0; t < truths.size(); ++t) {
    for (size_t d = 0; d < detections.objects.size(); ++d) {
      if (detections.objects[d].semantic_class != truths[t]->semantic_class) continue;
      const double iou = Iou(BoxOf(*truths[t]), detections.objects[d].box, options.box_margin_px);
      if (iou >= options.min_box_iou) pairs.push_back({iou, t, d});
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const Pair& a, const Pair& b) { return a.iou > b.iou; });
  std::vector<int> match(truths.size(), -1);
  std::vector<bool> detection_used(detections.objects.size(), false);
  for (const Pair& p : pairs) {
    if (match[p.truth] >= 0 || detection_used[p.detection]) continue;
    match[p.truth] = static_cast<int>(p.detection);
    detection_used[p.detection] = true;
  }
  return match;
}

void AddFrame(const FrameLabels& labels,
              const FrameDetections& detections,
              const PerceptionEvalOptions& options,
              GroupTable* table) {
  const ObjectTruths split = SplitObjectLabels(labels, options);
  const std::vector<const ObjectLabel*>& truths = split.asked;
  const std::vector<const ObjectLabel*>& ignored = split.ignored;
  const std::vector<int> match = MatchObjects(truths, detections, options);
  std::vector<bool> detection_used(detections.objects.size(), false);
  for (size_t t = 0; t < truths.size(); ++t) {
    if (match[t] < 0) continue;
    detection_used[match[t]] = true;
    const ObjectLabel& truth = *truths[t];
    GroupStats& g = (*table)[static_cast<int>(GroupOfClass(truth.semantic_class))];
    g.true_positives += 1;
    g.labels_found += 1;
    g.CountLabel(truth.distance_m, true);
    for (const KeypointDetection& k : detections.objects[match[t]].keypoints) {
      for (const KeypointLabel& l : truth.keypoints) {
        if (l.index == k.index && l.visible) g.errors_px.push_back((k.pixel - l.pixel).norm());
      }
    }
  }
  for (size_t t = 0; t < truths.size(); ++t) {
    if (match[t] >= 0) continue;
    GroupStats& g = (*table)[static_cast<int>(GroupOfClass(truths[t]->semantic_class))];
    g.false_negatives += 1;
    g.CountLabel(truths[t]->distance_m, false);
  }
  for (size_t d = 0; d < detections.objects.size(); ++d) {
    if (detection_used[d]) continue;
    // Detections of things too small or hidden to ask for count neither way.
    const ObjectDetection& det = detections.objects[d];
    const bool on_ignored = std::any_of(ignored.begin(), ignored.end(), [&](const ObjectLabel* o) {
      return o->semantic_class == det.semantic_class &&
             Iou(BoxOf(*o), det.box, options.box_margin_px) >= options.min_box_iou;
    });
    if (!on_ignored)
      (*table)[static_cast<int>(GroupOfClass(det.semantic_class))].false_positives += 1;
  }

  // Lane samples: the labelled contours' visible runs against the detected polylines. Samples
  // beyond max_depth_m are not asked for, and detections on them count neither way.
  std::vector<std::vector<Eigen::Vector2d>> truth_lines, far_lines, detected_lines;
  std::vector<std::vector<double>> truth_depths;  // of each sample of truth_lines
  for (const LaneLabel& l : labels.lanes) {
    for (const auto& run : VisibleRuns(l, options.min_lane_samples, options.max_depth_m)) {
      truth_lines.emplace_back();
      truth_depths.emplace_back();
      for (const KeypointLabel& sample : run) {
        truth_lines.back().push_back(sample.pixel);
        truth_depths.back().push_back(sample.depth_m);
      }
    }
    std::vector<Eigen::Vector2d> far;
    for (const KeypointLabel& s : l.samples) {
      if (s.visible && s.depth_m > options.max_depth_m) far.push_back(s.pixel);
    }
    if (!far.empty()) far_lines.push_back(std::move(far));
  }
  for (const LaneDetection& d : detections.lanes) detected_lines.push_back(d.samples);
  GroupStats& lanes = (*table)[static_cast<int>(PerceptionGroup::kLaneSamples)];
  for (const auto& line : detected_lines) {
    for (const Eigen::Vector2d& p : line) {
      const double e = PolylinesDistance(p, truth_lines);
      if (e <= options.match_px) {
        lanes.true_positives += 1;
        lanes.errors_px.push_back(e);
      } else if (PolylinesDistance(p, far_lines) > options.match_px) {
        lanes.false_positives += 1;
      }
    }
  }
  for (size_t i = 0; i < truth_lines.size(); ++i) {
    for (size_t k = 0; k < truth_lines[i].size(); ++k) {
      const bool found = PolylinesDistance(truth_lines[i][k], detected_lines) <= options.match_px;
      (found ? lanes.labels_found : lanes.false_negatives) += 1;
      lanes.CountLabel(truth_depths[i][k], found);
    }
  }

  // Corners: the labelled pairs (both corners of a dash end in view) against the detected ones.
  std::vector<Eigen::Vector2d> truth_corners, far_corners;
  std::vector<double> truth_corner_depths;
  for (const CornerLabel& a : labels.corners) {
    if (!a.point.visible) continue;
    if (a.point.depth_m > options.max_depth_m) {
      far_corners.push_back(a.point.pixel);
      continue;
    }
    const int partner = a.corner == 0 ? 1 : a.corner == 1 ? 0 : a.corner == 2 ? 3 : 2;
    const bool pair =
        std::any_of(labels.corners.begin(), labels.corners.end(), [&](const CornerLabel& b) {
          return b.lane_id == a.lane_id && b.dash == a.dash && b.corner == partner &&
                 b.point.visible;
        });
    if (pair) {
      truth_corners.push_back(a.point.pixel);
      truth_corner_depths.push_back(a.point.depth_m);
    }
  }
  GroupStats& corners = (*table)[static_cast<int>(PerceptionGroup::kLaneCorners)];
  std::vector<bool> corner_used(truth_corners.size(), false);
  for (const LaneCornerPair& pair : detections.corner_pairs) {
    for (const KeypointDetection& k : pair.corners) {
      double best = options.match_px;
      int best_i = -1;
      for (size_t i = 0; i < truth_corners.size(); ++i) {
        const double e = (truth_corners[i] - k.pixel).norm();
        if (!corner_used[i] && e <= best) {
          best = e;
          best_i = static_cast<int>(i);
        }
      }
      if (best_i < 0) {
        const bool on_far = std::any_of(
            far_corners.begin(), far_corners.end(),
            [&](const Eigen::Vector2d& c) { return (c - k.pixel).norm() <= options.match_px; });
        if (!on_far) corners.false_positives += 1;
      } else {
        corner_used[best_i] = true;
        corners.true_positives += 1;
        corners.labels_found += 1;
        corners.errors_px.push_back(best);
      }
    }
  }
  corners.false_negatives += std::count(corner_used.begin(), corner_used.end(), false);
  for (size_t i = 0; i < truth_corners.size(); ++i)
    corners.CountLabel(truth_corner_depths[i], corner_used[i]);
}

cv::Mat Histogram(const GroupStats& g, const std::string& title) {
  constexpr int kBins = 24;
  constexpr double kBinPx = 0.25;
  std::array<int64_t, kBins + 1> counts{};  // the last bin holds everything beyond 6 px
  for (double e : g.errors_px) counts[std::min(kBins, static_cast<int>(e / kBinPx))] += 1;
  const int64_t peak = std::max<int64_t>(1, *std::max_element(counts.begin(), counts.end()));
  const int width = 640, height = 360, left = 60, bottom = 50, top = 40;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar::all(255));
  const double bar = (width - left - 20.0) / (kBins + 1);
  for (int b = 0; b <= kBins; ++b) {
    const int h = static_cast<int>((height - bottom - top) * counts[b] / static_cast<double>(peak));
    cv::rectangle(image, cv::Point(left + static_cast<int>(b * bar) + 1, height - bottom - h),
                  cv::Point(left + static_cast<int>((b + 1) * bar) - 1, height - bottom),
                  b == kBins ? cv::Scalar(80, 80, 200) : cv::Scalar(180, 120, 40), cv::FILLED);
  }
  cv::line(image, {left, height - bottom}, {width - 20, height - bottom}, cv::Scalar::all(0));
  for (int px = 0; px <= 6; ++px) {
    const int x = left + static_cast<int>(px / kBinPx * bar);
    cv::putText(image, std::to_string(px), {x - 4, height - bottom + 18}, cv::FONT_HERSHEY_SIMPLEX,
                0.45, cv::Scalar::all(0), 1, cv::LINE_AA);
  }
  cv::putText(image, "pixel error (last bar: > 6 px)", {left + 150, height - 12},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar::all(0), 1, cv::LINE_AA);
  char caption[160];
  std::snprintf(caption, sizeof(caption), "%s: %zu errors, median %.3f px, mean %.3f px",
                title.c_str(), g.errors_px.size(), g.median_error_px(), g.mean_error_px());
  cv::putText(image, caption, {left, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar::all(0), 1,
              cv::LINE_AA);
  cv::putText(image, std::to_string(peak), {5, top + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar::all(0), 1, cv::LINE_AA);
  return image;
}

// Lane stripes are numbered line * kStripesPerLine + the index of the dash's far end.
constexpr int64_t kStripesPerLine = 1000000;
// A lane sample names a stripe only when every other stripe is this much farther from it: a
// detector's error is a fraction of a pixel (Table I: 0.52 px median).
constexpr double kVoteMarginPx = 1.0;

// JSON null for NaN (no data), else the number.
nlohmann::json Number(double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); }

// The distance driven between two times, from the ground-truth states (0 without them).
double DistanceDriven(const Dataset& d, int64_t t0_ns, int64_t t1_ns) {
  const auto at = [&](int64_t t) {
    const auto it =
        std::lower_bound(d.ground_truth.begin(), d.ground_truth.end(), t,
                         [](const GroundTruthState& s, int64_t time) { return s.t_ns < time; });
    return it == d.ground_truth.end() ? d.ground_truth.back().p_world_imu : it->p_world_imu;
  };
  if (d.ground_truth.empty()) return 0.0;
  return (at(t1_ns) - at(t0_ns)).norm();
}

}  // namespace

const char* PerceptionGroupName(PerceptionGroup g) {
  static const char* kNames[] = {"poles", "signs", "ground", "lane_samples", "lane_corners"};
  return kNames[static_cast<int>(g)];
}

PerceptionGroup GroupOfClass(SemanticClass c) {
  switch (c) {
    case SemanticClass::kStreetLamp:
    case SemanticClass::kTrafficLight:
      return PerceptionGroup::kPoles;
    case SemanticClass::kSignPole:
      return PerceptionGroup::kSigns;
    case SemanticClass::kLaneSolid:
    case SemanticClass::kLaneDashed:
      return PerceptionGroup::kLaneSamples;
    default:
      return PerceptionGroup::kGround;
  }
}

std::string PerceptionEvalOptions::Check() const {
  if (min_visible_px < 0 || min_visible_keypoints < 0) return "minimum sizes: expected >= 0";
  if (min_lane_samples < 2) return "min_lane_samples: expected >= 2";
  if (!(min_box_iou > 0.0 && min_box_iou <= 1.0)) return "min_box_iou: expected in (0, 1]";
  if (!(match_px > 0.0)) return "match_px: expected > 0";
  if (!(max_depth_m > 0.0)) return "max_depth_m: expected > 0";
  return "";
}

double GroupStats::precision() const {
  const int64_t n = true_positives + false_positives;
  return n > 0 ? static_cast<double>(true_positives) / n : std::nan("");
}
double GroupStats::recall() const {
  const int64_t n = labels_found + false_negatives;
  return n > 0 ? static_cast<double>(labels_found) / n : std::nan("");
}
int RecallBinOf(double distance_m) {
  int bin = 0;
  while (bin + 1 < kRecallBins && distance_m >= kRecallBinEdgesM[bin]) ++bin;
  return bin;
}
double GroupStats::recall_in_bin(int bin) const {
  return asked_by_distance[bin] > 0
             ? static_cast<double>(found_by_distance[bin]) / asked_by_distance[bin]
             : std::nan("");
}
void GroupStats::CountLabel(double distance_m, bool found) {
  const int bin = RecallBinOf(distance_m);
  asked_by_distance[bin] += 1;
  found_by_distance[bin] += found ? 1 : 0;
}
double GroupStats::mean_error_px() const {
  if (errors_px.empty()) return std::nan("");
  return std::accumulate(errors_px.begin(), errors_px.end(), 0.0) / errors_px.size();
}
double GroupStats::median_error_px() const {
  if (errors_px.empty()) return std::nan("");
  std::vector<double> e = errors_px;
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  return e[e.size() / 2];
}
void GroupStats::Merge(const GroupStats& o) {
  true_positives += o.true_positives;
  false_positives += o.false_positives;
  false_negatives += o.false_negatives;
  labels_found += o.labels_found;
  errors_px.insert(errors_px.end(), o.errors_px.begin(), o.errors_px.end());
  for (int b = 0; b < kRecallBins; ++b) {
    asked_by_distance[b] += o.asked_by_distance[b];
    found_by_distance[b] += o.found_by_distance[b];
  }
}

PerceptionEvaluator::PerceptionEvaluator(const PerceptionEvalOptions& options) : options_(options) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
}

DetectionTruthIds TruthIdsOf(const FrameLabels& labels,
                             const FrameDetections& detections,
                             const PerceptionEvalOptions& options) {
  DetectionTruthIds ids;
  ids.objects.assign(detections.objects.size(), -1);
  const ObjectTruths split = SplitObjectLabels(labels, options);
  const std::vector<int> match = MatchObjects(split.asked, detections, options);
  for (size_t t = 0; t < match.size(); ++t) {
    if (match[t] >= 0) ids.objects[match[t]] = split.asked[t]->instance_id;
  }

  // Lanes: the painted stripe (the line, and for dashed lines the dash) with the most samples
  // within match_px. The two contours of one line count as one: far away or seen at a grazing
  // angle they lie closer than match_px, and no judge can tell them apart. A dash is a run of
  // consecutive sample indices in the label, which lists the dash's samples whether they are
  // visible or not.
  std::vector<std::pair<int64_t, std::vector<Eigen::Vector2d>>> stripes;
  for (const LaneLabel& l : labels.lanes) {
    // A dash is named by the index of its far end: the near end's samples leave the list once
    // they pass behind the camera, the far end's only beyond the label range.
    const bool dashed = l.semantic_class == SemanticClass::kLaneDashed;
    for (size_t first = 0; first < l.samples.size();) {
      size_t last = first;
      while (dashed && last + 1 < l.samples.size() &&
             l.samples[last + 1].index == l.samples[last].index + 1)
        ++last;
      if (!dashed) last = l.samples.size() - 1;
      const int64_t id = static_cast<int64_t>(l.instance_id) * kStripesPerLine +
                         (dashed ? l.samples[last].index : 0);
      std::vector<Eigen::Vector2d> pixels;
      for (size_t k = first; k <= last; ++k) {
        // Beyond max_depth_m the two contours of one line merge into a pixel or two.
        const KeypointLabel& sample = l.samples[k];
        if (sample.visible && sample.depth_m <= options.max_depth_m) pixels.push_back(sample.pixel);
      }
      if (!pixels.empty()) stripes.push_back({id, std::move(pixels)});
      first = last + 1;
    }
  }
  for (const LaneDetection& d : detections.lanes) {
    std::map<int64_t, int> votes;
    for (const Eigen::Vector2d& p : d.samples) {
      // A sample names the stripe nearest to it within match_px, unless another lies less than
      // a pixel farther (lines converging far away, the two lines of a double line).
      int64_t near_id = -1;
      double nearest = options.match_px, second = std::numeric_limits<double>::infinity();
      for (const auto& [id, line] : stripes) {
        const double distance = PolylineDistance(p, line);
        if (id == near_id) {
          nearest = std::min(nearest, distance);
        } else if (distance <= nearest) {
          if (near_id >= 0) second = nearest;
          nearest = distance;
          near_id = id;
        } else {
          second = std::min(second, distance);
        }
      }
      if (near_id >= 0 && second >= nearest + kVoteMarginPx) votes[near_id] += 1;
    }
    // The line the most samples voted for, and every stripe of it they lie on; fewer votes than
    // a label needs to be asked for (samples beyond max_depth_m do not vote) judge nothing.
    int64_t id = -1;
    int most = options.min_lane_samples - 1;
    for (const auto& [key, n] : votes) {
      if (n > most) {
        most = n;
        id = key;
      }
    }
    std::vector<int64_t> stripes_of_line;
    for (const auto& [key, n] : votes) {
      if (id >= 0 && key / kStripesPerLine == id / kStripesPerLine) stripes_of_line.push_back(key);
    }
    ids.lanes.push_back(id >= 0 ? id / kStripesPerLine : -1);
    ids.lane_stripes.push_back(std::move(stripes_of_line));
  }

  // Corner pairs: the dash end of the labelled corner near the pair's first corner, of its
  // index and of the end the pair is (near or far: the end whose labelled corners lie in the
  // pair's order across the image), unless corners of two such ends lie that near (dashes far
  // away). Far away a 2-6 m dash is a few pixels long, and its other end's corner of the same
  // index, diagonally across it, must not name the pair.
  const auto partner_of = [&](const CornerLabel& c) -> const CornerLabel* {
    const int around = c.corner ^ 1;  // 0-1 and 2-3 share an end
    for (const CornerLabel& p : labels.corners)
      if (p.lane_id == c.lane_id && p.dash == c.dash && p.corner == around) return &p;
    return nullptr;
  };
  for (const LaneCornerPair& pair : detections.corner_pairs) {
    int64_t id = -1;
    bool ambiguous = false;
    for (const CornerLabel& c : labels.corners) {
      const double e = (c.point.pixel - pair.corners[0].pixel).norm();
      if (!c.point.visible || c.point.depth_m > options.max_depth_m || e > options.match_px ||
          DashCornerIndex(c.corner) != pair.corners[0].index)
        continue;
      if (const CornerLabel* p = partner_of(c)) {
        // As LaneCornerPair::NearEnd: the near end shows its index 0 on the image's left.
        const CornerLabel& zero = DashCornerIndex(c.corner) == 0 ? c : *p;
        const CornerLabel& one = &zero == &c ? *p : c;
        if ((zero.point.pixel.x() < one.point.pixel.x()) != pair.NearEnd()) continue;
      }
      const int64_t end = 2 * (static_cast<int64_t>(c.lane_id) * 100000 + c.dash) + (c.corner >= 2);
      ambiguous = ambiguous || (id >= 0 && id != end);
      id = end;
    }
    ids.corner_pairs.push_back(ambiguous ? -1 : id);
  }
  return ids;
}

void PerceptionEvaluator::Add(const FrameLabels& labels, const FrameDetections& detections) {
  GroupTable frame;
  AddFrame(labels, detections, options_, &frame);
  GroupTable& preset = by_appearance_[labels.appearance.empty() ? "unknown" : labels.appearance];
  for (int g = 0; g < kPerceptionGroups; ++g) {
    overall_[g].Merge(frame[g]);
    preset[g].Merge(frame[g]);
  }
  frames_ += 1;
}

std::string PerceptionTableMarkdown(const PerceptionEvaluator& e, const std::string& title) {
  std::string out = "# " + title + "\n\n";
  const auto table = [&](const GroupTable& t, const std::string& heading) {
    out += "## " + heading +
           "\n\n| | poles | signs | ground | lane samples | lane corners "
           "|\n|---|---|---|---|---|---|\n";
    const auto row = [&](const char* name, auto value, const char* format) {
      out += std::string("| ") + name;
      for (const GroupStats& g : t) {
        char cell[32];
        const double v = value(g);
        std::snprintf(cell, sizeof(cell), format, v);
        out += std::isnan(v) ? " | -" : cell;
      }
      out += " |\n";
    };
    row(
        "precision %", [](const GroupStats& g) { return 100.0 * g.precision(); }, " | %.1f");
    row(
        "recall %", [](const GroupStats& g) { return 100.0 * g.recall(); }, " | %.1f");
    row(
        "mean px error", [](const GroupStats& g) { return g.mean_error_px(); }, " | %.3f");
    row(
        "median px error", [](const GroupStats& g) { return g.median_error_px(); }, " | %.3f");
    row(
        "true positives", [](const GroupStats& g) { return static_cast<double>(g.true_positives); },
        " | %.0f");
    for (int b = 0; b < kRecallBins; ++b) {
      char name[48];
      if (b + 1 < kRecallBins) {
        std::snprintf(name, sizeof(name), "recall %% at %.0f-%.0f m (labels)",
                      b == 0 ? 0.0 : kRecallBinEdgesM[b - 1], kRecallBinEdgesM[b]);
      } else {
        std::snprintf(name, sizeof(name), "recall %% beyond %.0f m (labels)",
                      kRecallBinEdgesM[b - 1]);
      }
      out += std::string("| ") + name;
      for (const GroupStats& g : t) {
        char cell[48];
        if (g.asked_by_distance[b] == 0) {
          std::snprintf(cell, sizeof(cell), " | -");
        } else {
          std::snprintf(cell, sizeof(cell), " | %.1f (%lld)", 100.0 * g.recall_in_bin(b),
                        static_cast<long long>(g.asked_by_distance[b]));
        }
        out += cell;
      }
      out += " |\n";
    }
    out += "\n";
  };
  table(e.overall(), "All frames (" + std::to_string(e.frames()) + ")");
  for (const auto& [preset, t] : e.by_appearance()) table(t, preset);
  return out;
}

std::string PerceptionResultsJson(const PerceptionEvaluator& e,
                                  const TrackingEvaluator* tracking,
                                  const std::string& detector) {
  nlohmann::json j;
  j["detector"] = detector;
  j["frames"] = e.frames();
  const auto groups = [](const GroupTable& t) {
    nlohmann::json out;
    for (int g = 0; g < kPerceptionGroups; ++g) {
      const GroupStats& s = t[g];
      out[PerceptionGroupName(static_cast<PerceptionGroup>(g))] = {
          {"precision", Number(s.precision())},
          {"recall", Number(s.recall())},
          {"mean_px_error", Number(s.mean_error_px())},
          {"median_px_error", Number(s.median_error_px())},
          {"true_positives", s.true_positives},
          {"false_positives", s.false_positives},
          {"false_negatives", s.false_negatives},
          {"labels_found", s.labels_found}};
      nlohmann::json& bins =
          out[PerceptionGroupName(static_cast<PerceptionGroup>(g))]["recall_by_distance"];
      bins = nlohmann::json::array();
      for (int b = 0; b < kRecallBins; ++b) {
        bins.push_back(
            {{"from_m", b == 0 ? 0.0 : kRecallBinEdgesM[b - 1]},
             {"to_m", b + 1 < kRecallBins ? nlohmann::json(kRecallBinEdgesM[b]) : nlohmann::json()},
             {"labels", s.asked_by_distance[b]},
             {"recall", Number(s.recall_in_bin(b))}});
      }
    }
    return out;
  };
  j["overall"] = groups(e.overall());
  for (const auto& [preset, t] : e.by_appearance()) j["by_appearance"][preset] = groups(t);
  if (tracking != nullptr) {
    j["tracking"]["distance_m"] = tracking->distance_m();
    for (int g = 0; g < kPerceptionGroups; ++g) {
      const TrackingStats& s = tracking->table()[g];
      const auto group = static_cast<PerceptionGroup>(g);
      j["tracking"][PerceptionGroupName(group)] = {
          {"association_precision", Number(s.association_precision())},
          {"links", s.links},
          {"id_switches", s.id_switches},
          {"id_switches_per_100m", Number(tracking->IdSwitchesPer100m(group))}};
    }
  }
  return j.dump(2) + "\n";
}

Result<PerceptionEvalSummary> RunPerceptionEval(
    const std::string& dataset_dir,
    const std::string& detector_name,
    const std::function<std::unique_ptr<Detector>(const Dataset& dataset)>& make_detector,
    const PerceptionEvalOptions& options,
    const std::string& out_dir,
    std::ostream& progress) {
  Result<std::vector<std::string>> found = DatasetsUnder(dataset_dir);
  if (!found.ok()) return found.error();
  const std::vector<std::string>& datasets = found.value();
  PerceptionEvaluator evaluator(options);
  TrackingEvaluator tracking(options);
  PerceptionEvalSummary summary;
  for (size_t i = 0; i < datasets.size(); ++i) {
    Result<Dataset> dataset = ReadDataset(datasets[i]);
    if (!dataset.ok()) return dataset.error();
    std::unique_ptr<Detector> detector = make_detector(dataset.value());
    const std::string labels_dir = datasets[i] + "/mav0/cam0/labels/";
    progress << "[" << i + 1 << "/" << datasets.size() << "] " << datasets[i] << ": "
             << dataset->frames.size() << " frames" << std::flush;
    const FrameMotion motion(dataset.value());
    FrameTracker tracker(dataset->camera_calibration.camera,
                         GroundPlaneFromExtrinsics(dataset->camera_calibration.T_body_cam));
    tracking.StartDrive();
    bool track = true;
    int64_t prev_t_ns = -1;
    for (const CameraFrame& f : dataset->frames) {
      const std::string label_path = labels_dir + std::to_string(f.t_ns) + ".json";
      Result<std::string> text = ReadFile(label_path);
      if (!text.ok())
        return Error{label_path + ": no labels for this frame (render the dataset with frames)"};
      Result<FrameLabels> labels = ParseLabels(text.value(), label_path);
      if (!labels.ok()) return labels.error();
      // The tracker follows pole keypoints and corners by optical flow, so it needs the image
      // even when the detector does not.
      const std::string image_path = datasets[i] + "/mav0/cam0/data/" + f.filename;
      cv::Mat image;
      if (detector->NeedsImage() || track) {
        image = cv::imread(image_path, cv::IMREAD_COLOR);
        if (image.empty() && detector->NeedsImage())
          return Error{image_path + ": cannot read the frame"};
        if (image.empty()) {
          progress << " (no images: tracking not judged)";
          track = false;
        }
      }
      Result<FrameDetections> detections = detector->Detect(f.t_ns, image);
      if (!detections.ok()) return detections.error();
      evaluator.Add(labels.value(), detections.value());
      if (!track) continue;
      SE3 T_cam_prevcam = SE3::Identity();
      double distance_m = 0.0;
      if (prev_t_ns >= 0) {
        const Result<SE3> T = motion.CameraMotion(prev_t_ns, f.t_ns);
        if (T.ok()) T_cam_prevcam = T.value();
        distance_m = DistanceDriven(dataset.value(), prev_t_ns, f.t_ns);
      }
      prev_t_ns = f.t_ns;
      const TrackedFrame tracked = tracker.Track(image, detections.value(), T_cam_prevcam);
      tracking.Add(labels.value(), tracked.detections, distance_m);
    }
    progress << std::endl;
    summary.datasets += 1;
  }
  summary.frames = evaluator.frames();
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return Error{out_dir + ": cannot create folder: " + ec.message()};
  if (Status s = WriteFileAtomic(out_dir + "/results.json",
                                 PerceptionResultsJson(evaluator, &tracking, detector_name));
      !s.ok())
    return s.error();
  if (Status s = WriteFileAtomic(
          out_dir + "/table.md",
          PerceptionTableMarkdown(evaluator, "Perception: " + detector_name + " detector") +
              TrackingTableMarkdown(tracking));
      !s.ok())
    return s.error();
  for (int g = 0; g < kPerceptionGroups; ++g) {
    const char* name = PerceptionGroupName(static_cast<PerceptionGroup>(g));
    std::vector<unsigned char> png;
    cv::imencode(".png", Histogram(evaluator.overall()[g], name), png);
    if (Status s = WriteFileAtomic(out_dir + "/error_histogram_" + name + ".png",
                                   std::string(png.begin(), png.end()));
        !s.ok())
      return s.error();
  }
  return summary;
}

}  // namespace semroad
