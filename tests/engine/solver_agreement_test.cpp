// Search against exact truth: on positions where the solver says exactly one
// move keeps the game-theoretic value, the search must pick that move.
#include <gtest/gtest.h>

#include "engine/mcts.h"
#include "games/nim.h"
#include "games/tictactoe.h"
#include "tests/support/minimax.h"

namespace arbor {
namespace {

struct Case {
  tictactoe::State state;
  Action best;
};

// Every reachable tic-tac-toe position with a unique optimal move.
std::vector<Case> unique_best_positions() {
  testing::Minimax<tictactoe::State> solver;
  std::vector<Case> out;
  for (const auto& s : testing::reachable_positions(tictactoe::State{})) {
    const auto best = solver.optimal_actions(s);
    if (best.size() == 1) out.push_back({s, best[0]});
  }
  return out;
}

template <class E>
int count_misses(const std::vector<Case>& cases, SearchConfig config, int playouts, E eval,
                 std::size_t stride) {
  int misses = 0;
  Mcts<tictactoe::State, E> mcts(config, eval);
  for (std::size_t i = 0; i < cases.size(); i += stride) {
    mcts.set_root(cases[i].state);
    const Action chosen = mcts.search(playouts).best_action();
    if (chosen != cases[i].best) {
      ++misses;
      ADD_FAILURE() << "expected " << cases[i].state.action_to_string(cases[i].best) << " got "
                    << cases[i].state.action_to_string(chosen) << " in\n"
                    << cases[i].state.to_string();
    }
  }
  return misses;
}

TEST(SolverAgreement, TheMctsSolverProvesWhatBruteForceSays) {
  // Position by position: every decisive tic-tac-toe position is proven
  // with its exact value, and no drawn one is "proven" either way (the
  // solver proves only wins and losses).
  testing::Minimax<tictactoe::State> truth;
  SearchConfig config;
  config.seed = 13;
  config.max_memory = 64 << 20;
  Mcts<tictactoe::State, RolloutEvaluator> mcts(config, RolloutEvaluator{});
  const auto positions = testing::reachable_positions(tictactoe::State{});
#ifdef NDEBUG
  const std::size_t stride = 1;
#else
  const std::size_t stride = 7;
#endif
  int decisive = 0, drawn = 0;
  for (std::size_t i = 0; i < positions.size(); i += stride) {
    const auto& s = positions[i];
    const int value = static_cast<int>(truth.value(s));
    mcts.set_root(s);
    SearchLimits limits;
    limits.playouts = 20000;
    limits.stop_when_proven = true;
    const SearchSummary r = mcts.search(limits);
    EXPECT_EQ(r.root_proven, value) << "minimax value " << value << " in\n" << s.to_string();
    ++(value == 0 ? drawn : decisive);
  }
  // Both kinds are there to be checked.
  EXPECT_GT(decisive, 0);
  EXPECT_GT(drawn, 0);
}

TEST(SolverAgreement, UctWith20kPlayoutsFindsTheOnlyGoodMove) {
  const auto cases = unique_best_positions();
  SearchConfig config;
  config.seed = 11;
  config.max_memory = 64 << 20;
  // Every 5th case keeps the sanitizer build quick; all cases run in Release.
#ifdef NDEBUG
  const std::size_t stride = 1;
#else
  const std::size_t stride = 5;
#endif
  EXPECT_EQ(count_misses(cases, config, 20000, RolloutEvaluator{}, stride), 0);
}

TEST(SolverAgreement, PuctWithUniformEvaluatorFindsTheOnlyGoodMove) {
  const auto cases = unique_best_positions();
  SearchConfig config;
  config.rule = SelectionRule::kPuct;
  config.expand_visits = 0;
  config.seed = 12;
  config.max_memory = 64 << 20;
  EXPECT_EQ(count_misses(cases, config, 20000, UniformEvaluator{}, 5), 0);
}

TEST(SolverAgreement, UctPlaysTheNimWinningMove) {
  // 2-3-4 lasts up to 9 plies. (From 3-4-5, plain UCT misses the two deepest
  // positions at 20k and 100k playouts and needs about 200k.)
  testing::Minimax<nim::State> solver;
  SearchConfig config;
  config.seed = 5;
  Mcts<nim::State, RolloutEvaluator> mcts(config, RolloutEvaluator{});
  int checked = 0;
  for (const auto& s : testing::reachable_positions(nim::State{2, 3, 4})) {
    const auto best = solver.optimal_actions(s);
    if (best.size() != 1 || solver.value(s) <= 0) continue;
    mcts.set_root(s);
    const Action chosen = mcts.search(20000).best_action();
    EXPECT_EQ(chosen, best[0]) << s.to_string();
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

}  // namespace
}  // namespace arbor
