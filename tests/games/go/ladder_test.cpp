// The ladder reader on positions read by hand, and the ladder planes the
// net reads from it.
#include "games/go/ladder.h"

#include <gtest/gtest.h>

#include "games/go/state.h"
#include "tests/support/go_position.h"

namespace arbor {
namespace {

using testing::go_position;
using testing::vertex;

// White's C3 has two liberties (C2, D3) against Black's B3, C4 and D4.
// Black's C2 drives it to D3 (liberties E3, D2), and every atari after
// keeps it at two until the bottom edge leaves it one: D3, D2, D1, C1 all
// die. Black's D3 instead lets it out at C2 with three.
const std::vector<std::string> kLadder{".........", ".........", ".........",
                                       ".........", ".........", "..XX.....",
                                       ".XO......", ".........", "........."};

TEST(GoLadder, AChainDrivenToTheEdgeDiesAndTheAtariThatStartsItIsNamed) {
  const go::State s = go_position(kLadder, go::kBlack);
  go::Point first = go::kNoPoint;
  EXPECT_TRUE(go::dies_in_ladder_attacked(s.board(), vertex(s, "C3"), go::kLadderBudget, &first));
  EXPECT_EQ(first, vertex(s, "C2"));
  // After that atari, running does not help: the owner to move still dies.
  go::Board atari = s.board();
  atari.play(vertex(s, "C2"), go::kBlack);
  EXPECT_TRUE(go::dies_in_ladder_escaping(atari, vertex(s, "C3")));
  // A chain with more liberties, or not in atari, is not read.
  EXPECT_FALSE(go::dies_in_ladder_escaping(s.board(), vertex(s, "C3")));
  EXPECT_FALSE(go::dies_in_ladder_attacked(s.board(), vertex(s, "D4")));
  // Too small a budget proves nothing: the chain counts as escaping.
  EXPECT_FALSE(go::dies_in_ladder_attacked(s.board(), vertex(s, "C3"), 3));
}

TEST(GoLadder, AWhiteStoneOnTheLaddersPathBreaksIt) {
  std::vector<std::string> rows = kLadder;
  rows[7] = "....O....";  // E2: White's D2 would join it with three liberties
  const go::State s = go_position(rows, go::kBlack);
  EXPECT_FALSE(go::dies_in_ladder_attacked(s.board(), vertex(s, "C3")));
  go::Board atari = s.board();
  atari.play(vertex(s, "C2"), go::kBlack);
  EXPECT_FALSE(go::dies_in_ladder_escaping(atari, vertex(s, "C3")));
}

TEST(GoLadder, CapturingTheAtariStoneIsAWayOut) {
  // White's C3 is in atari (D3), and running there leaves it one liberty
  // (D4 and E3 are Black's); but Black's B3 is in atari too (B4): White
  // takes it and then has B3 and D3, and Black cannot play B3 back (it
  // would have no liberty), so D3 and then B3 let White out.
  const go::State s = go_position({".........", ".........", ".........", ".........", ".........",
                                   "..XX.....", "OXO.X....", ".OX......", "........."},
                                  go::kWhite);
  ASSERT_TRUE(s.board().in_atari(vertex(s, "C3")));
  ASSERT_TRUE(s.board().in_atari(vertex(s, "B3")));
  EXPECT_FALSE(go::dies_in_ladder_escaping(s.board(), vertex(s, "C3")));
  // With A3 empty, B3 has two liberties and cannot be taken: running alone dies.
  const go::State no_capture =
      go_position({".........", ".........", ".........", ".........", ".........", "..XX.....",
                   ".XO.X....", ".OX......", "........."},
                  go::kWhite);
  EXPECT_TRUE(go::dies_in_ladder_escaping(no_capture.board(), vertex(s, "C3")));
}

TEST(GoLadder, TheLadderPlanesMarkTheDyingChainAndTheMoversAtari) {
  go::State s = go_position(kLadder, go::kBlack);
  ASSERT_TRUE(s.encodes(26));
  EXPECT_TRUE(go::features_extend(go::Features::kAlphaZeroLadders, go::Features::kAlphaZero));
  EXPECT_TRUE(
      go::features_extend(go::Features::kAlphaZeroLadders, go::Features::kAlphaZeroLiberties));
  EXPECT_FALSE(
      go::features_extend(go::Features::kAlphaZeroLiberties, go::Features::kAlphaZeroLadders));
  EXPECT_FALSE(go::features_extend(go::Features::kAlphaZeroLadders, go::Features::kCompact));
  std::vector<float> planes(26 * 81), narrower(24 * 81);
  s.encode_as(26, planes);
  s.encode_as(24, narrower);
  EXPECT_TRUE(std::equal(narrower.begin(), narrower.end(), planes.begin()));
  auto plane = [&](int k) {
    std::vector<int> marked;
    for (int i = 0; i < 81; ++i)
      if (planes[static_cast<std::size_t>(k * 81 + i)] != 0.0f) marked.push_back(i);
    return marked;
  };
  const int c3 = *s.parse_action("C3"), c2 = *s.parse_action("C2");
  EXPECT_EQ(plane(24), std::vector<int>{c3});  // Black's chains have three liberties and more
  EXPECT_EQ(plane(25), std::vector<int>{c2});  // Black to move: its atari at C2
  // White to move: the dying chain is still marked, but the atari is not
  // White's to play.
  s.set_to_move(go::kWhite);
  s.encode_as(26, planes);
  EXPECT_EQ(plane(24), std::vector<int>{c3});
  EXPECT_TRUE(plane(25).empty());
}

}  // namespace
}  // namespace arbor
