// The network behind the search: the batched evaluator gives exactly the
// net's masked softmax and value, from any number of threads, and a PUCT
// search driven by a net trained on tic-tac-toe's exact values finds the
// optimal moves.
#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "core/rng.h"
#include "engine/batching_evaluator.h"
#include "engine/mcts.h"
#include "games/tictactoe.h"
#include "nn/inference.h"
#include "nn/loss.h"
#include "nn/training.h"
#include "tests/support/minimax.h"

namespace arbor {
namespace {

nn::NetConfig tictactoe_net() {
  nn::NetConfig c;
  c.input_planes = 3;
  c.height = c.width = 3;
  c.num_actions = 9;
  c.blocks = 2;
  c.channels = 16;
  c.value_hidden = 32;
  return c;
}

TEST(NetEvaluator, BatchedAnswersAreTheNetsOwnFromManyThreads) {
  Rng rng(8);
  nn::PolicyValueNet<float> net(tictactoe_net());
  net.init(rng);
  nn::InferenceNet direct(net, 1), batched(net, 8);
  auto queue = std::make_shared<BatchQueue<nn::InferenceNet>>(
      batched, BatchingConfig{8, std::chrono::microseconds(200), false});
  const auto positions = testing::reachable_positions(tictactoe::State{});
  std::vector<std::thread> threads;
  std::atomic<int> mismatches{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      BatchingEvaluator<tictactoe::State, nn::InferenceNet> eval(queue, false);
      Rng local(static_cast<std::uint64_t>(t));
      for (std::size_t k = static_cast<std::size_t>(t); k < positions.size(); k += 16) {
        ActionList actions;
        positions[k].legal_actions(actions);
        std::vector<float> priors(actions.size());
        const Returns r = eval.evaluate(positions[k], actions, priors, local);
        // Direct: the same net, one position, the mask applied by the caller.
        std::vector<float> planes(27), logits(9), want(actions.size());
        float v = 0;
        positions[k].encode(planes);
        static std::mutex direct_mutex;  // one InferenceNet per thread at a time
        {
          std::lock_guard lock(direct_mutex);
          direct.evaluate(planes.data(), 1, logits.data(), &v);
        }
        std::vector<int> legal(actions.begin(), actions.end());
        nn::masked_softmax(logits, legal, want);
        for (std::size_t i = 0; i < want.size(); ++i)
          if (std::abs(want[i] - priors[i]) > 1e-5f) ++mismatches;
        if (std::abs(r[positions[k].to_move()] - v) > 1e-5f) ++mismatches;
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(mismatches.load(), 0);
  const auto counts = queue->batches_of_size();
  long shared = 0;  // batches of more than one caller
  for (std::size_t n = 2; n < counts.size(); ++n) shared += counts[n];
  EXPECT_GT(shared, 0);
}

TEST(NetEvaluator, PuctWithATrainedNetPlaysOptimalTicTacToe) {
  const nn::NetConfig c = tictactoe_net();
  auto positions = testing::reachable_positions(tictactoe::State{});
  testing::Minimax<tictactoe::State> solver;
  nn::TrainingBatch all;
  all.resize(c, static_cast<int>(positions.size()), true);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    positions[i].encode(std::span<float>(all.inputs.data() + i * 27, 27));
    ActionList legal;
    positions[i].legal_actions(legal);
    std::fill_n(all.legal.begin() + static_cast<std::ptrdiff_t>(i * 9), 9, 0);
    for (Action a : legal) all.legal[i * 9 + a] = 1;
    const auto best = solver.optimal_actions(positions[i]);
    for (Action a : best) all.policy[i * 9 + a] = 1.0f / static_cast<float>(best.size());
    all.value[i] = solver.value(positions[i]);
  }
  Rng rng(12);
  nn::PolicyValueNet<float> net(c);
  net.init(rng);
  nn::OptimizerConfig oc;
  oc.kind = nn::OptimizerKind::kAdam;
  oc.lr.base = 3e-3;
  nn::Optimizer opt(oc, net);
  nn::TrainingBatch batch;
  batch.resize(c, 64, true);
  for (int step = 0; step < 800; ++step) {
    for (int i = 0; i < 64; ++i) {
      const auto k =
          static_cast<std::size_t>(rng.uniform(static_cast<std::uint32_t>(positions.size())));
      std::copy_n(all.inputs.begin() + static_cast<std::ptrdiff_t>(k * 27), 27,
                  batch.inputs.begin() + i * 27);
      std::copy_n(all.policy.begin() + static_cast<std::ptrdiff_t>(k * 9), 9,
                  batch.policy.begin() + i * 9);
      std::copy_n(all.legal.begin() + static_cast<std::ptrdiff_t>(k * 9), 9,
                  batch.legal.begin() + i * 9);
      batch.value[i] = all.value[k];
    }
    nn::train_step(net, opt, batch, 1e-4);
  }
  nn::InferenceNet inf(net, 8);
  auto queue = std::make_shared<BatchQueue<nn::InferenceNet>>(
      inf, BatchingConfig{8, std::chrono::microseconds(200), true});
  SearchConfig config;
  config.rule = SelectionRule::kPuct;
  config.threads = 2;
  config.seed = 5;
  using Eval = BatchingEvaluator<tictactoe::State, nn::InferenceNet>;
  Mcts<tictactoe::State, Eval> mcts(config,
                                    Eval(queue, true, std::make_shared<EvalCache>(1 << 14)));
  int right = 0, total = 0;
  for (std::size_t k = 0; k < positions.size(); k += 23) {
    const auto best = solver.optimal_actions(positions[k]);
    mcts.set_root(positions[k]);
    const SearchSummary s = mcts.search(200);
    right += std::find(best.begin(), best.end(), s.best_action()) != best.end();
    ++total;
  }
  EXPECT_GE(right, total * 97 / 100) << right << " of " << total;
}

}  // namespace
}  // namespace arbor
