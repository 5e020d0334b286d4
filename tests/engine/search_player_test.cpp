// The one owner of a search tree across a game: what it keeps between
// moves, when it starts afresh, how it spends a watched search, and what
// it says of its last move. The tree's own counts are the truth.
#include "engine/search_player.h"

#include <gtest/gtest.h>

#include <regex>
#include <vector>

#include "games/go/state.h"
#include "games/tictactoe.h"

namespace arbor {
namespace {

using Ttt = tictactoe::State;
using Player = SearchPlayer<Ttt, RolloutEvaluator>;

SearchConfig uct(std::uint64_t seed) {
  SearchConfig c;
  c.seed = seed;
  c.solver = false;  // so that tic-tac-toe's root is not proven (and stops) early
  return c;
}

// The visits of the node reached from the root by `path`; -1 when the tree
// does not hold it.
int visits_along(const Mcts<Ttt, RolloutEvaluator>& mcts, const std::vector<Action>& path) {
  const NodeArena& arena = mcts.arena();
  const Node* node = &mcts.root();
  for (Action a : path) {
    const Node* next = nullptr;
    for (std::uint32_t i = 0; node->expanded() && i < node->num_children; ++i)
      if (arena[node->first_child + i].action == a) next = &arena[node->first_child + i];
    if (next == nullptr) return -1;
    node = next;
  }
  return node->visits();
}

Ttt after(std::initializer_list<Action> moves) {
  Ttt s;
  for (Action a : moves) s.apply(a);
  return s;
}

TEST(SearchPlayer, FollowKeepsTheSubtreeOfOurMoveAndTheReply) {
  Player p(uct(1), RolloutEvaluator{});
  p.sync(Ttt{});
  p.search(4000);
  const Action ours = p.best_action();
  const Action reply = ours == 4 ? 0 : 4;
  const int kept = visits_along(p.mcts(), {ours, reply});
  ASSERT_GT(kept, 10);
  const std::vector<Action> played{ours, reply};
  p.follow(after({ours, reply}), played);
  EXPECT_EQ(p.mcts().root().visits(), kept);
  EXPECT_EQ(p.root_state().hash(), after({ours, reply}).hash());
}

TEST(SearchPlayer, FollowStartsAfreshWhenTheMovesDoNotLeadToTheState) {
  Player p(uct(2), RolloutEvaluator{});
  p.sync(Ttt{});
  p.search(2000);
  // Legal moves that end elsewhere (a takeback, a new board).
  const std::vector<Action> elsewhere{0, 1};
  p.follow(after({4, 8}), elsewhere);
  EXPECT_EQ(p.mcts().root().visits(), 0);
  EXPECT_EQ(p.root_state().hash(), after({4, 8}).hash());
  // An illegal move on the way: the cell is taken.
  p.search(500);
  const std::vector<Action> illegal{4};
  p.follow(after({4, 8, 0}), illegal);
  EXPECT_EQ(p.mcts().root().visits(), 0);
}

TEST(SearchPlayer, ObserveFollowsOnlyAMovePlayedAtTheRoot) {
  Player p(uct(3), RolloutEvaluator{});
  p.sync(Ttt{});
  p.search(3000);
  const int kept = visits_along(p.mcts(), {4});
  p.observe(Ttt{}, 4);
  p.sync(after({4}));
  EXPECT_EQ(p.mcts().root().visits(), kept);
  // A move seen at another position: the next sync starts afresh.
  p.search(500);
  p.observe(after({0}), 1);
  p.sync(after({4, 1}));
  EXPECT_EQ(p.mcts().root().visits(), 0);
}

TEST(SearchPlayer, AWatchedSearchSpendsItsBudgetInSlicesAndStopsWhenTold) {
  SearchPlayer<go::State, RolloutEvaluator> p(SearchConfig{}, RolloutEvaluator{});
  const go::State board(5);
  p.sync(board);
  SearchLimits limits;
  limits.playouts = 20000;
  int slices = 0, seen = 0;
  const SearchSummary& s = p.search(
      limits,
      [&](const SearchSummary& slice) {
        ++slices;
        seen += slice.playouts;
        return true;
      },
      false);
  EXPECT_GE(slices, 1);
  EXPECT_EQ(s.playouts, seen);  // the move's total over its slices
  EXPECT_GE(s.playouts, limits.playouts);
  EXPECT_EQ(p.mcts().root().visits(), s.playouts);
  // Until stopped: only the watcher ends it, here at its third report.
  p.sync(board);
  slices = 0;
  p.search(
      limits, [&](const SearchSummary&) { return ++slices < 3; }, true);
  EXPECT_EQ(slices, 3);
}

TEST(SearchPlayer, WantsToResignOnlyALostPosition) {
  SearchConfig c;  // with the MCTS-solver
  c.seed = 4;
  // X to move at XX O / . . O / . . . loses with best play (brute force:
  // X must block 8, then O's block at 4 forks 3 and 6).
  Player lost(c, RolloutEvaluator{});
  lost.sync(after({0, 2, 1, 5}));
  lost.search(20000);
  EXPECT_LT(lost.last().children.front().proven, 0) << lost.describe();
  EXPECT_TRUE(lost.wants_resign(0.05));
  EXPECT_FALSE(lost.wants_resign(0.0));  // 0: never
  // X to move at X O . / X . . / . . O wins at 6 at once.
  Player winning(c, RolloutEvaluator{});
  winning.sync(after({0, 1, 3, 8}));
  winning.search(20000);
  EXPECT_FALSE(winning.wants_resign(0.05)) << winning.describe();
}

TEST(SearchPlayer, ReportsWhatTheLastSearchDid) {
  Player p(uct(5), RolloutEvaluator{});
  EXPECT_EQ(p.report(), "");
  EXPECT_EQ(p.describe(), "");
  p.sync(Ttt{});
  p.search(1000);
  const std::string line = p.report();
  std::smatch m;
  ASSERT_TRUE(std::regex_match(line, m,
                               std::regex(R"((\d+) visits in \d+\.\d\d s \(\d+ visits/s\); (\S+) )"
                                          R"(with (\d+) visits, win rate \d+\.\d%; (\d+) nodes)")))
      << line;
  EXPECT_EQ(std::stoi(m[1]), 1000);
  EXPECT_EQ(m[2], Ttt{}.action_to_string(p.best_action()));
  EXPECT_EQ(std::stoi(m[3]), p.last().children.front().visits);
  EXPECT_EQ(static_cast<std::uint32_t>(std::stoul(m[4])), p.last().nodes);
  EXPECT_EQ(p.describe().rfind(
                std::to_string(p.last().children.front().visits) + " of 1000 visits, win rate ", 0),
            0u)
      << p.describe();
}

}  // namespace
}  // namespace arbor
