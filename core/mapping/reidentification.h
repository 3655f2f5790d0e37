#pragma once

// Re-identification and merging (Sec. II-G): entities the tracker followed as several tracks
// (lost and found again, or passed twice on a loop) are one when their centroids lie close;
// their keypoints are merged index by index, the observations joined (union-find over tracks).

#include <map>
#include <string>
#include <vector>

#include "core/estimation/gnss_inertial.h"
#include "core/geometry/pinhole_camera.h"
#include "core/mapping/semantic_landmarks.h"

namespace semroad {

struct ReidentificationOptions {
  // Pole objects and ground signs (Sec. II-G). Poles are compared from above: a track of a
  // lamp's head seen from afar and one of its base seen near have centroids apart by the
  // pole's height. Whole drives, recall over all pairs: hills image 88.64 -> 95.45 %, oracle
  // 99.15 -> 100 %; town oracle 98.43 -> 99.21 % (precision 99.73 -> 99.74 %, elsewhere 100 %);
  // town image unchanged.
  double object_radius_m = 5.0;
  double dash_radius_m = 0.5;  // dash ends, as lanes (Sec. II-G)
  // Dash ends farther apart are still one when their centroids agree within their uncertainty
  // (squared Mahalanobis distance, 3 dof: 11.34 is the 99 % quantile) and lie within the wider
  // radius. A track that lost its dash end and found it again a few frames on is often a short,
  // loosely triangulated one, 0.5-1.3 m off the first (hills). Same ends of two dashes are one
  // dash period (6 m) or one lane (3.5 m) apart.
  double dash_gate_chi2 = 11.34;
  double dash_wide_radius_m = 1.5;
  // ... or when a corner of one index of each lies this close to the other's, wherever their
  // other corners are (one view of a track's other corner may have been of something else).
  // Town's image map held one dash end twice: the two tracks' corners of index 3 lay 6 cm apart,
  // their centroids 0.98 m. Whole drives, recall over all pairs: town, image 98.04 -> 98.69 %
  // (over the pairs in the map 99.30 -> 100 %); hills, oracle 98.72 -> 99.15 %; precision and
  // the others unchanged. 0: no such test.
  double dash_corner_radius_m = 0.2;
  // Objects within the radius are one only if their keypoints of one index also lie this close
  // (median; poles' from above): two diamonds side by side in adjacent lanes are 3.5 m apart, a
  // track too short to be certain is within 2 m (the candidates' sigma bound). A lamp's track
  // whose view of the top was cut short held it 3.7 m too low, 0.08 m off from above (hills
  // image: recall over all pairs 97.73 -> 100 %; town image and the oracle maps unchanged).
  double object_keypoint_radius_m = 2.0;
  // Not in the paper. Beyond those rules, within seen_radius_m: the looser of two tracks (the
  // larger covariance) is the other's entity when every one of its observations lies within the
  // gate of the other's point (squared pixel distance in sigmas, the detection's and the point's
  // own; 2 dof: 9.21 is the 99 % quantile). A short track triangulates metres off along its
  // rays, yet it saw the same thing. 0: no such test. Whole drives, oracle: recall over all
  // pairs 97.2 -> 99.8 % (town), 93.3 -> 98.8 % (hills); precision 99.8 and 100 -> 99.4 %.
  double seen_gate_chi2 = 9.21;
  double seen_radius_m = 10.0;
  // Dash ends, within this only: 50 m off, the end of the next dash 6 m on projects 1.2 px from
  // this one's (with 10 m, 92 of town's 513 merged pairs were wrong).
  double dash_seen_radius_m = 3.0;
  // A track the map would not keep alone (its point's largest standard deviation above
  // loose_sigma_m, triangulation's max_sigma_m) joins, however far along its rays it lies, the
  // one certain entity whose points its observations see, all together, within the 99 %
  // chi-square bound of their squared pixel distances (in sigmas, as the seen gate); where two or
  // more qualify (far off, the next dash's end projects beside this one's) it joins none. 0: no
  // such test.
  double loose_sigma_m = 0.25;
  // The loose track's observations farthest off that bound leaves out (leaving two at least): one
  // view of a short track may have been of something else. Hills image, recall over all pairs
  // 95.45 -> 100 % (two dash ends, each a 3-4 keyframe track with one view 5.5 sigma off);
  // precision and the oracle maps unchanged.
  int loose_views_ignored = 1;
  // ... or, where no entity passes that bound, the one whose median of those squared distances
  // lies within this, if no other holds a third of them within it: a loose track followed for
  // long strays in some views (far off a corner is a pixel or two out; some views were of
  // another dash's end), and one that strayed between two ends sees each in some. On
  // south_three_lanes' image map the right entity's median was 1.4-9.4, the next dash's end's
  // (6 m on) 700 and more; an object seen 4 px off throughout, 16, is something else. 0: no
  // such test.
  double loose_median_chi2 = 12.0;
  // Classical points of one entity (its tracks merged) are one corner when their descriptors
  // vote so (Sec. II-G): at least min_votes pairs of their BRISK descriptors within
  // max_hamming bits of 512, the points within classical_radius_m, never seen in one keyframe.
  int classical_max_hamming = 60;
  int classical_min_votes = 2;
  double classical_radius_m = 0.3;
  std::string Check() const;
};

struct ReidentificationSummary {
  int entities_before = 0, entities_after = 0;
  int landmarks_before = 0, landmarks_after = 0;
  int classical_before = 0, classical_after = 0;
  std::map<int, int> merged_into;  // every entity's track id -> its group's track (itself if alone)
};

/// Merges the triangulated landmarks of tracks that are one entity: same class (for dash ends
/// also the same end), centroids within the radius (for objects also their keypoints; for dash
/// ends also within the wider radius when their covariances agree, or one corner of each close)
/// or the looser track's pixels on the other's points. No two tracks of one group were seen in
/// the same keyframe (two things in one image are two things): pairs join groups nearest first,
/// and a pair whose groups were seen together is left apart. Then the classical points of each
/// entity are merged by descriptor votes, nearest corners first under the same rule. Merged
/// landmarks keep the first track's id and need triangulating again (they are left
/// untriangulated); a merged track's landmarks not yet triangulated go with it; the others are
/// left as they were.
ReidentificationSummary MergeReidentified(const std::vector<KeyframeState>& keyframes,
                                          const PinholeRadtanCamera& camera,
                                          const ReidentificationOptions& options,
                                          std::vector<SemanticLandmark>* landmarks);

}  // namespace semroad
