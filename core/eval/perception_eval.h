#pragma once

// Perception quality against ground-truth labels: the columns of the paper's Table I (poles,
// signs, ground signs, lane samples, lane corners) with precision, recall and pixel errors,
// overall and per appearance preset.

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/io/dataset.h"
#include "core/io/frame_labels.h"
#include "core/perception/detector.h"

namespace semroad {

/// Table I's columns.
enum class PerceptionGroup { kPoles, kSigns, kGround, kLaneSamples, kLaneCorners };
inline constexpr int kPerceptionGroups = 5;
const char* PerceptionGroupName(PerceptionGroup g);  // "poles", "signs", ...
/// The column of an object class: lamps and traffic lights are poles, sign poles are signs,
/// painted arrows, diamonds, stop lines and crosswalks are ground signs.
PerceptionGroup GroupOfClass(SemanticClass c);

struct PerceptionEvalOptions {
  // What a detector can be asked to find (smaller or more hidden things count neither way).
  // One keypoint is enough: a pole passed at a few metres shows only its base, its top and
  // what it carries above the image.
  int min_visible_px = 30;
  int min_visible_keypoints = 1;
  int min_lane_samples = 4;    // consecutive visible samples of a contour
  double max_depth_m = 40.0;   // lane samples and corners further away are too thin to ask for
  double min_box_iou = 0.5;    // a detection and a label of the same class match above this
  double box_margin_px = 3.0;  // both boxes grown by this before the IoU (thin poles)
  double match_px = 3.0;       // lane samples and corners match within this distance
  std::string Check() const;
};

/// Recall is also split by how far the labels are (objects: `distance_m`; lane samples and
/// corners: depth along the optical axis), into bins with these upper edges.
inline constexpr std::array<double, 6> kRecallBinEdgesM = {10.0, 20.0, 30.0, 40.0, 60.0, 1e9};
inline constexpr int kRecallBins = static_cast<int>(kRecallBinEdgesM.size());
int RecallBinOf(double distance_m);

/// Counts and pixel errors of one group.
struct GroupStats {
  // Detections that match a label, detections that match none, labels no detection matches.
  int64_t true_positives = 0, false_positives = 0, false_negatives = 0;
  // Labels some detection matches: the true positives for objects and corners, the labelled
  // samples near a detected contour for lanes (whose detected and labelled samples differ in
  // number). Recall is counted over labels, precision over detections.
  int64_t labels_found = 0;
  std::vector<double> errors_px;  // keypoint, sample or corner errors of the true positives
  // The labels asked for and those found, by distance bin.
  std::array<int64_t, kRecallBins> asked_by_distance{}, found_by_distance{};
  double precision() const;
  double recall() const;
  double recall_in_bin(int bin) const;
  void CountLabel(double distance_m, bool found);
  double mean_error_px() const;
  double median_error_px() const;
  void Merge(const GroupStats& other);
};

using GroupTable = std::array<GroupStats, kPerceptionGroups>;

/// The ground-truth identity of each detection of a frame, to judge tracks with: the label
/// instance an object matched; the painted line most of a lane's samples lie on (either of its
/// contours), with the stripes of that line they lie on (its dashes, or the whole of a solid
/// line); the dash end (lane, dash, start or end) of the labelled corners near a corner pair's
/// first corner. -1 where none, or where two lie within match_px (too crowded to judge).
struct DetectionTruthIds {
  std::vector<int64_t> objects, lanes, corner_pairs;
  std::vector<std::vector<int64_t>> lane_stripes;  // sorted
};
DetectionTruthIds TruthIdsOf(const FrameLabels& labels,
                             const FrameDetections& detections,
                             const PerceptionEvalOptions& options);

/// Accumulates frames of detections against their labels.
class PerceptionEvaluator {
 public:
  explicit PerceptionEvaluator(const PerceptionEvalOptions& options = {});

  /// Matches one frame's detections with its labels (same t_ns).
  void Add(const FrameLabels& labels, const FrameDetections& detections);

  const GroupTable& overall() const { return overall_; }
  /// Per appearance preset, as the labels name it.
  const std::map<std::string, GroupTable>& by_appearance() const { return by_appearance_; }
  int frames() const { return frames_; }

 private:
  PerceptionEvalOptions options_;
  GroupTable overall_;
  std::map<std::string, GroupTable> by_appearance_;
  int frames_ = 0;
};

/// The paper's Table I for these results, as Markdown (overall, then per preset).
std::string PerceptionTableMarkdown(const PerceptionEvaluator& e, const std::string& title);
class TrackingEvaluator;
/// results.json: per group and per preset, precision, recall (fractions), mean and median pixel
/// errors, counts; with `tracking`, its association precision and id switches per group.
std::string PerceptionResultsJson(const PerceptionEvaluator& e,
                                  const TrackingEvaluator* tracking,
                                  const std::string& detector);

struct PerceptionEvalSummary {
  int datasets = 0;
  int frames = 0;
};

/// `semroad eval-perception`: every dataset under `dataset_dir` (the folder itself if it holds
/// mav0/, else its subfolders that do), each frame through the detector `make_detector` builds
/// for that dataset, compared with the labels in mav0/cam0/labels/, and through the tracker
/// (core/tracking) when the dataset has images. Writes results.json, table.md (with the
/// tracking table) and error_histogram_<group>.png into `out_dir`.
Result<PerceptionEvalSummary> RunPerceptionEval(
    const std::string& dataset_dir,
    const std::string& detector_name,
    const std::function<std::unique_ptr<Detector>(const Dataset& dataset)>& make_detector,
    const PerceptionEvalOptions& options,
    const std::string& out_dir,
    std::ostream& progress);

}  // namespace semroad
