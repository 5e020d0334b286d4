// Several threads on one tree: the counts still add up, no virtual loss is
// left behind, the memory cap holds, and the answers stay right.
#include <gtest/gtest.h>

#include "engine/mcts.h"
#include "games/go/state.h"
#include "games/tictactoe.h"
#include "tests/support/minimax.h"

namespace arbor {
namespace {

// Every playout stops at exactly one node (a leaf it evaluates, a terminal
// or proven node, or a node another thread was expanding), so the visits
// that stop at each node add up to the playouts run: an exact invariant
// whatever the threads did. Returns the number of expanded nodes.
template <class M>
int check_tree(const M& mcts, int playouts) {
  const NodeArena& arena = mcts.arena();
  long long stops = 0;
  int expanded = 0;
  for (std::uint32_t i = 0; i < arena.used(); ++i) {
    const Node& n = arena[i];
    EXPECT_EQ(n.virtual_loss.load(), 0) << "node " << i;
    long long below = 0;
    if (n.expanded()) {
      ++expanded;
      for (std::uint32_t k = 0; k < n.num_children; ++k) below += arena[n.first_child + k].visits();
    }
    EXPECT_LE(below, n.visits()) << "node " << i;
    stops += n.visits() - below;
  }
  EXPECT_EQ(stops, playouts);
  return expanded;
}

TEST(Threads, TwoThreadsOnGoKeepCountsAndLeaveNoVirtualLoss) {
  SearchConfig config;
  config.threads = 2;
  config.seed = 4;
  config.max_memory = 256 << 20;
  Mcts<go::State, RolloutEvaluator> mcts(config, RolloutEvaluator{});
  go::State s(9);
  mcts.set_root(s);
#ifdef NDEBUG
  constexpr int kPlayouts = 20000;
#else
  constexpr int kPlayouts = 3000;
#endif
  const auto summary = mcts.search(kPlayouts);
  EXPECT_EQ(summary.playouts, kPlayouts);
  EXPECT_EQ(mcts.root().visits(), kPlayouts);
  EXPECT_GT(check_tree(mcts, kPlayouts), kPlayouts / 100);  // a tree, not a star
}

TEST(Threads, TwoThreadsStillFindTheOnlyGoodTicTacToeMove) {
  testing::Minimax<tictactoe::State> minimax;
  SearchConfig config;
  config.threads = 2;
  config.seed = 9;
  config.max_memory = 64 << 20;
  Mcts<tictactoe::State, RolloutEvaluator> mcts(config, RolloutEvaluator{});
  int checked = 0;
  const auto positions = testing::reachable_positions(tictactoe::State{});
  for (std::size_t i = 0; i < positions.size(); i += 23) {
    const auto best = minimax.optimal_actions(positions[i]);
    if (best.size() != 1) continue;
    mcts.set_root(positions[i]);
    EXPECT_EQ(mcts.search(20000).best_action(), best[0]) << positions[i].to_string();
    check_tree(mcts, 20000);
    ++checked;
  }
  EXPECT_GT(checked, 15);
}

TEST(Threads, MemoryCapHoldsUnderTwoThreads) {
  SearchConfig config;
  config.threads = 2;
  config.max_memory = 5000 * sizeof(Node);
  Mcts<go::State, RolloutEvaluator> mcts(config, RolloutEvaluator{});
  mcts.set_root(go::State(9));
  const auto summary = mcts.search(4000);
  EXPECT_TRUE(summary.arena_full);
  EXPECT_LE(summary.nodes, 5000u);
  EXPECT_EQ(mcts.root().visits(), 4000);
}

TEST(Threads, StopFlagEndsTheSearch) {
  SearchConfig config;
  config.threads = 2;
  Mcts<go::State, RolloutEvaluator> mcts(config, RolloutEvaluator{});
  mcts.set_root(go::State(9));
  std::atomic<bool> stop{true};
  SearchLimits limits;
  limits.stop = &stop;
  // Only the one playout every search owes its root (so it has a move).
  EXPECT_EQ(mcts.search(limits).playouts, 1);
}

}  // namespace
}  // namespace arbor
