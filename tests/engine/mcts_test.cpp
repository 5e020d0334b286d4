// Bookkeeping of the MCTS core: visit counts, reproducibility, the memory cap.
#include <gtest/gtest.h>

#include <atomic>

#include "engine/mcts.h"
#include "games/tictactoe.h"

namespace arbor {
namespace {

// Sum of visits of a node's children, recursively checked: a node's visits
// equal its children's plus the playouts that stopped at it (one for the
// expansion visit, and the terminal or unexpanded visits before that).
void check_counts(const NodeArena& arena, std::uint32_t index, int* checked) {
  const Node& n = arena[index];
  if (!n.expanded()) return;
  int sum = 0;
  for (std::uint32_t i = 0; i < n.num_children; ++i) {
    sum += arena[n.first_child + i].visits();
    check_counts(arena, n.first_child + i, checked);
  }
  // With expand_visits = 1 one playout stops at a node before it is
  // expanded; the root is expanded on the first, which goes on down.
  const int stopped = index == 0 ? 0 : 1;
  EXPECT_EQ(sum, n.visits() - stopped);
  ++*checked;
}

TEST(Mcts, RootVisitsEqualPlayoutsAndChildrenAddUp) {
  SearchConfig config;
  config.seed = 3;
  Mcts<tictactoe::State, RolloutEvaluator> mcts(config, RolloutEvaluator{});
  mcts.set_root(tictactoe::State{});
  const auto summary = mcts.search(5000);
  EXPECT_EQ(mcts.root().visits(), 5000);
  int total = 0;
  for (const auto& c : summary.children) total += c.visits;
  EXPECT_EQ(total, 5000);
  int checked = 0;
  check_counts(mcts.arena(), 0, &checked);
  EXPECT_GT(checked, 100);
}

TEST(Mcts, SameSeedSameTree) {
  SearchConfig config;
  config.seed = 99;
  Mcts<tictactoe::State, RolloutEvaluator> a(config, RolloutEvaluator{});
  Mcts<tictactoe::State, RolloutEvaluator> b(config, RolloutEvaluator{});
  a.set_root(tictactoe::State{});
  b.set_root(tictactoe::State{});
  const auto sa = a.search(3000);
  const auto sb = b.search(3000);
  ASSERT_EQ(sa.nodes, sb.nodes);
  ASSERT_EQ(sa.children.size(), sb.children.size());
  for (std::size_t i = 0; i < sa.children.size(); ++i) {
    EXPECT_EQ(sa.children[i].action, sb.children[i].action);
    EXPECT_EQ(sa.children[i].visits, sb.children[i].visits);
  }
}

TEST(Mcts, MemoryCapHoldsAndSearchRunsToItsBudget) {
  SearchConfig config;
  config.max_memory = 200 * sizeof(Node);
  Mcts<tictactoe::State, RolloutEvaluator> mcts(config, RolloutEvaluator{});
  mcts.set_root(tictactoe::State{});
  const auto summary = mcts.search(20000);
  EXPECT_TRUE(summary.arena_full);
  EXPECT_LE(summary.nodes, 200u);
  EXPECT_EQ(mcts.root().visits(), 20000);
  // A full arena still gives a sensible move: tic-tac-toe's first move
  // draws anywhere, so only check it is legal and well visited.
  EXPECT_TRUE(tictactoe::State{}.is_legal(summary.best_action()));
}

// A clock that has run out before the first playout (a loaded machine, a
// root solver that used the budget) still gives a move: a brain that
// answers nothing forfeits the game.
TEST(Mcts, AClockRunOutAtOnceStillGivesAMove) {
  SearchConfig config;
  config.seed = 5;
  Mcts<tictactoe::State, RolloutEvaluator> mcts(config, RolloutEvaluator{});
  mcts.set_root(tictactoe::State{});
  SearchLimits limits;
  limits.seconds = 1e-12;
  const auto summary = mcts.search(limits);
  EXPECT_GE(summary.playouts, 1);
  EXPECT_TRUE(tictactoe::State{}.is_legal(summary.best_action()));
  std::atomic<bool> stop{true};
  limits.seconds = 0;
  limits.stop = &stop;
  EXPECT_GE(mcts.search(limits).playouts, 1);
}

TEST(Mcts, TakesAnImmediateWin) {
  tictactoe::State s;
  for (Action a : {0, 3, 1, 4}) s.apply(a);  // X to move, c1 wins
  SearchConfig config;
  Mcts<tictactoe::State, RolloutEvaluator> mcts(config, RolloutEvaluator{});
  mcts.set_root(s);
  EXPECT_EQ(mcts.search(2000).best_action(), 2);
}

}  // namespace
}  // namespace arbor
