#include "selfplay/trainer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/rollout.h"
#include "games/tictactoe.h"

namespace arbor {
namespace {

// The value for the player to move when both sides play uniformly at
// random to the end, by brute force over the game tree.
double random_play_value(const tictactoe::State& s) {
  if (s.is_terminal()) return s.returns()[static_cast<std::size_t>(s.to_move())];
  ActionList moves;
  s.legal_actions(moves);
  double sum = 0;
  for (Action a : moves) {
    tictactoe::State next = s;
    next.apply(a);
    sum -= random_play_value(next);
  }
  return sum / static_cast<double>(moves.size());
}

TEST(RolloutValueMse, MatchesTheExactValueOfRandomPlay) {
  // Random play favours the first player (about +0.30 on the empty board),
  // so the mover's view matters: the wrong one gives (mu + z)^2.
  const tictactoe::State start;
  std::vector<selfplay::StoredSample> samples(2);
  samples[0].id = 1;
  samples[0].z = -1.0f;
  samples[1].id = 2;
  samples[1].moves = {4, 0};  // X in the centre, O in a corner; X to move
  samples[1].z = 1.0f;
  // A mean m of K results in [-1, 1] with mean mu and variance var has
  // E[(m - z)^2] = (mu - z)^2 + var / K; var <= 1 - mu^2.
  const int k = 20000;
  double expected = 0, slack = 0;
  for (const auto& sample : samples) {
    const double mu = random_play_value(selfplay::replay(start, sample.moves));
    EXPECT_GT(std::abs(mu), 0.25);
    expected += (mu - sample.z) * (mu - sample.z);
    slack += (1 - mu * mu) / k;
  }
  expected /= 2;
  const double mse = selfplay::rollout_value_mse(start, samples, RandomRollout{}, k, 7);
  EXPECT_GT(mse, expected - 0.05);
  EXPECT_LT(mse, expected + slack + 0.05);
  // Seeded per position: the same figure again, and in any order.
  EXPECT_EQ(selfplay::rollout_value_mse(start, samples, RandomRollout{}, k, 7), mse);
  const std::vector<selfplay::StoredSample> reversed = {samples[1], samples[0]};
  EXPECT_DOUBLE_EQ(selfplay::rollout_value_mse(start, reversed, RandomRollout{}, k, 7), mse);
  EXPECT_EQ(selfplay::rollout_value_mse(start, {}, RandomRollout{}, k, 7), 0.0);
}

}  // namespace
}  // namespace arbor
