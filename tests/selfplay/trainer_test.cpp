#include "selfplay/trainer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/rollout.h"
#include "games/go/state.h"
#include "games/symmetry.h"
#include "games/tictactoe.h"
#include "tests/support/process.h"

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

// A 5x5 game as a store keeps it: samples after each ply but the last.
selfplay::GameRecord go_game(const std::vector<int>& moves, float result) {
  selfplay::GameRecord g;
  g.moves = moves;
  g.result = result;
  for (int ply = 0; ply + 1 < static_cast<int>(moves.size()); ++ply) {
    selfplay::SampleRecord r;
    r.ply = ply;
    r.policy = {{moves[static_cast<std::size_t>(ply)], 1.0f}};
    r.to_move = ply % 2;
    r.z = (ply % 2 == 0 ? result : -result);
    g.samples.push_back(r);
  }
  return g;
}

TEST(AuxTargets, AreTheFinalCountOfGamesThatEndOnTheBoardInEachMoversView) {
  // Finished: Black A5, White E1, two passes. Both stones live and every
  // empty point reaches both: A5 Black's, E1 White's, the rest nobody's;
  // margin 1 - 1 - komi 7. Resigned: the same two moves, then White gave up.
  const go::State start(5);
  const int pass = 25;
  testing::TempDir dir;
  auto store = selfplay::open_store(dir.file("run.sqlite"));
  store->add_game(go_game({0, 24, pass, pass}, -1.0f));
  store->add_game(go_game({0, 24, 12}, 1.0f));
  std::vector<selfplay::StoredSample> finished, resigned;
  Rng rng(3);
  for (const selfplay::StoredSample& s : store->sample_window(1000, 400, rng))
    (s.moves.size() + s.later_moves.size() == 4 ? finished : resigned).push_back(s);
  ASSERT_GT(finished.size(), 50u);
  ASSERT_GT(resigned.size(), 50u);

  nn::NetConfig net;
  const PlaneShape shape = start.plane_shape();
  net.input_planes = shape.planes;
  net.height = net.width = 5;
  net.num_actions = start.num_actions();
  net.aux_heads = 1;
  nn::TrainingBatch plain, augmented;
  selfplay::fill_batch(start, finished, false, rng, plain, net);
  selfplay::fill_batch(start, finished, true, rng, augmented, net);
  int moved = 0;
  for (std::size_t i = 0; i < finished.size(); ++i) {
    const int mover = static_cast<int>(finished[i].moves.size() % 2);
    std::vector<float> expected(25, 0.0f);
    expected[0] = mover == 0 ? 1.0f : -1.0f;
    expected[24] = -expected[0];
    const std::vector<float> got(
        plain.ownership.begin() + static_cast<std::ptrdiff_t>(i * 25),
        plain.ownership.begin() + static_cast<std::ptrdiff_t>(i * 25 + 25));
    EXPECT_EQ(got, expected) << "sample at ply " << finished[i].moves.size();
    EXPECT_FLOAT_EQ(plain.score[i], (mover == 0 ? -7.0f : 7.0f) / 25.0f);
    EXPECT_EQ(plain.aux_mask[i], 1.0f);
    // Augmented: the ownership moves with the symmetry the planes moved by.
    const auto in = static_cast<std::size_t>(shape.size());
    const std::vector<float> planes(
        plain.inputs.begin() + static_cast<std::ptrdiff_t>(i * in),
        plain.inputs.begin() + static_cast<std::ptrdiff_t>(i * in + in));
    const std::vector<float> target(
        augmented.inputs.begin() + static_cast<std::ptrdiff_t>(i * in),
        augmented.inputs.begin() + static_cast<std::ptrdiff_t>(i * in + in));
    // A symmetry that moves the planes so moves the ownership so too (on
    // the empty board every symmetry moves the planes alike; after A5 two
    // do, and they move the ownership alike).
    const std::vector<float> got_moved(
        augmented.ownership.begin() + static_cast<std::ptrdiff_t>(i * 25),
        augmented.ownership.begin() + static_cast<std::ptrdiff_t>(i * 25 + 25));
    std::vector<float> out(in), own(25);
    bool consistent = false;
    for (int sym = 0; sym < kDihedralCount && !consistent; ++sym) {
      transform_planes(shape, sym, planes, out);
      if (out != target) continue;
      transform_planes(PlaneShape{1, 5, 5}, sym, expected, own);
      consistent = got_moved == own;
    }
    EXPECT_TRUE(consistent) << "sample at ply " << finished[i].moves.size();
    moved += got_moved != expected;
  }
  EXPECT_GT(moved, 0);
  nn::TrainingBatch none;
  selfplay::fill_batch(start, resigned, true, rng, none, net);
  for (float m : none.aux_mask) EXPECT_EQ(m, 0.0f);
}

TEST(ValueTarget, MixesTheOutcomeWithTheSearchsValueByItsShare) {
  // Two 5x5 positions: a loss that the search valued at +0.5, a win that
  // it valued at -0.25.
  const go::State start(5);
  std::vector<selfplay::StoredSample> samples(2);
  samples[0].moves = {};
  samples[0].later_moves = {0, 24};
  samples[0].policy = {{0, 1.0f}};
  samples[0].z = -1.0f;
  samples[0].root_value = 0.5f;
  samples[1].moves = {0};
  samples[1].later_moves = {24};
  samples[1].policy = {{24, 1.0f}};
  samples[1].z = 1.0f;
  samples[1].root_value = -0.25f;
  nn::NetConfig net;
  net.input_planes = start.plane_shape().planes;
  net.height = net.width = 5;
  net.num_actions = start.num_actions();
  Rng rng(1);
  for (const float w : {0.0f, 0.25f, 1.0f}) {
    nn::TrainingBatch batch;
    selfplay::fill_batch(start, samples, false, rng, batch, net, w);
    EXPECT_FLOAT_EQ(batch.value[0], -1.0f + w * 1.5f) << w;
    EXPECT_FLOAT_EQ(batch.value[1], 1.0f - w * 1.25f) << w;
  }
}

}  // namespace
}  // namespace arbor
