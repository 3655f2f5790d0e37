#pragma once

// Re-identification (Sec. II-G) against the truth: every entity track of the mapping is given the
// true instance its detections matched in most keyframes (from the dataset's frame labels), and
// the merges are judged over pairs of tracks.

#include <cstdint>
#include <map>
#include <set>
#include <utility>

#include "core/common/result.h"
#include "core/io/dataset.h"
#include "core/io/frame_labels.h"
#include "core/mapping/mapping_pipeline.h"
#include "core/perception/detection.h"

namespace semroad {

/// A true entity: a labelled object's instance id, or a dash end (TruthIdsOf's code); the flag
/// keeps the two numberings apart.
using TruthEntity = std::pair<bool /*dash end*/, int64_t>;
/// Per track id, the keyframes in which its detection matched each true entity.
using TrackTruthVotes = std::map<int, std::map<TruthEntity, int>>;

/// Adds one frame's tracked objects and corner pairs, matched to its labels, to the votes.
void AddTruthVotes(const FrameLabels& labels,
                   const FrameDetections& tracked,
                   TrackTruthVotes* votes);

/// The true entity a track followed most; false when none of its detections matched one.
bool TruthOfTrack(const TrackTruthVotes& votes, int track, TruthEntity* entity);

struct ReidentificationErrors {
  int tracks = 0;                          // entity tracks with a true entity, the ones judged
  int merged_pairs = 0, merged_right = 0;  // pairs merged into one entity; of them, one truth
  int same_pairs = 0, same_merged = 0;     // pairs following one truth; of them, merged
  // The same over pairs whose two groups are both in the map: a pair missed here is an entity
  // the map holds twice (a track left out of the map only lost its observations).
  int mapped_same_pairs = 0, mapped_same_merged = 0;
  double Precision() const { return merged_pairs ? double(merged_right) / merged_pairs : 1.0; }
  double Recall() const { return same_pairs ? double(same_merged) / same_pairs : 1.0; }
  double MappedRecall() const {
    return mapped_same_pairs ? double(mapped_same_merged) / mapped_same_pairs : 1.0;
  }
};

/// Judges `merged_into` (every entity's track -> its group's track) over all pairs of judged
/// tracks; `mapped` holds the groups the map kept.
ReidentificationErrors JudgeMerges(const TrackTruthVotes& votes,
                                   const std::map<int, int>& merged_into,
                                   const std::set<int>& mapped = {});

/// Reads the labels of every keyframe (mav0/cam0/labels/<t_ns>.json) and judges the result's
/// re-identification; an error naming the file when a label file is missing or broken.
Result<ReidentificationErrors> EvaluateReidentification(const Dataset& dataset,
                                                        const MappingResult& result);

}  // namespace semroad
