#include "rl/envs/matrix_games.h"

#include <algorithm>
#include <stdexcept>

namespace arbor::rl {

MatrixGame prisoners_dilemma() { return {"prisoner's dilemma", 2, 2, {3, 0, 5, 1}, {3, 5, 0, 1}}; }

MatrixGame matching_pennies() { return {"matching pennies", 2, 2, {1, -1, -1, 1}, {-1, 1, 1, -1}}; }

MatrixGame rock_paper_scissors() {
  // 0 rock, 1 paper, 2 scissors.
  const std::vector<double> a = {0, -1, 1, 1, 0, -1, -1, 1, 0};
  std::vector<double> b(a.size());
  std::transform(a.begin(), a.end(), b.begin(), [](double v) { return -v; });
  return {"rock-paper-scissors", 3, 3, a, b};
}

double nash_conv(const MatrixGame& g, const std::vector<double>& x, const std::vector<double>& y) {
  if (static_cast<int>(x.size()) != g.rows || static_cast<int>(y.size()) != g.cols)
    throw std::invalid_argument("nash_conv: strategies do not fit the " + g.name + " matrix");
  double value_row = 0, value_col = 0, best_row = -1e300, best_col = -1e300;
  for (int r = 0; r < g.rows; ++r) {
    double against_y = 0;
    for (int c = 0; c < g.cols; ++c) {
      against_y += y[c] * g.row(r, c);
      value_row += x[r] * y[c] * g.row(r, c);
      value_col += x[r] * y[c] * g.col(r, c);
    }
    best_row = std::max(best_row, against_y);
  }
  for (int c = 0; c < g.cols; ++c) {
    double against_x = 0;
    for (int r = 0; r < g.rows; ++r) against_x += x[r] * g.col(r, c);
    best_col = std::max(best_col, against_x);
  }
  return (best_row - value_row) + (best_col - value_col);
}

RepeatedMatrixGame::RepeatedMatrixGame(MatrixGame game, int rounds)
    : game_(std::move(game)),
      rounds_(rounds),
      observations_{Discrete(game_.cols + 1), Discrete(game_.rows + 1)},
      actions_{Discrete(game_.rows), Discrete(game_.cols)} {
  if (rounds < 1) throw std::invalid_argument("RepeatedMatrixGame: rounds must be at least 1");
}

std::pair<std::vector<std::int64_t>, std::vector<Info>> RepeatedMatrixGame::reset(
    std::optional<std::uint64_t>) {
  round_ = 0;
  guard_.started();
  return {{game_.cols, game_.rows}, {{}, {}}};
}

ParallelStep<std::int64_t> RepeatedMatrixGame::step(const std::vector<std::int64_t>& actions) {
  if (actions.size() != 2)
    throw SpaceError(game_.name + ": one action for each of the 2 agents, got " +
                     std::to_string(actions.size()));
  check_action(actions_[0], actions[0]);
  check_action(actions_[1], actions[1]);
  guard_.check();
  const int r = static_cast<int>(actions[0]), c = static_cast<int>(actions[1]);
  const bool last = ++round_ >= rounds_;
  guard_.ended(last);
  ParallelStep<std::int64_t> s;
  s.observations = {c, r};
  s.rewards = {game_.row(r, c), game_.col(r, c)};
  s.terminations = {0, 0};
  s.truncations = {last, last};
  s.infos = {{}, {}};
  return s;
}

}  // namespace arbor::rl
