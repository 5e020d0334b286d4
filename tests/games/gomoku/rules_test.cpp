// Gomoku rules against independent truth: a whole-board scan for lines of
// five (or exactly five) checks every incremental win and five-point, over
// seeded random games; hand-drawn shapes check the threat classes.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "games/gomoku/state.h"

namespace arbor::gomoku {
namespace {

// The longest line of `colour` through (x, y) in direction (dx, dy) if a
// stone of that colour stood there; by scanning the board directly.
int line_through(const State& s, int x, int y, int dx, int dy, int colour) {
  int n = 1;
  for (int sign = -1; sign <= 1; sign += 2)
    for (int k = 1;; ++k) {
      const int cx = x + sign * k * dx, cy = y + sign * k * dy;
      if (cx < 0 || cy < 0 || cx >= s.width() || cy >= s.height() || s.cell(cx, cy) != colour)
        break;
      ++n;
    }
  return n;
}

bool wins_with(const State& s, int x, int y, int colour) {
  const int dirs[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
  for (const auto& d : dirs) {
    const int n = line_through(s, x, y, d[0], d[1], colour);
    if (s.rules().exact_five ? n == 5 : n >= 5) return true;
  }
  return false;
}

std::set<int> brute_five_points(const State& s, int player) {
  std::set<int> out;
  for (int y = 0; y < s.height(); ++y)
    for (int x = 0; x < s.width(); ++x)
      if (s.cell(x, y) == 0 && wins_with(s, x, y, player + 1)) out.insert(y * s.width() + x);
  return out;
}

State play(const Rules& r, std::initializer_list<const char*> moves) {
  State s(r);
  for (const char* m : moves) {
    const auto a = s.parse_action(m);
    EXPECT_TRUE(a.has_value()) << m;
    s.apply(*a);
  }
  return s;
}

TEST(GomokuRules, FivePointsAndWinsMatchABoardScan) {
  for (const Rules r : {Rules{15, 15, false, 0}, Rules{15, 15, true, 0}, Rules{9, 7, true, 0},
                        Rules{6, 6, false, 0}}) {
    int wins = 0;
    for (int g = 0; g < 40; ++g) {
      Rng rng(static_cast<std::uint64_t>(500 + g));
      State s(r);
      while (!s.is_terminal()) {
        for (int p = 0; p < 2; ++p) {
          const CellSet& f = s.five_points(p);
          std::set<int> inc;
          for (int i = 0; i < f.size(); ++i) inc.insert(f[i]);
          ASSERT_EQ(inc, brute_five_points(s, p)) << s.to_string();
        }
        // Dense play near stones makes fives and overlines happen.
        ActionList near;
        s.candidate_actions(near);
        const Action a = near[rng.uniform(static_cast<std::uint32_t>(near.size()))];
        const int x = a % s.width(), y = a / s.width();
        const bool should_win = wins_with(s, x, y, s.to_move() + 1);
        const int mover = s.to_move();
        s.apply(a);
        ASSERT_EQ(s.winner() == mover, should_win) << s.to_string();
        if (should_win) ++wins;
      }
      if (s.winner() < 0) {
        EXPECT_TRUE(s.stones() == s.num_actions()) << "only a full board is a draw here";
        EXPECT_EQ(s.returns(), kDraw);
      }
    }
    EXPECT_GT(wins, 20) << r.width << "x" << r.height;
  }
}

TEST(GomokuRules, CellSetsCompareAsSets) {
  CellSet a, b;
  for (int c : {5, 9, 40, 7}) a.insert(c);
  for (int c : {40, 7, 12, 5, 9}) b.insert(c);
  EXPECT_FALSE(a == b);
  b.erase(12);  // leaves a stale slot behind the live ones
  EXPECT_TRUE(a == b);
  a.erase(9);
  EXPECT_FALSE(a == b);
}

TEST(GomokuRules, OverlineWinsInFreestyleOnly) {
  // Black a1 b1 c1 e1 f1 (White far away), then d1 makes six in a row.
  const auto six = [](bool exact) {
    State s = play(Rules{15, 15, exact, 0},
                   {"a1", "a15", "b1", "c15", "c1", "e15", "e1", "g15", "f1", "i15", "d1"});
    return s;
  };
  EXPECT_EQ(six(false).winner(), 0);
  const State exact = six(true);
  EXPECT_EQ(exact.winner(), -1);
  EXPECT_FALSE(exact.is_terminal());
  // ... while exactly five still wins there.
  State five =
      play(Rules{15, 15, true, 0}, {"a3", "a15", "b3", "c15", "c3", "e15", "d3", "g15", "e3"});
  EXPECT_EQ(five.winner(), 0);
  EXPECT_EQ(five.returns(), win_for(0));
}

TEST(GomokuRules, DiagonalsAndTheMoveCap) {
  State s = play(Rules{}, {"a1", "o1", "b2", "o3", "c3", "o5", "d4", "o7", "e5"});
  EXPECT_EQ(s.winner(), 0);
  State anti = play(Rules{}, {"a1", "h8", "a3", "g9", "a5", "f10", "a7", "e11", "b8", "d12"});
  EXPECT_EQ(anti.winner(), 1);
  State capped = play(Rules{15, 15, false, 4}, {"a1", "c3", "e5", "g7"});
  EXPECT_TRUE(capped.is_terminal());
  EXPECT_EQ(capped.returns(), kDraw);
}

TEST(GomokuRules, CoordinatesFollowRenjuNotationAndGomocupCells) {
  const State s(Rules{});
  EXPECT_EQ(s.parse_action("h8"), 7 * 15 + 7);  // the centre
  EXPECT_EQ(s.parse_action("A15"), 0);          // Gomocup (0, 0) is the top left
  EXPECT_EQ(s.action_to_string(14), "o15");
  EXPECT_FALSE(s.parse_action("p1").has_value());
  EXPECT_FALSE(s.parse_action("a16").has_value());
  EXPECT_FALSE(s.parse_action("a0").has_value());
  const State big(Rules{22, 22, false, 0});
  EXPECT_EQ(big.parse_action("v22"), 21);
  EXPECT_EQ(big.action_to_string(22 * 22 - 1), "v1");
}

TEST(GomokuRules, ThreatClassesOfHandDrawnShapes) {
  // Black stones on row 8 at d8 e8 f8; White elsewhere.
  State s = play(Rules{}, {"d8", "a1", "e8", "a3", "f8", "a5"});
  const auto at = [&](const char* c, int player) {
    return s.threat_at(*s.parse_action(c), player);
  };
  EXPECT_EQ(at("g8", 0), Threat::kOpenFour);  // _ d e f g _ : two ways to five
  EXPECT_EQ(at("c8", 0), Threat::kOpenFour);
  EXPECT_EQ(at("h8", 0), Threat::kFour);  // d e f _ h: one way (g8)
  EXPECT_EQ(at("d9", 0), Threat::kNone);
  EXPECT_EQ(at("a7", 1), Threat::kNone);
  // White's a1 a3 a5 plus a2: only a4 completes five, so a four.
  EXPECT_EQ(at("a2", 1), Threat::kFour);
  // b _ d e f: one way to five (c8), so a four.
  EXPECT_EQ(at("b8", 0), Threat::kFour);
  State t = play(Rules{}, {"h8", "a1", "i8", "a3"});
  EXPECT_EQ(t.threat_at(*t.parse_action("j8"), 0), Threat::kOpenThree);  // h i j, open both ends
  EXPECT_EQ(t.threat_at(*t.parse_action("k8"), 0), Threat::kOpenThree);  // split three h i _ k
  EXPECT_EQ(t.threat_at(*t.parse_action("h8"), 0), Threat::kNone);       // occupied
  EXPECT_EQ(s.threat_at(*s.parse_action("g8"), 1), Threat::kNone);
  State w = play(Rules{}, {"a1", "h8", "a3", "i8", "a5", "j8", "a7", "k8"});
  EXPECT_EQ(w.threat_at(*w.parse_action("l8"), 1), Threat::kFive);
}

// The threats feature set: the four stone planes first, then for the mover
// and then the opponent the cells where a stone makes five, a four, a win
// next and an open three. Checked by hand on a drawn board, and on random
// games against what each cell's lines make (threats_at).
TEST(GomokuRules, ThreatPlanesMarkWhereEachSideMakesFiveFourWinOrOpenThree) {
  const auto cells_of = [](const std::vector<float>& planes, int plane, const State& st) {
    std::set<std::string> out;
    const int n = st.num_actions();
    for (int c = 0; c < n; ++c)
      if (planes[static_cast<std::size_t>(plane * n + c)] != 0.0f)
        out.insert(st.action_to_string(c));
    return out;
  };
  EXPECT_EQ(State::feature_planes("stones"), State::kPlanes);
  EXPECT_EQ(State::feature_planes("threats"), State::kPlanesWithThreats);
  EXPECT_EQ(State::feature_planes("liberties"), 0);
  // Black d8 e8 f8, White a1 a3 a5; Black to move.
  const State s = play(Rules{}, {"d8", "a1", "e8", "a3", "f8", "a5"});
  ASSERT_TRUE(s.encodes(12));
  EXPECT_FALSE(s.encodes(5));
  std::vector<float> wide(static_cast<std::size_t>(12 * s.num_actions()));
  s.encode_as(12, wide);
  using Cells = std::set<std::string>;
  EXPECT_EQ(cells_of(wide, 0, s), (Cells{"d8", "e8", "f8"}));  // the mover's stones
  EXPECT_EQ(cells_of(wide, 1, s), (Cells{"a1", "a3", "a5"}));
  EXPECT_EQ(cells_of(wide, 2, s), (Cells{"a5"}));
  EXPECT_EQ(cells_of(wide, 3, s).size(), 225u);  // Black to move
  EXPECT_TRUE(cells_of(wide, 4, s).empty());     // no five to make yet
  EXPECT_EQ(cells_of(wide, 5, s), (Cells{"b8", "c8", "g8", "h8"}));
  EXPECT_EQ(cells_of(wide, 6, s), (Cells{"c8", "g8"}));  // _ d e f _ made open
  EXPECT_TRUE(cells_of(wide, 8, s).empty());
  EXPECT_EQ(cells_of(wide, 9, s), (Cells{"a2", "a4"}));  // a1 a3 a5 and one: a four
  EXPECT_TRUE(cells_of(wide, 10, s).empty());
  std::vector<float> narrow(static_cast<std::size_t>(4 * s.num_actions()));
  s.encode(narrow);
  EXPECT_TRUE(std::equal(narrow.begin(), narrow.end(), wide.begin()));
  // After Black g8 (an open four) White is the mover: the sides swap.
  State t = s;
  t.apply(*t.parse_action("g8"));
  t.encode_as(12, wide);
  EXPECT_EQ(cells_of(wide, 0, t), (Cells{"a1", "a3", "a5"}));
  EXPECT_TRUE(cells_of(wide, 3, t).empty());
  EXPECT_TRUE(cells_of(wide, 4, t).empty());
  EXPECT_EQ(cells_of(wide, 5, t), (Cells{"a2", "a4"}));
  EXPECT_EQ(cells_of(wide, 8, t), (Cells{"c8", "h8"}));  // Black's fives to block

  for (const Rules r : {Rules{15, 15, false, 0}, Rules{9, 9, true, 0}}) {
    for (int g = 0; g < 20; ++g) {
      Rng rng(static_cast<std::uint64_t>(900 + g));
      State st(r);
      wide.assign(static_cast<std::size_t>(12 * st.num_actions()), 0.0f);
      while (!st.is_terminal()) {
        st.encode_as(12, wide);
        const int n = st.num_actions();
        for (int side = 0; side < 2; ++side) {
          const int player = side == 0 ? st.to_move() : 1 - st.to_move();
          for (int c = 0; c < n; ++c) {
            const bool empty = st.cell(c % r.width, c / r.width) == 0;
            const CellThreats th = empty ? st.threats_at(c, player) : CellThreats{};
            const bool want[4] = {th.fives > 0, th.fours > 0, th.wins(), th.open_threes > 0};
            for (int k = 0; k < 4; ++k)
              ASSERT_EQ(wide[static_cast<std::size_t>((4 + 4 * side + k) * n + c)] != 0.0f, want[k])
                  << "plane " << 4 + 4 * side + k << " cell " << st.action_to_string(c) << "\n"
                  << st.to_string();
          }
        }
        ActionList near;
        st.candidate_actions(near);
        st.apply(near[rng.uniform(static_cast<std::uint32_t>(near.size()))]);
      }
    }
  }
}

TEST(GomokuRules, SearchActionsWinThenBlockThenNearStones) {
  State empty(Rules{});
  ActionList a;
  empty.search_actions(a);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0], *empty.parse_action("h8"));
  // Black has four in a row d8..g8 open at c8 and h8; White to move must
  // block, but two blocks are needed: both are listed.
  State s = play(Rules{}, {"d8", "a1", "e8", "a3", "f8", "a5", "g8"});
  s.search_actions(a);
  EXPECT_EQ(std::set<Action>(a.begin(), a.end()),
            (std::set<Action>{*s.parse_action("c8"), *s.parse_action("h8")}));
  // With a four of its own, White wins instead of blocking.
  State w = play(Rules{}, {"d8", "a1", "e8", "a2", "f8", "a3", "g8", "a4", "o15"});
  w.search_actions(a);
  EXPECT_EQ(std::set<Action>(a.begin(), a.end()), (std::set<Action>{*w.parse_action("a5")}));
  // Quiet position: the empty cells within two of a stone.
  State q = play(Rules{}, {"h8"});
  q.search_actions(a);
  EXPECT_EQ(a.size(), 24u);
}

TEST(GomokuRules, PlayoutsWinAtOnceAndBlockFours) {
  for (int g = 0; g < 200; ++g) {
    Rng rng(static_cast<std::uint64_t>(g));
    State s(Rules{});
    // A random position near the centre, then one playout move.
    const int plies = 6 + static_cast<int>(rng.uniform(30));
    for (int i = 0; i < plies && !s.is_terminal(); ++i) {
      ActionList near;
      s.candidate_actions(near);
      s.apply(near[rng.uniform(static_cast<std::uint32_t>(near.size()))]);
    }
    if (s.is_terminal()) continue;
    const int mover = s.to_move();
    const bool can_win = !s.five_points(mover).empty();
    const bool must_block = !can_win && !s.five_points(1 - mover).empty();
    Rules capped = s.rules();
    capped.max_moves = s.stones() + 1;
    State one(capped);
    for (std::int16_t m : s.history()) one.apply(m);
    one.playout(rng);
    if (can_win) {
      EXPECT_EQ(one.winner(), mover);
    }
    if (must_block) {
      const CellSet& f = s.five_points(1 - mover);
      bool blocked = false;
      for (int i = 0; i < f.size(); ++i) blocked = blocked || f[i] == one.last_move();
      EXPECT_TRUE(blocked) << s.to_string();
    }
  }
}

}  // namespace
}  // namespace arbor::gomoku
