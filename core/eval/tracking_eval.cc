#include "core/eval/tracking_eval.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <set>

namespace semroad {

double TrackingStats::association_precision() const {
  return links > 0 ? static_cast<double>(correct_links) / links : std::nan("");
}

void TrackingStats::Merge(const TrackingStats& o) {
  links += o.links;
  correct_links += o.correct_links;
  id_switches += o.id_switches;
}

TrackingEvaluator::TrackingEvaluator(const PerceptionEvalOptions& options) : options_(options) {}

void TrackingEvaluator::StartDrive() {
  truth_of_track_.clear();
  tracks_of_truth_.clear();
}

void TrackingEvaluator::Observe(const std::vector<Observation>& frame) {
  // Detections of nothing labelled (false positives, things too small to ask for) tell
  // nothing about association; they neither link nor switch.
  std::map<std::pair<int, int64_t>, std::set<int>> tracks_of_truth;
  for (const Observation& o : frame) {
    if (o.track_id < 0 || o.truth_id < 0) continue;
    TrackingStats& s = table_[o.group];
    const auto track = truth_of_track_.find({o.group, o.track_id});
    if (track != truth_of_track_.end()) {
      // The same thing, and for a lane a stripe in common: following a line from one dash to
      // the next is right when the detections cover the whole line, wrong when they are dashes.
      const Observation& before = track->second;
      std::vector<int64_t> common;
      std::set_intersection(before.parts.begin(), before.parts.end(), o.parts.begin(),
                            o.parts.end(), std::back_inserter(common));
      s.links += 1;
      s.correct_links += before.truth_id == o.truth_id && (o.parts.empty() || !common.empty());
    }
    truth_of_track_[{o.group, o.track_id}] = o;
    tracks_of_truth[{o.group, o.truth_id}].insert(o.track_id);
  }
  // A thing may be seen in pieces (a line split by an occluder, its two contours): its id
  // switches when none of the tracks it is seen under now is one it was seen under before.
  for (auto& [key, tracks] : tracks_of_truth) {
    const auto before = tracks_of_truth_.find(key);
    if (before != tracks_of_truth_.end() &&
        std::none_of(tracks.begin(), tracks.end(), [&](int t) { return before->second.count(t); }))
      table_[key.first].id_switches += 1;
    tracks_of_truth_[key] = std::move(tracks);
  }
}

void TrackingEvaluator::Add(const FrameLabels& labels,
                            const FrameDetections& tracked,
                            double distance_m) {
  distance_m_ += distance_m;
  const DetectionTruthIds ids = TruthIdsOf(labels, tracked, options_);
  std::vector<Observation> frame;
  for (size_t i = 0; i < tracked.objects.size(); ++i) {
    const ObjectDetection& o = tracked.objects[i];
    frame.push_back(
        {static_cast<int>(GroupOfClass(o.semantic_class)), o.track_id, ids.objects[i], {}});
  }
  for (size_t i = 0; i < tracked.lanes.size(); ++i) {
    frame.push_back({static_cast<int>(PerceptionGroup::kLaneSamples), tracked.lanes[i].track_id,
                     ids.lanes[i], ids.lane_stripes[i]});
  }
  for (size_t i = 0; i < tracked.corner_pairs.size(); ++i) {
    frame.push_back({static_cast<int>(PerceptionGroup::kLaneCorners),
                     tracked.corner_pairs[i].track_id,
                     ids.corner_pairs[i],
                     {}});
  }
  Observe(frame);
}

double TrackingEvaluator::IdSwitchesPer100m(PerceptionGroup g) const {
  if (!(distance_m_ > 0.0)) return std::nan("");
  return 100.0 * static_cast<double>(table_[static_cast<int>(g)].id_switches) / distance_m_;
}

std::string TrackingTableMarkdown(const TrackingEvaluator& e) {
  char line[160];
  std::snprintf(line, sizeof(line), "## Tracking (%.0f m driven)\n\n", e.distance_m());
  std::string out = line;
  out +=
      "| | poles | signs | ground | lanes | lane corners |\n|---|---|---|---|---|---|\n"
      "| association precision %";
  for (const TrackingStats& s : e.table()) {
    const double p = 100.0 * s.association_precision();
    std::snprintf(line, sizeof(line), std::isnan(p) ? " | -" : " | %.2f", p);
    out += line;
  }
  out += " |\n| links";
  for (const TrackingStats& s : e.table()) out += " | " + std::to_string(s.links);
  out += " |\n| id switches";
  for (const TrackingStats& s : e.table()) out += " | " + std::to_string(s.id_switches);
  out += " |\n| id switches per 100 m";
  for (int g = 0; g < kPerceptionGroups; ++g) {
    const double v = e.IdSwitchesPer100m(static_cast<PerceptionGroup>(g));
    std::snprintf(line, sizeof(line), std::isnan(v) ? " | -" : " | %.2f", v);
    out += line;
  }
  return out + " |\n";
}

}  // namespace semroad
