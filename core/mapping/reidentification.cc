#include "core/mapping/reidentification.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <set>

#include "core/common/check.h"

namespace semroad {
namespace {

// Union-find with path halving; the smaller index is the root so merged ids are the first's.
struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void Union(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

struct Entity {
  int track_id = 0;
  SemanticClass semantic_class = SemanticClass::kRoad;
  int dash_end = -1;  // dash corners: 0 seen as the near end of its dash, 1 as the far end
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // the keypoints' mean: they move together
  std::set<int> keyframes;
  std::vector<size_t> landmarks;
  std::map<int, Eigen::Vector3d> points;  // by keypoint index
};

// Whether some keyframe is in both sets: two things in one image are two things.
bool SeenTogether(const std::set<int>& a, const std::set<int>& b) {
  return std::any_of(a.begin(), a.end(), [&](int k) { return b.count(k) > 0; });
}

// The median distance between the keypoints of one index that both entities hold (0 when they
// share none: the centroids decide alone); pole objects' from above, as their centroids.
double KeypointDistance(const Entity& a, const Entity& b) {
  const bool from_above = IsPoleClass(a.semantic_class);
  std::vector<double> d;
  for (const auto& [index, p] : a.points) {
    const auto q = b.points.find(index);
    if (q == b.points.end()) continue;
    const Eigen::Vector3d apart = p - q->second;
    d.push_back(from_above ? apart.head<2>().norm() : apart.norm());
  }
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

// The least distance between keypoints of one index that both entities hold (infinite when they
// share none).
double NearestKeypointDistance(const Entity& a, const Entity& b) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& [index, p] : a.points) {
    const auto q = b.points.find(index);
    if (q != b.points.end()) nearest = std::min(nearest, (p - q->second).norm());
  }
  return nearest;
}

// The squared pixel distance, in sigmas, of every observation of `loose` from `tight`'s keypoint
// of the same index, the point's uncertainty added to the detection's (2 dof each); empty when
// they share no index or a point falls behind a camera.
std::vector<double> GateDistances(const std::vector<KeyframeState>& keyframes,
                                  const PinholeRadtanCamera& camera,
                                  const std::vector<SemanticLandmark>& landmarks,
                                  const Entity& loose,
                                  const Entity& tight) {
  std::vector<double> out;
  for (size_t i : loose.landmarks) {
    const SemanticLandmark& l = landmarks[i];
    const auto j = std::find_if(tight.landmarks.begin(), tight.landmarks.end(),
                                [&](size_t j) { return landmarks[j].index == l.index; });
    if (j == tight.landmarks.end()) continue;
    const Eigen::Vector3d& P = tight.points.at(l.index);
    const double variance_m2 = landmarks[*j].covariance.trace() / 3.0;
    for (const KeypointObservation& o : l.observations) {
      const Eigen::Vector3d p_cam = Inverse(keyframes[o.keyframe].T_world_cam()) * P;
      constexpr double kNearestM = 0.5;
      const std::optional<Eigen::Vector2d> pixel = camera.Project(p_cam, nullptr, kNearestM);
      if (!pixel) return {};
      const double sigma2 =
          o.sigma_px * o.sigma_px + camera.fx * camera.fx * variance_m2 / (p_cam.z() * p_cam.z());
      out.push_back((*pixel - o.pixel).squaredNorm() / sigma2);
    }
  }
  return out;
}

// Whether every observation of `loose` lies within the gate of `tight`'s points.
bool SeenWithinGate(const std::vector<KeyframeState>& keyframes,
                    const PinholeRadtanCamera& camera,
                    const std::vector<SemanticLandmark>& landmarks,
                    const Entity& loose,
                    const Entity& tight,
                    double gate_chi2) {
  const std::vector<double> d = GateDistances(keyframes, camera, landmarks, loose, tight);
  return !d.empty() && std::all_of(d.begin(), d.end(), [&](double x) { return x <= gate_chi2; });
}

// The 99 % quantile of the chi-square distribution with `dof` degrees of freedom
// (Wilson-Hilferty: 9.22 for 2 dof against the exact 9.21, 20.12 for 8 against 20.09).
double ChiSquare99(int dof) {
  const double k = dof, z = 2.326;  // the standard normal's 99 % quantile
  return k * std::pow(1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k)), 3);
}

// How the observations of `loose` agree with `tight`'s points. kAll: their squared distances,
// but for the `ignored` largest (leaving two at least), sum within the 99 % quantile for their
// degrees of freedom (a track followed for long may stray past the single gate once; one view
// of a short one may have been of something else). kMost: their median lies within
// `median_chi2` (if > 0); kSome: a third of them do.
enum class Agreement { kNone, kSome, kMost, kAll };
Agreement AgreementOf(const std::vector<KeyframeState>& keyframes,
                      const PinholeRadtanCamera& camera,
                      const std::vector<SemanticLandmark>& landmarks,
                      const Entity& loose,
                      const Entity& tight,
                      int ignored,
                      double median_chi2) {
  std::vector<double> d = GateDistances(keyframes, camera, landmarks, loose, tight);
  if (d.empty()) return Agreement::kNone;
  std::sort(d.begin(), d.end());
  const int kept =
      std::max(std::min(2, static_cast<int>(d.size())), static_cast<int>(d.size()) - ignored);
  if (std::accumulate(d.begin(), d.begin() + kept, 0.0) <= ChiSquare99(2 * kept))
    return Agreement::kAll;
  if (!(median_chi2 > 0.0)) return Agreement::kNone;
  if (d[d.size() / 2] <= median_chi2) return Agreement::kMost;
  return d[d.size() / 3] <= median_chi2 ? Agreement::kSome : Agreement::kNone;
}

// How many pairs of the two points' descriptors are within max_hamming of each other.
int DescriptorVotes(const SemanticLandmark& a, const SemanticLandmark& b, int max_hamming) {
  int votes = 0;
  for (const BriskDescriptor& da : a.descriptors) {
    for (const BriskDescriptor& db : b.descriptors) votes += HammingDistance(da, db) <= max_hamming;
  }
  return votes;
}

std::set<int> KeyframesOf(const SemanticLandmark& l) {
  std::set<int> out;
  for (const KeypointObservation& o : l.observations) out.insert(o.keyframe);
  return out;
}

void JoinObservations(SemanticLandmark* into, SemanticLandmark* from) {
  into->observations.insert(into->observations.end(), from->observations.begin(),
                            from->observations.end());
  std::stable_sort(into->observations.begin(), into->observations.end(),
                   [](const KeypointObservation& a, const KeypointObservation& b) {
                     return a.keyframe < b.keyframe;
                   });
  into->descriptors.insert(into->descriptors.end(), from->descriptors.begin(),
                           from->descriptors.end());
  into->triangulated = false;
}

// The classical points follow their object into its group; within each group, points whose
// descriptors vote them one corner are merged, most votes first, never two seen together.
void MergeClassical(const std::vector<KeyframeState>& keyframes,
                    const ReidentificationOptions& options,
                    const std::map<int, int>& merged_into,
                    std::vector<SemanticLandmark>* landmarks,
                    std::vector<bool>* drop) {
  std::map<int, std::vector<size_t>> by_entity;
  for (size_t i = 0; i < landmarks->size(); ++i) {
    SemanticLandmark& l = (*landmarks)[i];
    if (!l.Classical() || !l.triangulated) continue;
    if (const auto m = merged_into.find(l.track_id); m != merged_into.end()) l.track_id = m->second;
    by_entity[l.track_id].push_back(i);
  }
  for (const auto& [entity, members] : by_entity) {
    std::vector<Eigen::Vector3d> p;
    std::vector<std::set<int>> seen;
    for (size_t i : members) {
      p.push_back((*landmarks)[i].PointInWorld(keyframes));
      seen.push_back(KeyframesOf((*landmarks)[i]));
    }
    // ((-votes, distance), (a, b)): most votes first, then nearest.
    std::vector<std::pair<std::pair<int, double>, std::pair<int, int>>> pairs;
    for (size_t a = 0; a < members.size(); ++a) {
      for (size_t b = a + 1; b < members.size(); ++b) {
        const double apart = (p[a] - p[b]).norm();
        if (apart >= options.classical_radius_m || SeenTogether(seen[a], seen[b])) continue;
        const int votes = DescriptorVotes((*landmarks)[members[a]], (*landmarks)[members[b]],
                                          options.classical_max_hamming);
        if (votes >= options.classical_min_votes)
          pairs.push_back({{-votes, apart}, {static_cast<int>(a), static_cast<int>(b)}});
      }
    }
    std::sort(pairs.begin(), pairs.end());
    UnionFind groups(static_cast<int>(members.size()));
    for (const auto& [rank, pair] : pairs) {
      const int a = groups.Find(pair.first), b = groups.Find(pair.second);
      if (a == b || SeenTogether(seen[a], seen[b])) continue;
      groups.Union(a, b);
      const int root = groups.Find(a), other = root == a ? b : a;
      seen[root].insert(seen[other].begin(), seen[other].end());
    }
    for (size_t m = 0; m < members.size(); ++m) {
      const int root = groups.Find(static_cast<int>(m));
      if (root == static_cast<int>(m)) continue;
      JoinObservations(&(*landmarks)[members[root]], &(*landmarks)[members[m]]);
      (*drop)[members[m]] = true;
    }
  }
}

}  // namespace

std::string ReidentificationOptions::Check() const {
  if (!(object_radius_m > 0.0)) return "object_radius_m must be > 0";
  if (!(dash_radius_m > 0.0)) return "dash_radius_m must be > 0";
  if (!(dash_gate_chi2 >= 0.0)) return "dash_gate_chi2 must be >= 0";
  if (!(dash_wide_radius_m >= dash_radius_m)) return "dash_wide_radius_m must be >= dash_radius_m";
  if (!(dash_corner_radius_m >= 0.0)) return "dash_corner_radius_m must be >= 0";
  if (!(object_keypoint_radius_m > 0.0)) return "object_keypoint_radius_m must be > 0";
  if (!(seen_gate_chi2 >= 0.0)) return "seen_gate_chi2 must be >= 0";
  if (!(seen_radius_m >= object_radius_m)) return "seen_radius_m must be >= object_radius_m";
  if (!(dash_seen_radius_m >= dash_wide_radius_m && dash_seen_radius_m <= seen_radius_m))
    return "dash_seen_radius_m must lie between dash_wide_radius_m and seen_radius_m";
  if (!(loose_sigma_m >= 0.0)) return "loose_sigma_m must be >= 0";
  if (loose_views_ignored < 0) return "loose_views_ignored must be >= 0";
  if (!(loose_median_chi2 >= 0.0)) return "loose_median_chi2 must be >= 0";
  if (classical_max_hamming < 0 || classical_max_hamming > 512)
    return "classical_max_hamming must be in [0, 512]";
  if (classical_min_votes < 1) return "classical_min_votes must be >= 1";
  if (!(classical_radius_m > 0.0)) return "classical_radius_m must be > 0";
  return "";
}

ReidentificationSummary MergeReidentified(const std::vector<KeyframeState>& keyframes,
                                          const PinholeRadtanCamera& camera,
                                          const ReidentificationOptions& options,
                                          std::vector<SemanticLandmark>* landmarks) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  ReidentificationSummary summary;
  std::map<int, Entity> by_track;
  for (size_t i = 0; i < landmarks->size(); ++i) {
    const SemanticLandmark& l = (*landmarks)[i];
    if (!l.triangulated) continue;
    if (l.Classical()) {
      ++summary.classical_before;
      continue;  // the deep keypoints tell entities apart
    }
    Entity& e = by_track[l.track_id];
    e.track_id = l.track_id;
    e.semantic_class = l.semantic_class;
    if (l.semantic_class == SemanticClass::kLaneDashed) e.dash_end = l.far_end ? 1 : 0;
    e.points[l.index] = l.PointInWorld(keyframes);
    e.centroid += e.points[l.index];
    e.covariance += l.covariance;
    for (const KeypointObservation& o : l.observations) e.keyframes.insert(o.keyframe);
    e.landmarks.push_back(i);
  }
  std::vector<Entity> entities;
  for (auto& [track, e] : by_track) {
    e.centroid /= static_cast<double>(e.landmarks.size());
    e.covariance /= static_cast<double>(e.landmarks.size());
    entities.push_back(std::move(e));
  }
  summary.entities_before = static_cast<int>(entities.size());
  summary.landmarks_before = static_cast<int>(landmarks->size());

  // Pairs that are one, nearest first; a pair joins its two groups unless some keyframe saw a
  // track of each (the pairwise rule below, for the groups): a loose track near two dash ends
  // would otherwise chain them, and union-find never undoes a union.
  std::vector<std::pair<double, std::pair<int, int>>> pairs;
  for (size_t a = 0; a < entities.size(); ++a) {
    for (size_t b = a + 1; b < entities.size(); ++b) {
      const Entity &ea = entities[a], &eb = entities[b];
      if (ea.semantic_class != eb.semantic_class || ea.dash_end != eb.dash_end) continue;
      const Eigen::Vector3d apart = ea.centroid - eb.centroid;
      // A pole's tracks may hold different keypoints (its base seen near, its head from afar),
      // their centroids apart by the pole's height: poles are compared from above.
      const double apart_m = IsPoleClass(ea.semantic_class) ? apart.head<2>().norm() : apart.norm();
      if (apart_m >= options.seen_radius_m) continue;
      if (SeenTogether(ea.keyframes, eb.keyframes)) continue;  // before the costlier gates
      bool one = false;
      const bool dash = ea.dash_end >= 0;
      if (dash) {
        const Eigen::Matrix3d covariance = ea.covariance + eb.covariance;
        const bool agree = covariance.determinant() > 0.0 &&
                           apart.dot(covariance.ldlt().solve(apart)) <= options.dash_gate_chi2;
        one = apart.norm() < options.dash_radius_m ||
              (apart.norm() < options.dash_wide_radius_m && agree) ||
              NearestKeypointDistance(ea, eb) < options.dash_corner_radius_m;
      } else {
        one = apart_m < options.object_radius_m &&
              KeypointDistance(ea, eb) < options.object_keypoint_radius_m;
      }
      const double seen_radius_m = dash ? options.dash_seen_radius_m : options.seen_radius_m;
      if (!one && options.seen_gate_chi2 > 0.0 && apart_m < seen_radius_m) {
        const bool a_looser = ea.covariance.trace() > eb.covariance.trace();
        one = SeenWithinGate(keyframes, camera, *landmarks, a_looser ? ea : eb, a_looser ? eb : ea,
                             options.seen_gate_chi2);
      }
      if (one) pairs.push_back({apart_m, {static_cast<int>(a), static_cast<int>(b)}});
    }
  }
  if (options.loose_sigma_m > 0.0) {
    const auto loose = [&](const Entity& e) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(e.covariance);
      return eig.eigenvalues().maxCoeff() > options.loose_sigma_m * options.loose_sigma_m;
    };
    std::vector<bool> is_loose(entities.size());
    for (size_t e = 0; e < entities.size(); ++e) is_loose[e] = loose(entities[e]);
    for (size_t a = 0; a < entities.size(); ++a) {
      if (!is_loose[a]) continue;
      const Entity& ea = entities[a];
      // The entities its observations see: all of them, most, or some (a track that strayed
      // between two ends sees each in some views). All of them decide; most only when none
      // does and no other entity holds some of them.
      std::vector<size_t> seen_on[3];  // by agreement: some, most, all
      for (size_t b = 0; b < entities.size(); ++b) {
        const Entity& eb = entities[b];
        if (is_loose[b] || eb.semantic_class != ea.semantic_class || eb.dash_end != ea.dash_end ||
            SeenTogether(ea.keyframes, eb.keyframes))
          continue;
        const Agreement agreement =
            AgreementOf(keyframes, camera, *landmarks, ea, eb, options.loose_views_ignored,
                        options.loose_median_chi2);
        if (agreement != Agreement::kNone) seen_on[static_cast<int>(agreement) - 1].push_back(b);
      }
      const std::vector<size_t>& all = seen_on[2];
      const bool by_most = all.empty() && seen_on[1].size() == 1 && seen_on[0].empty();
      if (all.size() != 1 && !by_most) continue;
      const int b = static_cast<int>(by_most ? seen_on[1].front() : all.front());
      pairs.push_back({(ea.centroid - entities[b].centroid).norm(),
                       {std::min(static_cast<int>(a), b), std::max(static_cast<int>(a), b)}});
    }
  }
  std::sort(pairs.begin(), pairs.end());
  UnionFind groups(static_cast<int>(entities.size()));
  std::vector<std::set<int>> group_keyframes(entities.size());  // by root
  for (size_t e = 0; e < entities.size(); ++e) group_keyframes[e] = entities[e].keyframes;
  for (const auto& [distance, pair] : pairs) {
    const int a = groups.Find(pair.first), b = groups.Find(pair.second);
    if (a == b) continue;
    if (SeenTogether(group_keyframes[a], group_keyframes[b])) continue;
    groups.Union(a, b);
    const int root = groups.Find(a), other = root == a ? b : a;
    group_keyframes[root].insert(group_keyframes[other].begin(), group_keyframes[other].end());
    group_keyframes[other].clear();
  }

  // Each group's landmarks, merged by keypoint index into the first track's; those not
  // triangulated yet go with their track too (else one triangulated later would map the
  // keypoint twice).
  std::map<int, std::vector<size_t>> of_track;
  for (size_t i = 0; i < landmarks->size(); ++i) {
    if (!(*landmarks)[i].Classical()) of_track[(*landmarks)[i].track_id].push_back(i);
  }
  std::vector<bool> drop(landmarks->size(), false);
  std::set<int> roots;
  for (size_t e = 0; e < entities.size(); ++e) {
    const int root = groups.Find(static_cast<int>(e));
    roots.insert(root);
    summary.merged_into[entities[e].track_id] = entities[root].track_id;
    if (root == static_cast<int>(e)) continue;
    std::vector<size_t>& into_track = of_track[entities[root].track_id];
    for (size_t i : of_track[entities[e].track_id]) {
      SemanticLandmark& from = (*landmarks)[i];
      SemanticLandmark* into = nullptr;
      for (size_t j : into_track) {
        if ((*landmarks)[j].index == from.index) into = &(*landmarks)[j];
      }
      if (into == nullptr) {  // a keypoint only this track saw: it joins the root's entity
        from.track_id = entities[root].track_id;
        from.triangulated = false;
        into_track.push_back(i);
        continue;
      }
      JoinObservations(into, &from);
      drop[i] = true;
    }
  }
  MergeClassical(keyframes, options, summary.merged_into, landmarks, &drop);
  std::vector<SemanticLandmark> kept;
  for (size_t i = 0; i < landmarks->size(); ++i) {
    if (drop[i]) continue;
    kept.push_back(std::move((*landmarks)[i]));
    summary.classical_after += kept.back().Classical();
  }
  *landmarks = std::move(kept);
  summary.entities_after = static_cast<int>(roots.size());
  summary.landmarks_after = static_cast<int>(landmarks->size());
  return summary;
}

}  // namespace semroad
