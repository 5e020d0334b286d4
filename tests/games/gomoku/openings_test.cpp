// The opening set against brute force: every three-stone start of renju
// practice (Black on the centre, White on one of its eight neighbours,
// Black anywhere else in the 5x5 square) is one of the 26 openings under
// exactly one board symmetry class, and no two of the 26 are the same
// position turned or mirrored.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <utility>

#include "games/gomoku/openings.h"

namespace arbor::gomoku {
namespace {

// A position's stones by colour, as comparable sets.
using Position = std::pair<std::set<Action>, std::set<Action>>;

Position position_of(const State& s, const Opening& o, int sym) {
  return {{s.symmetry_action(sym, o[0]), s.symmetry_action(sym, o[2])},
          {s.symmetry_action(sym, o[1])}};
}

// The least of a position's eight images: equal for positions that are
// the same up to symmetry.
Position canonical(const State& s, const Opening& o) {
  Position best = position_of(s, o, 0);
  for (int sym = 1; sym < s.num_symmetries(); ++sym) best = std::min(best, position_of(s, o, sym));
  return best;
}

TEST(GomokuOpenings, TheTwentySixAreEveryStartUpToSymmetryEachOnce) {
  for (const int size : {15, 19}) {
    Rules rules;
    rules.width = rules.height = size;
    const State empty(rules);
    const std::vector<Opening> openings = canonical_openings(rules);
    ASSERT_EQ(openings.size(), 26u);
    std::map<Position, int> index;
    for (int i = 0; i < 26; ++i) {
      const Opening& o = openings[static_cast<std::size_t>(i)];
      const State s = state_after(rules, o);  // legal stones, no five
      EXPECT_EQ(s.stones(), 3);
      EXPECT_EQ(s.to_move(), 1);
      EXPECT_TRUE(index.emplace(canonical(empty, o), i).second)
          << "opening " << i << " repeats one";
    }
    // 8 White cells x 23 Black cells, each found among the 26.
    const int c = size / 2;
    std::set<int> reached;
    for (int wy = -1; wy <= 1; ++wy)
      for (int wx = -1; wx <= 1; ++wx)
        for (int by = -2; by <= 2; ++by)
          for (int bx = -2; bx <= 2; ++bx) {
            if ((wx == 0 && wy == 0) || (bx == 0 && by == 0) || (bx == wx && by == wy)) continue;
            const Opening o = {c * size + c, (c + wy) * size + c + wx, (c + by) * size + c + bx};
            const auto it = index.find(canonical(empty, o));
            ASSERT_NE(it, index.end()) << opening_text(rules, o) << " is none of the 26";
            reached.insert(it->second);
          }
    EXPECT_EQ(reached.size(), 26u);
  }
}

TEST(GomokuOpenings, EachIsPlayedFromBothSidesThenTurned) {
  const Rules rules;  // 15x15
  const State empty(rules);
  const std::vector<Opening> openings = canonical_openings(rules);
  for (int k = 0; k < 26; ++k) {
    EXPECT_EQ(opening_of_game(rules, 2 * k), openings[static_cast<std::size_t>(k)]);
    EXPECT_EQ(opening_of_game(rules, 2 * k + 1), openings[static_cast<std::size_t>(k)]);
  }
  // The second round: the same openings under the next symmetry, so the
  // same position up to symmetry but not the same cells.
  const Opening again = opening_of_game(rules, 52);
  EXPECT_NE(again, openings[0]);
  EXPECT_EQ(canonical(empty, again), canonical(empty, openings[0]));
  EXPECT_EQ(opening_text(rules, openings[0]), "h8 h9 h10");
}

}  // namespace
}  // namespace arbor::gomoku
