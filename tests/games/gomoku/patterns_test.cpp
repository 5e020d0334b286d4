// The pattern tables and the threat sets the state keeps from them, against
// independent truth: a board scan that puts stones on a plain grid and
// counts five-points directly; hand-drawn threes and their known defences;
// and exhaustive game-tree search on small boards, which the pruned move
// lists must not change.
#include <gtest/gtest.h>

#include <set>
#include <unordered_map>
#include <vector>

#include "games/gomoku/state.h"
#include "games/gomoku/vcf.h"

namespace arbor::gomoku {
namespace {

constexpr int kDirs[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};

// A plain board to try stones on: 0 empty, 1 Black, 2 White.
struct Grid {
  int w, h;
  bool exact;
  std::vector<int> cells;

  explicit Grid(const State& s)
      : w(s.width()), h(s.height()), exact(s.rules().exact_five), cells(w * h) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) cells[static_cast<std::size_t>(y * w + x)] = s.cell(x, y);
  }
  int at(int x, int y) const { return cells[static_cast<std::size_t>(y * w + x)]; }

  // Whether a stone of `colour` on the empty cell makes five along `dir`.
  bool five_along(int c, int colour, int dir) const {
    const int x = c % w, y = c / w;
    int n = 1;
    for (int sign = -1; sign <= 1; sign += 2)
      for (int k = 1;; ++k) {
        const int cx = x + sign * k * kDirs[dir][0], cy = y + sign * k * kDirs[dir][1];
        if (cx < 0 || cy < 0 || cx >= w || cy >= h || at(cx, cy) != colour) break;
        ++n;
      }
    return exact ? n == 5 : n >= 5;
  }
  // Whether a stone of `colour` on the empty cell `k` makes a five along
  // `dir` that passes through the cell `c`.
  bool five_through(int k, int c, int colour, int dir) {
    if (cells[static_cast<std::size_t>(k)] != 0) return false;
    cells[static_cast<std::size_t>(k)] = colour;
    const int x = k % w, y = k / w;
    int n = 1;
    bool passes = false;
    for (int sign = -1; sign <= 1; sign += 2)
      for (int step = 1;; ++step) {
        const int cx = x + sign * step * kDirs[dir][0], cy = y + sign * step * kDirs[dir][1];
        if (cx < 0 || cy < 0 || cx >= w || cy >= h || at(cx, cy) != colour) break;
        passes = passes || cy * w + cx == c;
        ++n;
      }
    cells[static_cast<std::size_t>(k)] = 0;
    return passes && (exact ? n == 5 : n >= 5);
  }
  bool five_point(int c, int colour) const {
    if (cells[static_cast<std::size_t>(c)] != 0) return false;
    for (int d = 0; d < 4; ++d)
      if (five_along(c, colour, d)) return true;
    return false;
  }
  // The empty cells on the line through `c` along `dir` (within `reach`).
  std::vector<int> line(int c, int dir, int reach) const {
    std::vector<int> out;
    const int x = c % w, y = c / w;
    for (int k = -reach; k <= reach; ++k) {
      const int cx = x + k * kDirs[dir][0], cy = y + k * kDirs[dir][1];
      if (k != 0 && cx >= 0 && cy >= 0 && cx < w && cy < h && at(cx, cy) == 0)
        out.push_back(cy * w + cx);
    }
    return out;
  }
  // Five-points along `dir` through `c` that a stone on `c` creates.
  int new_fives_on_line(int c, int colour, int dir) {
    std::vector<int> before;
    for (int k : line(c, dir, 4)) before.push_back(five_point(k, colour));
    cells[static_cast<std::size_t>(c)] = colour;
    int n = 0, i = 0;
    for (int k : line(c, dir, 4)) {
      n += five_point(k, colour) && !before[static_cast<std::size_t>(i)];
      ++i;
    }
    cells[static_cast<std::size_t>(c)] = 0;
    return n;
  }
};

// Black and White placing stones near the stones already down, never
// making five, so that positions fill with fours and threes.
State dense_position(const Rules& r, int stones, Rng& rng) {
  State s(r);
  while (s.stones() < stones) {
    ActionList near, quiet;
    s.candidate_actions(near);
    for (Action a : near)
      if (!s.five_points(s.to_move()).contains(a)) quiet.push_back(a);
    if (quiet.empty()) break;
    s.apply(quiet[rng.uniform(static_cast<std::uint32_t>(quiet.size()))]);
  }
  return s;
}

State play(const Rules& r, std::initializer_list<const char*> moves) {
  State s(r);
  for (const char* m : moves) s.apply(*s.parse_action(m));
  return s;
}

std::set<Action> as_set(const ActionList& a) { return {a.begin(), a.end()}; }
std::set<Action> as_set(const CellSet& c) {
  std::set<Action> out;
  for (int i = 0; i < c.size(); ++i) out.insert(c[i]);
  return out;
}

TEST(GomokuPatterns, FoursAndWinningFoursMatchAGridScan) {
  int fours = 0, wins = 0;
  for (const Rules r : {Rules{15, 15, false, 0}, Rules{15, 15, true, 0}, Rules{8, 11, true, 0}}) {
    for (int g = 0; g < 30; ++g) {
      Rng rng(static_cast<std::uint64_t>(900 + g));
      const State s = dense_position(r, 10 + g * 2, rng);
      for (int p = 0; p < 2; ++p) {
        if (!s.five_points(p).empty()) continue;  // a five to make outranks every shape
        Grid grid(s);
        std::set<Action> four_cells, win_cells;
        for (int c = 0; c < s.num_actions(); ++c) {
          if (grid.cells[static_cast<std::size_t>(c)] != 0) continue;
          int lines_with_four = 0, most = 0;
          for (int d = 0; d < 4; ++d) {
            const int n = grid.new_fives_on_line(c, p + 1, d);
            lines_with_four += n > 0;
            most = std::max(most, n);
          }
          if (lines_with_four > 0) four_cells.insert(c);
          if (most >= 2 || lines_with_four >= 2) win_cells.insert(c);
        }
        ASSERT_EQ(as_set(s.four_points(p)), four_cells) << s.to_string();
        ASSERT_EQ(as_set(s.win_points(p)), win_cells) << s.to_string();
        if (p == s.to_move()) {
          ASSERT_EQ(as_set(four_moves(s)), four_cells);
        }
        fours += static_cast<int>(four_cells.size());
        wins += static_cast<int>(win_cells.size());
      }
    }
  }
  EXPECT_GT(fours, 300);  // the positions did exercise the tables
  EXPECT_GT(wins, 40);
}

TEST(GomokuPatterns, OpenThreesMatchAGridScanInFreestyle) {
  int threes = 0;
  for (int g = 0; g < 30; ++g) {
    Rng rng(static_cast<std::uint64_t>(300 + g));
    const State s = dense_position(Rules{}, 6 + g, rng);
    for (int p = 0; p < 2; ++p) {
      if (!s.five_points(p).empty()) continue;
      Grid grid(s);
      std::set<Action> expected;
      for (int c = 0; c < s.num_actions(); ++c) {
        if (grid.cells[static_cast<std::size_t>(c)] != 0) continue;
        for (int d = 0; d < 4 && !expected.contains(c); ++d) {
          if (grid.new_fives_on_line(c, p + 1, d) > 0) continue;  // a four on this line
          // An open three: a second stone on the line makes two five-points
          // whose fives pass through this cell.
          grid.cells[static_cast<std::size_t>(c)] = p + 1;
          for (int j : grid.line(c, d, 4)) {
            grid.cells[static_cast<std::size_t>(j)] = p + 1;
            int through = 0;
            for (int k : grid.line(c, d, 4)) through += grid.five_through(k, c, p + 1, d);
            grid.cells[static_cast<std::size_t>(j)] = 0;
            if (through >= 2) {
              expected.insert(c);
              break;
            }
          }
          grid.cells[static_cast<std::size_t>(c)] = 0;
        }
      }
      ASSERT_EQ(as_set(s.three_points(p)), expected) << s.to_string();
      threes += static_cast<int>(expected.size());
    }
  }
  EXPECT_GT(threes, 100);
}

TEST(GomokuPatterns, TheKnownDefencesOfThrees) {
  // Black's split three h8 i8 _ k8 (White's three a1 b1 c1 far away), White
  // to move: j8 would make an open four; g8, j8 and l8 stop it, and White's
  // own fours (d1, e1) hold it off. Nothing else does.
  const State split = play(Rules{}, {"h8", "a1", "i8", "b1", "k8", "c1", "o15"});
  EXPECT_EQ(as_set(split.win_points(0)), (std::set<Action>{*split.parse_action("j8")}));
  ActionList a;
  split.search_actions(a);
  std::set<Action> expected;
  for (const char* c : {"g8", "j8", "l8", "d1", "e1"}) expected.insert(*split.parse_action(c));
  EXPECT_EQ(as_set(a), expected) << split.to_string();
  // Black's solid three h8 i8 j8: only the two cells beside it (g8, k8).
  const State solid = play(Rules{}, {"h8", "a15", "i8", "o15", "j8", "h1", "o1"});
  solid.search_actions(a);
  EXPECT_EQ(as_set(a), (std::set<Action>{*solid.parse_action("g8"), *solid.parse_action("k8")}));
  // Two open threes apart (h8 i8 j8 and c3 c4 c5): no stone stops both, so
  // the list falls back to the cells that would make Black's open fours.
  const State two =
      play(Rules{}, {"h8", "a15", "i8", "o15", "j8", "h1", "c3", "o1", "c4", "n14", "c5", "m1"});
  ASSERT_EQ(as_set(two.win_points(0)).size(), 4u);
  two.search_actions(a);
  EXPECT_EQ(as_set(a), as_set(two.win_points(0)));
  // With an open four to make, the mover makes it (it wins): i8 or m8.
  const State own = play(Rules{}, {"j8", "a15", "k8", "c15", "l8", "e15"});
  own.search_actions(a);
  EXPECT_EQ(as_set(a), (std::set<Action>{*own.parse_action("i8"), *own.parse_action("m8")}));
}

TEST(GomokuPatterns, PriorsRankThreatsAboveQuietMoves) {
  // Black h8 i8 j8 (open), White a1 b1 c1, Black's c3 far off; White to move.
  const State s = play(Rules{}, {"h8", "a1", "i8", "b1", "j8", "c1", "c3"});
  ActionList moves;
  s.candidate_actions(moves);
  std::vector<float> priors(moves.size());
  s.move_priors(moves, priors);
  float total = 0.0f;
  const auto prior = [&](const char* cell) {
    for (std::size_t i = 0; i < moves.size(); ++i)
      if (moves[i] == *s.parse_action(cell)) return priors[i];
    ADD_FAILURE() << cell << " is not a candidate";
    return 0.0f;
  };
  for (float p : priors) {
    EXPECT_GT(p, 0.0f);
    total += p;
  }
  EXPECT_NEAR(total, 1.0f, 1e-5f);
  // White's own four (d1) and the block of Black's open four (g8) well
  // above a cell that does neither (h10); making a threat above stopping one.
  EXPECT_GT(prior("d1"), 3 * prior("h10"));
  EXPECT_GT(prior("g8"), 2 * prior("h10"));
  EXPECT_GT(prior("d1"), prior("g8"));
}

// Exact game values by full-width negamax with memo, for the mover.
class Solver {
 public:
  explicit Solver(bool pruned) : pruned_(pruned) {}
  int value(const State& s) {
    if (s.is_terminal()) return s.winner() < 0 ? 0 : (s.winner() == s.to_move() ? 1 : -1);
    const auto it = memo_.find(s.hash());
    if (it != memo_.end()) return it->second;
    ActionList moves;
    if (pruned_) {
      s.search_actions(moves);
      ActionList all;
      s.legal_actions(all);
      const int me = s.to_move();
      narrowed_ += moves.size() < all.size() && s.five_points(0).empty() &&
                   s.five_points(1).empty() && s.win_points(me).empty();
    } else {
      s.legal_actions(moves);
    }
    int best = -1;
    for (Action m : moves) {
      State t = s;
      t.apply(m);
      best = std::max(best, -value(t));
      if (best == 1) break;
    }
    memo_[s.hash()] = best;
    return best;
  }
  long narrowed() const { return narrowed_; }

 private:
  bool pruned_;
  long narrowed_ = 0;  // positions where the defences to a threat left moves out
  std::unordered_map<std::uint64_t, int> memo_;
};

TEST(GomokuPatterns, PrunedMovesKeepExactValuesOnSmallBoards) {
  int compared = 0, decided = 0;
  long narrowed = 0;
  for (const Rules r : {Rules{7, 7, false, 0}, Rules{7, 7, true, 0}}) {
    for (int g = 0; g < 40; ++g) {
      Rng rng(static_cast<std::uint64_t>(70 + g));
      const State s = dense_position(r, 49 - 11, rng);
      if (s.is_terminal() || s.stones() != 38) continue;
      ActionList near, legal;
      s.candidate_actions(near);
      s.legal_actions(legal);
      if (near.size() != legal.size()) continue;  // only the threat pruning is on trial
      const int full = Solver(false).value(s);
      Solver pruned(true);
      ASSERT_EQ(pruned.value(s), full) << s.to_string();
      narrowed += pruned.narrowed();
      ++compared;
      decided += full != 0;
    }
  }
  EXPECT_GE(compared, 40);
  EXPECT_GE(decided, 10);
  EXPECT_GT(narrowed, 500);  // the defences were on trial
}

}  // namespace
}  // namespace arbor::gomoku
