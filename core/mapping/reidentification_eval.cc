#include "core/mapping/reidentification_eval.h"

#include <algorithm>
#include <string>

#include "core/common/file_io.h"
#include "core/eval/perception_eval.h"

namespace semroad {

void AddTruthVotes(const FrameLabels& labels,
                   const FrameDetections& tracked,
                   TrackTruthVotes* votes) {
  const DetectionTruthIds ids = TruthIdsOf(labels, tracked, {});
  for (size_t i = 0; i < ids.objects.size(); ++i) {
    if (ids.objects[i] >= 0 && tracked.objects[i].track_id >= 0)
      ++(*votes)[tracked.objects[i].track_id][{false, ids.objects[i]}];
  }
  for (size_t i = 0; i < ids.corner_pairs.size(); ++i) {
    if (ids.corner_pairs[i] >= 0 && tracked.corner_pairs[i].track_id >= 0)
      ++(*votes)[tracked.corner_pairs[i].track_id][{true, ids.corner_pairs[i]}];
  }
}

bool TruthOfTrack(const TrackTruthVotes& votes, int track, TruthEntity* entity) {
  const auto it = votes.find(track);
  if (it == votes.end() || it->second.empty()) return false;
  *entity =
      std::max_element(it->second.begin(), it->second.end(), [](const auto& a, const auto& b) {
        return a.second < b.second;
      })->first;
  return true;
}

ReidentificationErrors JudgeMerges(const TrackTruthVotes& votes,
                                   const std::map<int, int>& merged_into,
                                   const std::set<int>& mapped) {
  struct Judged {
    int group;
    TruthEntity truth;
  };
  std::vector<Judged> judged;
  for (const auto& [track, group] : merged_into) {
    TruthEntity truth;
    if (TruthOfTrack(votes, track, &truth)) judged.push_back({group, truth});
  }
  ReidentificationErrors e;
  e.tracks = static_cast<int>(judged.size());
  for (size_t a = 0; a < judged.size(); ++a) {
    for (size_t b = a + 1; b < judged.size(); ++b) {
      const bool merged = judged[a].group == judged[b].group;
      const bool same = judged[a].truth == judged[b].truth;
      e.merged_pairs += merged;
      e.merged_right += merged && same;
      e.same_pairs += same;
      e.same_merged += merged && same;
      if (same && mapped.count(judged[a].group) && mapped.count(judged[b].group)) {
        ++e.mapped_same_pairs;
        e.mapped_same_merged += merged;
      }
    }
  }
  return e;
}

Result<ReidentificationErrors> EvaluateReidentification(const Dataset& dataset,
                                                        const MappingResult& result) {
  SEMROAD_CHECK(result.keyframe_detections.size() == result.keyframes.size())
      << "one tracked frame per keyframe";
  TrackTruthVotes votes;
  for (size_t k = 0; k < result.keyframes.size(); ++k) {
    const std::string path =
        dataset.dir + "/mav0/cam0/labels/" + std::to_string(result.keyframes[k].t_ns) + ".json";
    const Result<std::string> text = ReadFile(path);
    if (!text.ok()) return text.error();
    const Result<FrameLabels> labels = ParseLabels(text.value(), path);
    if (!labels.ok()) return labels.error();
    AddTruthVotes(labels.value(), result.keyframe_detections[k], &votes);
  }
  std::set<int> mapped;
  for (const SemanticLandmark& l : result.landmarks) mapped.insert(l.track_id);
  return JudgeMerges(votes, result.reidentification.merged_into, mapped);
}

}  // namespace semroad
