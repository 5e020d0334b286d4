// The search against theory and exact truth: UCB1's logarithmic regret on a
// bandit, the MCTS-solver against minimax.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/mcts.h"
#include "games/nim.h"
#include "games/tictactoe.h"
#include "tests/support/bandit_game.h"
#include "tests/support/minimax.h"

namespace arbor {
namespace {

using testing::BanditEvaluator;
using testing::BanditState;

std::vector<int> pulls_after(int n, std::uint64_t seed, const std::vector<double>& p) {
  SearchConfig config;
  config.expand_visits = std::numeric_limits<int>::max();  // the arms stay leaves
  config.solver = false;
  config.seed = seed;
  Mcts<BanditState, BanditEvaluator> mcts(config, BanditEvaluator{p});
  mcts.set_root(BanditState{});
  const auto s = mcts.search(n);
  std::vector<int> pulls(p.size());
  for (const auto& c : s.children) pulls[static_cast<std::size_t>(c.action)] = c.visits;
  return pulls;
}

TEST(SearchTheory, Ucb1SuboptimalPullsGrowLikeLogN) {
  // Auer, Cesa-Bianchi & Fischer (2002), Theorem 1: a suboptimal arm with
  // gap d is pulled at most 8 ln n / d^2 + 1 + pi^2 / 3 times in
  // expectation. Averaged over seeds, the count must stay under the bound
  // and grow far slower than n: from n = 2,000 to 20,000 (10x) the count of
  // the worst arm grows by about ln(20000) / ln(2000) = 1.3.
  const std::vector<double> p = {0.9, 0.6, 0.5, 0.2};
  constexpr int kSeeds = 8;
  std::vector<double> small(4, 0), large(4, 0);
  for (int s = 0; s < kSeeds; ++s) {
    const auto a = pulls_after(2000, 100 + static_cast<std::uint64_t>(s), p);
    const auto b = pulls_after(20000, 200 + static_cast<std::uint64_t>(s), p);
    for (int k = 0; k < 4; ++k)
      small[static_cast<std::size_t>(k)] += a[static_cast<std::size_t>(k)] / double(kSeeds);
    for (int k = 0; k < 4; ++k)
      large[static_cast<std::size_t>(k)] += b[static_cast<std::size_t>(k)] / double(kSeeds);
  }
  for (int k = 1; k < 4; ++k) {
    const double gap = p[0] - p[static_cast<std::size_t>(k)];
    const double bound = 8.0 * std::log(20000.0) / (gap * gap) + 1.0 + M_PI * M_PI / 3.0;
    EXPECT_LT(large[static_cast<std::size_t>(k)], bound) << "arm " << k;
    const double growth = large[static_cast<std::size_t>(k)] / small[static_cast<std::size_t>(k)];
    EXPECT_GT(growth, 1.0) << "arm " << k;
    EXPECT_LT(growth, 2.5) << "arm " << k << ": pulls grew like n, not like ln n";
  }
  EXPECT_GT(large[0], 20000 * 0.9);  // the best arm takes almost everything
  // Smaller gaps cost more pulls.
  EXPECT_GT(large[2], large[3]);
}

TEST(SearchTheory, SolverProvesTicTacToeWinsAndLosses) {
  testing::Minimax<tictactoe::State> minimax;
  int proven_wins = 0, proven_losses = 0;
  SearchConfig config;
  config.seed = 21;
  Mcts<tictactoe::State, RolloutEvaluator> mcts(config, RolloutEvaluator{});
  const auto positions = testing::reachable_positions(tictactoe::State{});
  for (std::size_t i = 0; i < positions.size(); i += 7) {
    const auto& s = positions[i];
    const float v = minimax.value(s);
    if (v == 0.0f) continue;
    mcts.set_root(s);
    SearchLimits limits;
    limits.playouts = 50000;
    const auto summary = mcts.search(limits);
    ASSERT_EQ(summary.root_proven, v > 0 ? 1 : -1) << s.to_string();
    if (v > 0) {
      const auto best = minimax.optimal_actions(s);
      EXPECT_NE(std::find(best.begin(), best.end(), summary.best_action()), best.end())
          << s.to_string();
      EXPECT_LT(summary.playouts, 50000);  // it stopped at the proof
      ++proven_wins;
    } else {
      ++proven_losses;
    }
  }
  EXPECT_GT(proven_wins, 50);
  EXPECT_GT(proven_losses, 20);
}

TEST(SearchTheory, SolverFindsTheDeepNimWins) {
  // From 3-4-5 itself (the deepest position) the solver finds the win at
  // 40k playouts for 10 seeds of 10; plain UCT for 2 of 10 at 40k and 8 of
  // 10 at 100k.
  testing::Minimax<nim::State> minimax;
  SearchConfig config;
  config.seed = 8;
  Mcts<nim::State, RolloutEvaluator> mcts(config, RolloutEvaluator{});
  int checked = 0;
  for (const auto& s : testing::reachable_positions(nim::State{3, 4, 5})) {
    if (minimax.value(s) <= 0) continue;
    mcts.set_root(s);
    const auto best = minimax.optimal_actions(s);
    const Action chosen = mcts.search(40000).best_action();
    EXPECT_NE(std::find(best.begin(), best.end(), chosen), best.end()) << s.to_string();
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace arbor
