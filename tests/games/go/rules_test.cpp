// The tricky cases of the rules, each as a hand-made board with the result
// worked out by hand.
#include <gtest/gtest.h>

#include "games/go/state.h"
#include "tests/support/go_position.h"

namespace arbor {
namespace {

using go::kBlack;
using go::kEmpty;
using go::kWhite;
using testing::go_position;
using testing::stone_at;
using testing::vertex;

TEST(GoRules, Snapback) {
  auto s = go_position({
      ".....",
      ".....",
      "XXX..",
      "OOOX.",
      "..OX.",
  });
  // The throw-in at B1 is legal: it has a liberty at A1.
  s.play(kBlack, vertex(s, "B1"));
  EXPECT_EQ(s.board().liberties(vertex(s, "B2")), 1);  // White in atari
  s.play(kWhite, vertex(s, "A1"));                     // takes the one stone...
  EXPECT_EQ(stone_at(s, "B1"), kEmpty);
  EXPECT_EQ(s.board().captures(kWhite), 1);
  // ...and is left with one liberty, B1, which is no ko: Black takes five.
  EXPECT_TRUE(s.is_legal_move(kBlack, vertex(s, "B1")));
  s.play(kBlack, vertex(s, "B1"));
  EXPECT_EQ(s.board().captures(kBlack), 5);
  for (const char* p : {"A1", "A2", "B2", "C2", "C1"}) EXPECT_EQ(stone_at(s, p), kEmpty) << p;
}

TEST(GoRules, KoRecaptureIsBannedForOneMove) {
  auto s = go_position({
      ".....",
      "..XO.",
      ".XO.O",
      "..XO.",
      ".....",
  });
  // Black captures the white stone at C3 by playing D3.
  s.play(kBlack, vertex(s, "D3"));
  EXPECT_EQ(stone_at(s, "C3"), kEmpty);
  EXPECT_FALSE(s.is_legal_move(kWhite, vertex(s, "C3")));
  EXPECT_EQ(s.illegal_reason(kWhite, vertex(s, "C3")), "ko");
  // After an exchange elsewhere White may take back.
  s.play(kWhite, vertex(s, "A1"));
  s.play(kBlack, vertex(s, "E1"));
  EXPECT_TRUE(s.is_legal_move(kWhite, vertex(s, "C3")));
  s.play(kWhite, vertex(s, "C3"));
  EXPECT_EQ(stone_at(s, "D3"), kEmpty);
  // And now Black is the one who must wait.
  EXPECT_FALSE(s.is_legal_move(kBlack, vertex(s, "D3")));
}

TEST(GoRules, TripleKoCycleIsStoppedByPositionalSuperko) {
  // Three kos. In each, x is the point inside Black's mouth and y inside
  // White's; a white stone on x (Black may take at y) or a black stone on
  // y (White may take at x).
  //   ko 1: x = B7, y = C7, white stone on B7
  //   ko 2: x = G7, y = H7, black stone on H7
  //   ko 3: x = B3, y = C3, white stone on B3
  auto s = go_position({
      ".........",
      ".XO...XO.",
      "XO.O.X.XO",
      ".XO...XO.",
      ".........",
      ".XO......",
      "XO.O.....",
      ".XO......",
      ".........",
  });
  const char* cycle[6][2] = {{"B", "C7"}, {"W", "G7"}, {"B", "C3"},
                             {"W", "B7"}, {"B", "H7"}, {"W", "B3"}};
  const std::uint64_t start = s.board().stones_hash();
  for (int i = 0; i < 5; ++i) {
    const go::Color c = cycle[i][0][0] == 'B' ? kBlack : kWhite;
    ASSERT_TRUE(s.is_legal_move(c, vertex(s, cycle[i][1]))) << "move " << i + 1 << "\n"
                                                            << s.to_string();
    s.play(c, vertex(s, cycle[i][1]));
  }
  // The sixth capture would bring back the starting position.
  EXPECT_EQ(s.board().hash_after(vertex(s, "B3"), kWhite), start);
  EXPECT_FALSE(s.is_legal_move(kWhite, vertex(s, "B3")));
  EXPECT_EQ(s.illegal_reason(kWhite, vertex(s, "B3")), "superko");
  // The simple-ko rule alone would allow it: the fast board says legal.
  EXPECT_TRUE(s.board().is_legal(vertex(s, "B3"), kWhite));
}

TEST(GoRules, MultiStoneSuicideIsIllegalUnlessTheRulesAllowIt) {
  const std::vector<std::string> rows = {
      ".....", ".....", ".....", "XX...", "O.X..",
  };
  auto s = go_position(rows, kWhite);
  EXPECT_FALSE(s.is_legal_move(kWhite, vertex(s, "B1")));
  EXPECT_EQ(s.illegal_reason(kWhite, vertex(s, "B1")), "suicide");

  go::Rules tromp_taylor;
  tromp_taylor.allow_suicide = true;
  auto t = go_position(rows, kWhite, tromp_taylor);
  ASSERT_TRUE(t.is_legal_move(kWhite, vertex(t, "B1")));
  t.play(kWhite, vertex(t, "B1"));
  EXPECT_EQ(stone_at(t, "A1"), kEmpty);
  EXPECT_EQ(stone_at(t, "B1"), kEmpty);
  EXPECT_EQ(t.board().captures(kBlack), 2);  // White's own stones count for Black
  // A single-stone suicide would repeat the position: superko forbids it.
  auto u = go_position({".....", ".....", ".....", "X....", ".X..."}, kWhite, tromp_taylor);
  EXPECT_FALSE(u.is_legal_move(kWhite, vertex(u, "A1")));
}

TEST(GoRules, CaptureMakesASuicideLookingMoveLegal) {
  auto s = go_position({
      ".....",
      ".....",
      ".....",
      "XOX..",
      "O.O..",
  });
  // B1 has no empty neighbour, but it takes A1.
  ASSERT_TRUE(s.is_legal_move(kBlack, vertex(s, "B1")));
  s.play(kBlack, vertex(s, "B1"));
  EXPECT_EQ(stone_at(s, "A1"), kEmpty);
  EXPECT_EQ(stone_at(s, "B2"), kWhite);
  EXPECT_EQ(stone_at(s, "C1"), kWhite);
  EXPECT_EQ(s.board().liberties(vertex(s, "B1")), 1);
}

TEST(GoRules, SekiAndDameScoreForNobody) {
  // Seki on the left edge: the white group and the black stone on A4 share
  // their only liberties, A5 and A3; whoever fills one is captured. Counted
  // by hand: Black has 13 stones and owns D5, E4, D1, E1 (17); White has 6
  // stones; A5 and A3 touch both colours and count for nobody.
  auto s = go_position({
      ".OX.X",
      "XOXX.",
      ".OXXX",
      "OOXXX",
      "OXX..",
  });
  EXPECT_EQ(s.board().liberties(vertex(s, "B5")), 2);
  EXPECT_EQ(s.board().liberties(vertex(s, "A4")), 2);
  EXPECT_EQ(s.board().area_score(), 17 - 6);
  // White filling A5 would leave both in atari, Black to capture first.
  auto w = s;
  w.play(kWhite, vertex(w, "A5"));
  EXPECT_EQ(w.board().liberties(vertex(w, "B5")), 1);
  w.play(kBlack, vertex(w, "A3"));
  EXPECT_EQ(stone_at(w, "B5"), kEmpty);
}

TEST(GoRules, TwoPassesEndTheGameAndAreaDecides) {
  go::State s(5);
  s.play(kBlack, vertex(s, "C3"));
  s.apply(s.pass_action());
  EXPECT_FALSE(s.is_terminal());
  s.apply(s.pass_action());
  EXPECT_TRUE(s.is_terminal());
  EXPECT_EQ(s.score(), 25.0f - 7.0f);  // Black owns the whole board, minus komi
  EXPECT_EQ(s.returns()[0], 1.0f);
  ActionList actions;
  s.legal_actions(actions);
  EXPECT_TRUE(actions.empty());
}

TEST(GoRules, KomiMakesDrawsAndResignationDecides) {
  // Black: the A file (5). White: the C file and D, E behind it (15). The
  // B file touches both and counts for nobody.
  const std::vector<std::string> rows = {"X.O..", "X.O..", "X.O..", "X.O..", "X.O.."};
  go::Rules rules;
  rules.komi = 1.0f;
  EXPECT_EQ(go_position(rows, kBlack, rules).score(), 5.0f - 15.0f - 1.0f);
  rules.komi = -10.0f;
  auto d = go_position(rows, kBlack, rules);
  d.apply(d.pass_action());
  d.apply(d.pass_action());
  EXPECT_EQ(d.returns(), kDraw);
  go::State r(9);
  r.resign(kBlack);
  EXPECT_TRUE(r.is_terminal());
  EXPECT_EQ(r.returns()[1], 1.0f);
}

TEST(GoRules, MoveCapEndsAndScoresTheGame) {
  go::Rules rules;
  rules.max_plies = 4;
  go::State s(5, rules);
  for (const char* v : {"A1", "E5", "B1", "D5"}) {
    ASSERT_FALSE(s.is_terminal());
    s.play(s.color_to_move(), vertex(s, v));
  }
  EXPECT_TRUE(s.is_terminal());
  EXPECT_EQ(go::State(9).max_plies(), 3 * 81);
}

std::vector<float> final_owners(const go::State& s, int player, float& margin) {
  std::vector<float> owner(static_cast<std::size_t>(s.size() * s.size()), 9.0f);
  EXPECT_TRUE(s.final_ownership(player, owner, margin));
  return owner;
}

TEST(GoRules, FinalOwnershipIsTheAreaCountFromEitherSide) {
  // The seki board above, passed out: its count by hand, point by point.
  auto s = go_position({
      ".OX.X",
      "XOXX.",
      ".OXXX",
      "OOXXX",
      "OXX..",
  });
  std::vector<float> owner(25);
  float margin = 0;
  EXPECT_FALSE(s.final_ownership(0, owner, margin));  // not over yet
  s.apply(s.pass_action());
  s.apply(s.pass_action());
  const std::vector<float> black = {
      0,  -1, 1, 1, 1,  //
      1,  -1, 1, 1, 1,  //
      0,  -1, 1, 1, 1,  //
      -1, -1, 1, 1, 1,  //
      -1, 1,  1, 1, 1,
  };
  EXPECT_EQ(final_owners(s, 0, margin), black);
  EXPECT_FLOAT_EQ(margin, (17.0f - 6.0f - 7.0f) / 25.0f);
  std::vector<float> white = black;
  for (float& v : white) v = -v;
  EXPECT_EQ(final_owners(s, 1, margin), white);
  EXPECT_FLOAT_EQ(margin, -(17.0f - 6.0f - 7.0f) / 25.0f);
}

TEST(GoRules, FinalOwnershipCountsTheBoardAfterCaptures) {
  // Black takes the white stone on B4; White's wall on the E file lives.
  // B4, now empty, and A5 reach Black alone: Black's. Every other empty
  // point reaches both colours: nobody's.
  auto s = go_position({
      ".X..O",
      "XOX.O",
      "....O",
      "....O",
      "....O",
  });
  s.play(kBlack, vertex(s, "B3"));
  ASSERT_EQ(stone_at(s, "B4"), kEmpty);
  s.apply(s.pass_action());
  s.apply(s.pass_action());
  std::vector<float> black(25, 0.0f);
  for (const int i : {0, 1, 5, 6, 7, 11})
    black[static_cast<std::size_t>(i)] = 1;  // A5 B5 A4 B4 C4 B3
  for (int r = 0; r < 5; ++r) black[static_cast<std::size_t>(r * 5 + 4)] = -1;
  float margin = 0;
  EXPECT_EQ(final_owners(s, 0, margin), black);
  EXPECT_FLOAT_EQ(margin, (6.0f - 5.0f - 7.0f) / 25.0f);
  final_owners(s, 1, margin);
  EXPECT_FLOAT_EQ(margin, (5.0f - 6.0f + 7.0f) / 25.0f);
  // A resigned game has no final position to count.
  go::State r(5);
  r.resign(kWhite);
  std::vector<float> owner(25);
  EXPECT_FALSE(r.final_ownership(0, owner, margin));
}

TEST(GoRules, DefaultKomi) {
  EXPECT_EQ(go::default_rules(9).komi, 7.0f);
  EXPECT_EQ(go::default_rules(13).komi, 7.5f);
  EXPECT_EQ(go::default_rules(19).komi, 7.5f);
}

}  // namespace
}  // namespace arbor
