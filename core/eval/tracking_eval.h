#pragma once

// Tracking quality against ground-truth instance ids: how often a track's consecutive
// observations are the same thing (association precision), and how often one thing changes its
// track id (id switches), per distance driven.

#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/eval/perception_eval.h"

namespace semroad {

struct TrackingStats {
  int64_t links = 0;          // consecutive observations of one track, both with a known truth
  int64_t correct_links = 0;  // ...that are of the same ground-truth instance
  int64_t id_switches = 0;    // a ground-truth instance seen under none of its previous tracks
  double association_precision() const;  // NaN without links
  void Merge(const TrackingStats& other);
};

using TrackingTable = std::array<TrackingStats, kPerceptionGroups>;

class TrackingEvaluator {
 public:
  explicit TrackingEvaluator(const PerceptionEvalOptions& options = {});

  /// One tracked frame (track ids set) and the distance driven since the previous one.
  void Add(const FrameLabels& labels, const FrameDetections& tracked, double distance_m);
  /// Forgets the tracks: the next frame starts another drive.
  void StartDrive();

  const TrackingTable& table() const { return table_; }
  double distance_m() const { return distance_m_; }
  /// NaN before any distance was driven.
  double IdSwitchesPer100m(PerceptionGroup g) const;

 private:
  struct Observation {
    int group = 0;
    int track_id = -1;
    int64_t truth_id = -1;
    std::vector<int64_t> parts;  // lanes: the stripes of the line it covers (sorted)
  };
  void Observe(const std::vector<Observation>& frame);

  PerceptionEvalOptions options_;
  TrackingTable table_;
  double distance_m_ = 0.0;
  std::map<std::pair<int, int>, Observation> truth_of_track_;  // (group, track id) -> last seen
  std::map<std::pair<int, int64_t>, std::set<int>> tracks_of_truth_;  // (group, truth) -> tracks
};

/// The tracking table as Markdown (association precision and id switches per group).
std::string TrackingTableMarkdown(const TrackingEvaluator& e);

}  // namespace semroad
