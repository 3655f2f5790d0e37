#include "core/mapping/reidentification_eval.h"

#include <gtest/gtest.h>

namespace semroad {
namespace {

// Five tracks: 1, 2 and 3 followed lamp 7 (3 mostly, with one stray keyframe on lamp 8), 4
// followed lamp 8, 5 the dash end numbered 7 (the same number as the lamp, another entity).
TrackTruthVotes Votes() {
  TrackTruthVotes votes;
  votes[1][{false, 7}] = 4;
  votes[2][{false, 7}] = 2;
  votes[3][{false, 7}] = 3;
  votes[3][{false, 8}] = 1;
  votes[4][{false, 8}] = 5;
  votes[5][{true, 7}] = 6;
  return votes;
}

TEST(ReidentificationEvalTest, TracksTakeTheEntityTheyMatchedMost) {
  TruthEntity e;
  ASSERT_TRUE(TruthOfTrack(Votes(), 3, &e));
  EXPECT_EQ(e, TruthEntity(false, 7));
  EXPECT_FALSE(TruthOfTrack(Votes(), 9, &e));
}

TEST(ReidentificationEvalTest, CountsPairsOfTracks) {
  // 1 and 2 merged (right), 3 left alone (missed), 4 merged with 5 (wrong: a lamp and a dash
  // end that share a number), 6 has no truth and is not judged.
  const std::map<int, int> merged_into = {{1, 1}, {2, 1}, {3, 3}, {4, 4}, {5, 4}, {6, 1}};
  const ReidentificationErrors r = JudgeMerges(Votes(), merged_into);
  EXPECT_EQ(r.tracks, 5);
  EXPECT_EQ(r.merged_pairs, 2);  // (1, 2), (4, 5)
  EXPECT_EQ(r.merged_right, 1);
  EXPECT_EQ(r.same_pairs, 3);  // (1, 2), (1, 3), (2, 3)
  EXPECT_EQ(r.same_merged, 1);
  EXPECT_DOUBLE_EQ(r.Precision(), 0.5);
  EXPECT_DOUBLE_EQ(r.Recall(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(JudgeMerges(Votes(), {}).Precision(), 1.0);  // nothing merged, nothing wrong
}

TEST(ReidentificationEvalTest, CountsTheMissedPairsTheMapHoldsTwice) {
  // Of lamp 7's pairs, (1, 2) merged and (1, 3), (2, 3) missed; group 3 is in the map, so lamp 7
  // is there twice. Without group 3 in the map only the merged pair is judged.
  const std::map<int, int> merged_into = {{1, 1}, {2, 1}, {3, 3}, {4, 4}, {5, 5}};
  const ReidentificationErrors both = JudgeMerges(Votes(), merged_into, {1, 3, 4, 5});
  EXPECT_EQ(both.mapped_same_pairs, 3);
  EXPECT_EQ(both.mapped_same_merged, 1);
  const ReidentificationErrors without_3 = JudgeMerges(Votes(), merged_into, {1, 4, 5});
  EXPECT_EQ(without_3.mapped_same_pairs, 1);
  EXPECT_DOUBLE_EQ(without_3.MappedRecall(), 1.0);
  EXPECT_DOUBLE_EQ(without_3.Recall(), 1.0 / 3.0);
}

}  // namespace
}  // namespace semroad
