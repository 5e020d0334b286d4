#include <gtest/gtest.h>
#include <algorithm>

#include <map>

#include "games/go/ownership.h"
#include "games/go/state.h"
#include "tests/support/go_position.h"

namespace arbor {
namespace {

using go::kBlack;
using go::kWhite;
using testing::go_position;
using testing::vertex;

// Black's eyes in the corner (A5, A1, E1), on the edge (C5, E5) and in the
// middle (B3, D3); C2 is not an eye, White's C1 sits below it.
go::State eyes_position() {
  return go_position({
      ".X.X.",
      "XXXXX",
      "X.X.X",
      "XX.XX",
      ".XOX.",
  });
}

TEST(GoBoard, EyesInTheCornerOnTheEdgeAndInTheMiddle) {
  auto s = eyes_position();
  const auto& b = s.board();
  EXPECT_TRUE(b.is_true_eye(vertex(s, "A5"), kBlack));   // corner
  EXPECT_TRUE(b.is_true_eye(vertex(s, "C5"), kBlack));   // edge
  EXPECT_TRUE(b.is_true_eye(vertex(s, "A1"), kBlack));   // corner, diagonal B2 black
  EXPECT_TRUE(b.is_true_eye(vertex(s, "E1"), kBlack));   // corner, diagonal D2 black
  EXPECT_TRUE(b.is_true_eye(vertex(s, "B3"), kBlack));   // middle, diagonal C2 empty
  EXPECT_FALSE(b.is_true_eye(vertex(s, "B3"), kWhite));  // Black's eye is no eye of White's
  EXPECT_FALSE(b.is_true_eye(vertex(s, "C2"), kBlack));  // C1 is White: not surrounded
}

TEST(GoState, SearchLeavesOutOnlyTheMoversOwnTrueEyes) {
  // Every empty point but C2 is a true eye of Black's, legal to fill since
  // the group keeps its other liberties; C2 captures C1.
  auto s = eyes_position();
  auto names = [&](auto&& list) {
    ActionList out;
    list(out);
    std::vector<std::string> v;
    for (const Action a : out) v.push_back(s.action_to_string(a));
    return v;
  };
  EXPECT_EQ(names([&](ActionList& o) { s.legal_actions(o); }),
            (std::vector<std::string>{"A5", "C5", "E5", "B3", "D3", "C2", "A1", "E1", "pass"}));
  EXPECT_EQ(names([&](ActionList& o) { s.search_actions(o); }),
            (std::vector<std::string>{"C2", "pass"}));
  s.set_to_move(kWhite);  // for White each point but C2 is suicide, and C2 too
  EXPECT_EQ(names([&](ActionList& o) { s.search_actions(o); }), (std::vector<std::string>{"pass"}));
}

TEST(GoBoard, DiagonalRuleForEyes) {
  // The middle point C3: one enemy diagonal is allowed, two are not; on the
  // edge (C1) and in the corner (A1) none is.
  auto one = go_position({".....", ".XXO.", ".X.X.", ".XXX.", "....."});
  EXPECT_TRUE(one.board().is_true_eye(vertex(one, "C3"), kBlack));
  auto two = go_position({".....", ".OXO.", ".X.X.", ".XXX.", "....."});
  EXPECT_FALSE(two.board().is_true_eye(vertex(two, "C3"), kBlack));
  auto edge = go_position({".....", ".....", ".....", ".OXX.", ".X.X."});
  EXPECT_FALSE(edge.board().is_true_eye(vertex(edge, "C1"), kBlack));
  auto edge_ok = go_position({".....", ".....", ".....", ".XXX.", ".X.X."});
  EXPECT_TRUE(edge_ok.board().is_true_eye(vertex(edge_ok, "C1"), kBlack));
  auto corner = go_position({".....", ".....", ".....", "XO...", ".X..."});
  EXPECT_FALSE(corner.board().is_true_eye(vertex(corner, "A1"), kBlack));
  auto corner_ok = go_position({".....", ".....", ".....", "XX...", ".X..."});
  EXPECT_TRUE(corner_ok.board().is_true_eye(vertex(corner_ok, "A1"), kBlack));
}

TEST(GoBoard, FixedHandicapMatchesTheReferenceImplementation) {
  // As GNU Go 3.8 (the GTP reference implementation) answers fixed_handicap.
  const std::map<std::pair<int, int>, std::string> expected = {
      {{7, 2}, "E5 C3"},
      {{7, 4}, "C5 E5 C3 E3"},
      {{8, 3}, "C6 F6 C3"},
      {{9, 2}, "G7 C3"},
      {{9, 5}, "C7 G7 E5 C3 G3"},
      {{9, 6}, "C7 G7 C5 G5 C3 G3"},
      {{9, 7}, "C7 G7 C5 E5 G5 C3 G3"},
      {{9, 8}, "C7 E7 G7 C5 G5 C3 E3 G3"},
      {{9, 9}, "C7 E7 G7 C5 E5 G5 C3 E3 G3"},
      {{13, 3}, "D10 K10 D4"},
      {{13, 9}, "D10 G10 K10 D7 G7 K7 D4 G4 K4"},
      {{19, 2}, "Q16 D4"},
      {{19, 4}, "D16 Q16 D4 Q4"},
      {{19, 5}, "D16 Q16 K10 D4 Q4"},
      {{19, 8}, "D16 K16 Q16 D10 Q10 D4 K4 Q4"},
      {{19, 9}, "D16 K16 Q16 D10 K10 Q10 D4 K4 Q4"},
  };
  for (const auto& [key, text] : expected) {
    go::State s(key.first);
    const auto points = go::fixed_handicap(s.board(), key.second);
    ASSERT_TRUE(points.has_value()) << key.first << "/" << key.second;
    std::string got;
    for (go::Point p : *points) {
      if (!got.empty()) got += ' ';
      got += s.action_to_string(s.action_of(p));
    }
    EXPECT_EQ(got, text) << key.first << "/" << key.second;
  }
  // Where GNU Go answers "invalid handicap".
  for (auto [size, count] : {std::pair{7, 5}, {8, 5}, {6, 2}, {19, 10}, {19, 1}, {5, 2}})
    EXPECT_FALSE(go::fixed_handicap(go::State(size).board(), count).has_value())
        << size << "/" << count;
}

TEST(GoBoard, HandicapStonesAreSetupAndWhiteMoves) {
  go::State s(9);
  const auto stones = go::fixed_handicap(s.board(), 4);
  ASSERT_TRUE(stones.has_value());
  for (go::Point p : *stones) ASSERT_TRUE(s.set_setup_stone(p, kBlack));
  s.set_to_move(kWhite);
  EXPECT_EQ(s.setup().size(), 4u);
  EXPECT_EQ(s.ply(), 0);
  EXPECT_EQ(s.board().at(vertex(s, "C3")), kBlack);
  EXPECT_EQ(s.to_move(), 1);
  s.play(kWhite, vertex(s, "E5"));
  EXPECT_FALSE(s.set_setup_stone(vertex(s, "A1"), kBlack)) << "setup after the first move";
}

TEST(GoBoard, VerticesFollowGtp) {
  go::State s(19);
  EXPECT_EQ(s.action_to_string(0), "A19");
  EXPECT_EQ(s.action_to_string(18), "T19");
  EXPECT_EQ(s.action_to_string(18 * 19), "A1");
  EXPECT_EQ(s.parse_action("j10"), s.parse_action("J10"));
  EXPECT_FALSE(s.parse_action("I5"));  // there is no I column
  EXPECT_FALSE(s.parse_action("A20"));
  EXPECT_FALSE(s.parse_action("A0"));
  EXPECT_FALSE(s.parse_action("A05"));
  EXPECT_EQ(s.parse_action("PASS"), s.pass_action());
  go::State nine(9);
  EXPECT_FALSE(nine.parse_action("K5"));  // off a 9x9 board
}

TEST(GoFeatures, AlphaZeroPlanesHoldEightPositionsFromTheMoversView) {
  go::State s(5);
  s.play(kBlack, vertex(s, "C3"));
  s.play(kWhite, vertex(s, "D3"));
  const auto shape = s.plane_shape();
  ASSERT_EQ(shape.planes, 17);
  std::vector<float> planes(static_cast<std::size_t>(shape.size()));
  s.encode(planes);
  const int c3 = *s.parse_action("C3"), d3 = *s.parse_action("D3");
  auto at = [&](int plane, int i) { return planes[static_cast<std::size_t>(plane * 25 + i)]; };
  // Black to move: own stones are Black's.
  EXPECT_EQ(at(0, c3), 1.0f);
  EXPECT_EQ(at(8, d3), 1.0f);
  EXPECT_EQ(at(1, c3), 1.0f);  // one move ago C3 was there, D3 not yet
  EXPECT_EQ(at(9, d3), 0.0f);
  EXPECT_EQ(at(2, c3), 0.0f);  // two moves ago the board was empty
  EXPECT_EQ(at(16, 0), 1.0f);  // Black to move
}

// A 5x5 game to the ko Black has just taken at C3 (White may not retake).
void play_to_the_ko(go::State& s) {
  for (const auto& [c, v] : std::vector<std::pair<go::Color, std::string>>{{kBlack, "C4"},
                                                                           {kWhite, "D4"},
                                                                           {kBlack, "B3"},
                                                                           {kWhite, "E3"},
                                                                           {kBlack, "C2"},
                                                                           {kWhite, "D2"},
                                                                           {kBlack, "A1"},
                                                                           {kWhite, "C3"},
                                                                           {kBlack, "D3"}})
    s.play(c, vertex(s, v));
}

TEST(GoFeatures, CompactPlanesCountLibertiesAndMarkKoAndLastMoves) {
  go::State s(5, go::default_rules(5), go::Features::kCompact);
  play_to_the_ko(s);  // Black takes the ko at C3
  ASSERT_EQ(s.plane_shape().planes, 14);
  std::vector<float> planes(static_cast<std::size_t>(s.plane_shape().size()));
  s.encode(planes);
  auto at = [&](int plane, const char* v) {
    return planes[static_cast<std::size_t>(plane * 25 + *s.parse_action(v))];
  };
  // White to move. D3 (Black, one liberty) is an opponent stone in atari.
  EXPECT_EQ(at(1, "D3"), 1.0f);
  EXPECT_EQ(at(6, "D3"), 1.0f);
  EXPECT_EQ(at(0, "D4"), 1.0f);
  EXPECT_EQ(at(4, "D4"), 1.0f);  // D4 has two liberties (D5, E4)
  EXPECT_EQ(at(5, "E3"), 0.0f);  // E3 has E4, E2: two as well
  EXPECT_EQ(at(4, "E3"), 1.0f);
  EXPECT_EQ(at(9, "C3"), 1.0f);   // the ko point, barred for White
  EXPECT_EQ(at(10, "D3"), 1.0f);  // last move
  EXPECT_EQ(at(11, "C3"), 1.0f);  // the move before
  EXPECT_EQ(at(2, "C3"), 1.0f);   // empty
  EXPECT_EQ(at(13, "A1"), 0.0f);  // White to move
}

TEST(GoFeatures, TheLibertySetIsTheAlphaZeroPlanesThenChainsByLibertiesAndTheKo) {
  // The compact test's position (the ko just taken at C3), its liberties
  // counted by hand: White's D4, E3 and D2 have two each; Black's D3 one,
  // A1 two, C4 and C2 three, B3 four. A state reads any set a net asks for.
  go::State s(5);
  play_to_the_ko(s);
  EXPECT_TRUE(s.encodes(17));
  EXPECT_TRUE(s.encodes(24));
  EXPECT_TRUE(s.encodes(14));
  EXPECT_FALSE(s.encodes(18));
  EXPECT_EQ(go::features_for_planes(24), go::Features::kAlphaZeroLiberties);
  EXPECT_EQ(go::features_named("alphazero-liberties"), go::Features::kAlphaZeroLiberties);
  std::vector<float> zero(17 * 25), wide(24 * 25);
  s.encode(zero);  // the state's own set, AlphaZero's
  s.encode_as(24, wide);
  EXPECT_TRUE(std::equal(zero.begin(), zero.end(), wide.begin()));
  auto at = [&](int plane, const char* v) {
    return wide[static_cast<std::size_t>(plane * 25 + *s.parse_action(v))];
  };
  auto plane_sum = [&](int plane) {
    float sum = 0;
    for (int i = 0; i < 25; ++i) sum += wide[static_cast<std::size_t>(plane * 25 + i)];
    return sum;
  };
  // White to move: planes 17-19 are White's chains of 1, 2, 3 liberties.
  EXPECT_EQ(plane_sum(17), 0.0f);
  EXPECT_EQ(plane_sum(18), 3.0f);
  for (const char* v : {"D4", "E3", "D2"}) EXPECT_EQ(at(18, v), 1.0f) << v;
  EXPECT_EQ(plane_sum(19), 0.0f);
  // 20-22 Black's: D3 in atari, A1 with two, C4 and C2 with three; B3's four
  // are in none.
  EXPECT_EQ(plane_sum(20), 1.0f);
  EXPECT_EQ(at(20, "D3"), 1.0f);
  EXPECT_EQ(plane_sum(21), 1.0f);
  EXPECT_EQ(at(21, "A1"), 1.0f);
  EXPECT_EQ(plane_sum(22), 2.0f);
  EXPECT_EQ(at(22, "C4"), 1.0f);
  EXPECT_EQ(at(22, "C2"), 1.0f);
  // 23: the point White may not retake.
  EXPECT_EQ(plane_sum(23), 1.0f);
  EXPECT_EQ(at(23, "C3"), 1.0f);
  // A move later the ko is gone and the sides swap: Black's D3 is now the
  // mover's chain in atari.
  s.play(kWhite, vertex(s, "E4"));
  s.encode_as(24, wide);
  EXPECT_EQ(plane_sum(23), 0.0f);
  EXPECT_EQ(at(17, "D3"), 1.0f);
}

TEST(GoOwnership, AGroupWithThreeEyesOwnsItsAreaInEveryPlayout) {
  // Black's top group has three true eyes (A5, C5, E5): no playout can take
  // it, so its stones and eyes are Black's in all of them.
  auto s = go_position({".X.X.", "XXXXX", ".....", ".....", "....."}, kWhite);
  Rng rng(3);
  const auto own = go::estimate_ownership(s, 200, rng);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(own.black[static_cast<std::size_t>(i)], 1.0f) << i;
  float black_total = 0;
  for (int i = 0; i < 25; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_LE(own.black[k] + own.white[k], 1.0f + 1e-6f);
    EXPECT_NEAR(own.balance(i), own.black[k] - own.white[k], 1e-6f);
    black_total += own.black[k];
  }
  // Black to move second with ten points already safe: more than half.
  EXPECT_GT(black_total, 12.5f);
}

TEST(GoOwnership, ASekiOutlivesThePlayouts) {
  // Each chain has one eye (A5 Black's, D1 White's) and D3, their shared
  // liberty: filling it is a self-atari of the whole chain, which the
  // ownership playouts never play, so both live in every playout.
  const auto s = go_position({".XXXO", "XXOOO", "XXX.O", "XXOOO", "OOO.O"}, kBlack);
  Rng rng(5);
  const auto own = go::estimate_ownership(s, 100, rng);
  for (int i = 0; i < 25; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_EQ(own.black[k], i == 0 || s.board().at(s.point_of(i)) == kBlack ? 1.0f : 0.0f) << i;
    EXPECT_EQ(own.white[k], i == 23 || s.board().at(s.point_of(i)) == kWhite ? 1.0f : 0.0f) << i;
  }
  EXPECT_EQ(own.balance(13), 0.0f);  // D3
}

TEST(GoOwnership, AThrowInStillKillsAGroupWithOneEye) {
  // Black's group has one eye of two points (A1, B1) against White's wall
  // of three eyes: White throws a lone stone in, which Black cannot take
  // back without a self-atari of its whole chain, and captures next, in
  // every playout. The board then ends White's, but for a rare playout in
  // which Black, playing on in the space it left, makes two eyes there.
  const auto s = go_position({".O.O.", "OOOOO", "XXXXO", "XXXXO", "..XXO"}, kWhite);
  Rng rng(6);
  const auto own = go::estimate_ownership(s, 100, rng);
  for (int i = 0; i < 25; ++i) EXPECT_GE(own.white[static_cast<std::size_t>(i)], 0.95f) << i;
}

TEST(GoPlayout, EndsWithTwoPassesAndOnlyEyesLeft) {
  for (int size : {5, 9, 13, 19}) {
    Rng rng(static_cast<std::uint64_t>(size));
    for (int k = 0; k < 20; ++k) {
      go::Board b(size);
      b.playout(go::kBlack, rng, 3 * size * size);
      ASSERT_TRUE(b.is_consistent());
      // No legal non-eye move is left for either side.
      EXPECT_EQ(b.random_move(go::kBlack, rng), go::kNoPoint);
      EXPECT_EQ(b.random_move(go::kWhite, rng), go::kNoPoint);
    }
  }
}

TEST(GoPlayout, SameSeedSameGame) {
  go::Board a(9), b(9);
  Rng ra(77), rb(77);
  EXPECT_EQ(a.playout(go::kBlack, ra, 243), b.playout(go::kBlack, rb, 243));
  EXPECT_TRUE(a == b);
}

}  // namespace
}  // namespace arbor
