// Two-player normal-form games and their repetition as a parallel
// multi-agent environment. The payoffs are the textbook ones: the
// prisoner's dilemma with Axelrod's T = 5, R = 3, P = 1, S = 0; matching
// pennies and rock-paper-scissors, zero-sum with value 0.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rl/multi_agent.h"

namespace arbor::rl {

struct MatrixGame {
  std::string name;
  int rows = 0, cols = 0;
  // Row-major: payoff[r * cols + c] when the row player plays r and the
  // column player c.
  std::vector<double> row_payoff, col_payoff;
  double row(int r, int c) const { return row_payoff[static_cast<std::size_t>(r * cols + c)]; }
  double col(int r, int c) const { return col_payoff[static_cast<std::size_t>(r * cols + c)]; }
};

MatrixGame prisoners_dilemma();  // actions: 0 cooperate, 1 defect
MatrixGame matching_pennies();   // the row player wins on a match
MatrixGame rock_paper_scissors();

// Each player's gain from switching to a best response, summed (0 exactly
// at a Nash equilibrium); x and y are the players' mixed strategies.
double nash_conv(const MatrixGame& game, const std::vector<double>& x,
                 const std::vector<double>& y);

// The game played `rounds` times. Each agent observes the other's last
// action (Discrete(n + 1), n before the first round); rewards are the
// round's payoffs; the episode is truncated after the last round.
class RepeatedMatrixGame : public ParallelEnv<Discrete, Discrete> {
 public:
  RepeatedMatrixGame(MatrixGame game, int rounds);
  int num_agents() const override { return 2; }
  std::string agent_name(int agent) const override { return agent == 0 ? "row" : "column"; }
  std::pair<std::vector<std::int64_t>, std::vector<Info>> reset(
      std::optional<std::uint64_t> seed = std::nullopt) override;
  ParallelStep<std::int64_t> step(const std::vector<std::int64_t>& actions) override;
  const Discrete& observation_space(int agent) const override { return observations_[agent]; }
  const Discrete& action_space(int agent) const override { return actions_[agent]; }
  const MatrixGame& game() const { return game_; }

 private:
  MatrixGame game_;
  int rounds_, round_ = 0;
  Discrete observations_[2], actions_[2];
  EpisodeGuard guard_;
};

}  // namespace arbor::rl
