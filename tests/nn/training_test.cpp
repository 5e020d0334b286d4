// Training end to end: the net learns tic-tac-toe's exact minimax targets;
// folding BatchNorm for inference changes nothing; the same seed trains the
// same weights; a head whose loss is off is left alone; the learning-rate
// schedules have their defined shapes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/rng.h"
#include "games/tictactoe.h"
#include "nn/inference.h"
#include "nn/training.h"
#include "tests/support/minimax.h"
#include "tests/support/naive_net.h"

namespace arbor::nn {
namespace {

struct Dataset {
  NetConfig config;
  TrainingBatch all;
  std::vector<std::vector<Action>> optimal;
  double entropy = 0;  // mean entropy of the policy targets: the floor of the policy loss
};

Dataset tictactoe_dataset(int count) {
  Dataset d;
  d.config.input_planes = 3;
  d.config.height = d.config.width = 3;
  d.config.num_actions = 9;
  d.config.blocks = 2;
  d.config.channels = 16;
  d.config.value_hidden = 32;
  auto positions = testing::reachable_positions(tictactoe::State());
  Rng rng(2024);
  std::shuffle(positions.begin(), positions.end(), rng);
  positions.resize(static_cast<std::size_t>(count));
  testing::Minimax<tictactoe::State> solver;
  d.all.resize(d.config, count, true);
  for (int i = 0; i < count; ++i) {
    const tictactoe::State& s = positions[static_cast<std::size_t>(i)];
    s.encode(std::span<float>(d.all.inputs.data() + i * 27, 27));
    ActionList legal;
    s.legal_actions(legal);
    for (int a = 0; a < 9; ++a) d.all.legal[i * 9 + a] = 0;
    for (Action a : legal) d.all.legal[i * 9 + a] = 1;
    const auto best = solver.optimal_actions(s);
    for (Action a : best) d.all.policy[i * 9 + a] = 1.0f / static_cast<float>(best.size());
    d.entropy += std::log(static_cast<double>(best.size())) / count;
    d.all.value[i] = solver.value(s);
    d.optimal.push_back(best);
  }
  return d;
}

TrainingBatch sample(const TrainingBatch& all, const NetConfig& c, int n, Rng& rng) {
  TrainingBatch b;
  b.resize(c, n, true);
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(rng.uniform(static_cast<std::uint32_t>(all.size)));
    std::copy_n(all.inputs.begin() + k * 27, 27, b.inputs.begin() + i * 27);
    std::copy_n(all.policy.begin() + k * 9, 9, b.policy.begin() + i * 9);
    std::copy_n(all.legal.begin() + k * 9, 9, b.legal.begin() + i * 9);
    b.value[i] = all.value[k];
  }
  return b;
}

TEST(Training, LearnsTicTacToeMinimaxTargets) {
  const Dataset d = tictactoe_dataset(300);
  Rng rng(1);
  PolicyValueNet<float> net(d.config);
  net.init(rng);
  OptimizerConfig oc;
  oc.kind = OptimizerKind::kAdam;
  oc.lr.base = 3e-3;
  oc.lr.kind = LrSchedule::Kind::kCosine;
  oc.lr.total_steps = 1500;
  oc.lr.min_lr = 1e-4;
  Optimizer opt(oc, net);
  const LossTerms before = evaluate_loss(net, d.all, 1e-4);
  for (int step = 0; step < 1500; ++step)
    train_step(net, opt, sample(d.all, d.config, 64, rng), 1e-4);
  const LossTerms after = evaluate_loss(net, d.all, 1e-4);
  EXPECT_LT(after.policy - d.entropy, 0.15) << "before " << before.policy << " floor " << d.entropy;
  EXPECT_LT(after.value, 0.05) << "before " << before.value;

  // The greedy move is an optimal one almost everywhere.
  InferenceNet inf(net, 300);
  std::vector<float> logits(300 * 9), values(300);
  inf.evaluate(d.all.inputs.data(), 300, logits.data(), values.data());
  int right = 0;
  for (int i = 0; i < 300; ++i) {
    int best = -1;
    for (int a = 0; a < 9; ++a)
      if (d.all.legal[i * 9 + a] && (best < 0 || logits[i * 9 + a] > logits[i * 9 + best]))
        best = a;
    right += std::find(d.optimal[i].begin(), d.optimal[i].end(), best) != d.optimal[i].end();
  }
  EXPECT_GE(right, 290);
  std::printf(
      "policy loss %.4f (floor %.4f, before %.4f), value loss %.4f (before %.4f), greedy optimal "
      "%d/300\n",
      after.policy, d.entropy, before.policy, after.value, before.value, right);
}

NetConfig go_like(int size, int planes) {
  NetConfig c;
  c.input_planes = planes;
  c.height = c.width = size;
  c.num_actions = size * size + 1;
  c.blocks = 2;
  c.channels = 32;
  return c;
}

TEST(Training, FoldedInferenceMatchesTrainingNetInEvalMode) {
  for (const int size : {9, 19, 6}) {
    NetConfig c = go_like(size, 17);
    c.global_pool_every = size == 9 ? 2 : size == 6 ? 1 : 0;  // with and without pooling blocks
    Rng rng(static_cast<std::uint64_t>(size));
    PolicyValueNet<float> net(c);
    net.init(rng);
    Optimizer opt(OptimizerConfig{}, net);
    TrainingBatch b;
    b.resize(c, 16, false);
    for (float& v : b.inputs) v = static_cast<float>(rng.uniform(2));
    for (int s = 0; s < 16; ++s) {
      b.policy[static_cast<std::size_t>(s) * c.num_actions] = 1;
      b.value[s] = 1;
    }
    for (int i = 0; i < 5; ++i) train_step(net, opt, b, 1e-4);  // running statistics move
    std::vector<float> ref_logits(16 * static_cast<std::size_t>(c.num_actions)), ref_values(16);
    net.forward(b.inputs, 16, ref_logits, ref_values, false);
    InferenceNet inf(net, 5);  // 16 positions: chunks of 5, 5, 5, 1
    std::vector<float> logits(ref_logits.size()), values(16);
    inf.evaluate(b.inputs.data(), 16, logits.data(), values.data());
    for (std::size_t i = 0; i < logits.size(); ++i)
      ASSERT_NEAR(logits[i], ref_logits[i], 1e-4) << size;
    for (int s = 0; s < 16; ++s) ASSERT_NEAR(values[s], ref_values[s], 1e-4);
    // And both against the direct-loop reference.
    const std::vector<double> din(b.inputs.begin(), b.inputs.begin() + 2 * c.input_size());
    const auto [naive_logits, naive_values] = testing::naive_forward(net, din, 2);
    for (std::size_t i = 0; i < naive_logits.size(); ++i)
      ASSERT_NEAR(logits[i], naive_logits[i], 1e-4);
    for (int s = 0; s < 2; ++s) ASSERT_NEAR(values[s], naive_values[s], 1e-4);
  }
}

TEST(Training, SameSeedSameWeights) {
  const Dataset d = tictactoe_dataset(64);
  auto train = [&] {
    Rng rng(77);
    PolicyValueNet<float> net(d.config);
    net.init(rng);
    Optimizer opt(OptimizerConfig{}, net);
    for (int i = 0; i < 20; ++i) train_step(net, opt, sample(d.all, d.config, 16, rng), 1e-4);
    return net.tensors();
  };
  const auto a = train(), b = train();
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].value, b[i].value) << a[i].name;
}

TEST(Training, GradientClippingBoundsTheStep) {
  const Dataset d = tictactoe_dataset(32);
  Rng rng(5);
  PolicyValueNet<float> net(d.config);
  net.init(rng);
  OptimizerConfig oc;
  oc.momentum = 0;
  oc.lr.base = 1.0;
  oc.clip_norm = 1e-3;
  Optimizer opt(oc, net);
  const auto before = net.tensors();
  const StepReport r = train_step(net, opt, d.all, 0);
  EXPECT_GT(r.grad_norm, 1e-3);
  double moved = 0;
  for (std::size_t i = 0; i < before.size(); ++i)
    if (before[i].trainable())
      for (std::size_t k = 0; k < before[i].size(); ++k) {
        const double dlt = net.tensors()[i].value[k] - before[i].value[k];
        moved += dlt * dlt;
      }
  EXPECT_NEAR(std::sqrt(moved), 1e-3, 1e-5);  // lr 1 x the clipped norm
}

bool in_head(const Tensor<float>& t, const std::string& prefix) {
  return t.name.starts_with(prefix);
}

// A supervised policy trains with value weight 0, a value net with policy
// weight 0: the head whose loss is off keeps its weights bit for bit, its
// BatchNorm's running statistics too, under Adam with an L2 term, Adam with
// decoupled decay and SGD with momentum. Left to the L2 term under Adam, the
// value head of the 9x9 SL policy in models/ had fallen below 1e-14 after its
// 4,000 steps.
TEST(Training, AHeadWhoseLossIsOffKeepsItsWeightsExactly) {
  const Dataset d = tictactoe_dataset(64);
  struct Setting {
    OptimizerKind kind;
    double l2, weight_decay;
  };
  for (const Setting& setting :
       {Setting{OptimizerKind::kAdam, 1e-4, 0}, Setting{OptimizerKind::kAdam, 0, 0.01},
        Setting{OptimizerKind::kSgd, 1e-4, 0}})
    for (const std::string off : {"value.", "policy."}) {
      SCOPED_TRACE(off + (setting.kind == OptimizerKind::kAdam ? " adam" : " sgd"));
      Rng rng(11);
      PolicyValueNet<float> net(d.config);
      net.init(rng);
      OptimizerConfig oc;
      oc.kind = setting.kind;
      oc.lr.base = 1e-2;
      oc.weight_decay = setting.weight_decay;
      Optimizer opt(oc, net);
      const auto before = net.tensors();
      for (int step = 0; step < 200; ++step) {
        TrainingBatch b = sample(d.all, d.config, 16, rng);
        (off == "value." ? b.value_weight : b.policy_weight) = 0;
        train_step(net, opt, b, setting.l2);
      }
      int frozen = 0, moved = 0;
      for (std::size_t i = 0; i < before.size(); ++i) {
        const Tensor<float>& t = net.tensors()[i];
        if (in_head(t, off)) {
          EXPECT_EQ(t.value, before[i].value) << t.name;
          ++frozen;
        } else if (t.trainable() && in_head(t, off == "value." ? "policy." : "value.")) {
          moved += t.value != before[i].value;
        }
      }
      EXPECT_EQ(frozen, off == "value." ? 9 : 7);  // a conv, a BatchNorm, the FC layers
      EXPECT_GE(moved, 4);                         // the other head learnt

      // Both weights on again: the frozen head learns with the rest.
      const auto kept = net.tensors();
      train_step(net, opt, sample(d.all, d.config, 16, rng), setting.l2);
      for (std::size_t i = 0; i < kept.size(); ++i) {
        if (in_head(kept[i], off) && kept[i].decay) {
          EXPECT_NE(net.tensors()[i].value, kept[i].value) << kept[i].name;
        }
      }
    }
}

// Why it matters: a value head of zero weights answers a constant, and no
// training revives it, since each of its layers' gradients carries the other
// layers' weights (only the output bias moves); value_head_collapsed() tells,
// and a head drawn afresh learns the targets. The SL policy's head, at 1e-14
// and below, did not learn again in 18 generations of the Zero loop.
TEST(Training, ACollapsedValueHeadCannotLearnUntilDrawnAfresh) {
  const Dataset d = tictactoe_dataset(300);
  double mean = 0, variance = 0;  // the best a constant can do is the variance
  for (int i = 0; i < d.all.size; ++i) mean += d.all.value[i] / d.all.size;
  for (int i = 0; i < d.all.size; ++i)
    variance += (d.all.value[i] - mean) * (d.all.value[i] - mean) / d.all.size;
  ASSERT_GT(variance, 0.3);

  Rng rng(3);
  PolicyValueNet<float> net(d.config);
  net.init(rng);
  EXPECT_FALSE(net.value_head_collapsed());
  for (float& w : net.tensor("value.fc2.weight").value) w *= 1e-20f;
  EXPECT_TRUE(net.value_head_collapsed());  // one layer this small is enough
  for (const char* name : {"value.conv.weight", "value.fc1.weight", "value.fc2.weight"})
    for (float& w : net.tensor(name).value) w = 0;
  net.weights_changed();
  EXPECT_TRUE(net.value_head_collapsed());

  OptimizerConfig oc;
  oc.kind = OptimizerKind::kAdam;
  oc.lr.base = 3e-3;
  const auto train = [&](int steps) {
    Optimizer opt(oc, net);
    for (int step = 0; step < steps; ++step)
      train_step(net, opt, sample(d.all, d.config, 64, rng), 1e-4);
    return evaluate_loss(net, d.all, 0).value;
  };
  const double stuck = train(400);
  EXPECT_GT(stuck, 0.95 * variance);
  EXPECT_TRUE(net.value_head_collapsed());

  net.reinit_value_head(rng);
  EXPECT_FALSE(net.value_head_collapsed());
  EXPECT_EQ(net.tensor("value.bn.var").value[0], 1.0f);
  EXPECT_EQ(net.tensor("value.fc2.bias").value[0], 0.0f);
  const double learnt = train(400);
  EXPECT_LT(learnt, 0.5 * variance);
  std::printf("value loss: constant's best %.4f, collapsed head %.4f, drawn afresh %.4f\n",
              variance, stuck, learnt);
}

Tensor<float> parameter(std::string name, std::vector<float> values, bool decay) {
  Tensor<float> t;
  t.name = std::move(name);
  t.shape = {static_cast<int>(values.size())};
  t.value.assign(values.begin(), values.end());
  t.grad.assign(values.size(), 0.0f);
  t.decay = decay;
  return t;
}

TEST(Optimizer, DecoupledWeightDecayShrinksOnlyDecayedTensorsBesideAdamsStep) {
  OptimizerConfig oc;
  oc.kind = OptimizerKind::kAdam;
  oc.lr.base = 0.01;
  oc.weight_decay = 0.1;
  std::vector<Tensor<float>> ts = {parameter("w", {2.0f, -0.5f}, true),
                                   parameter("b", {1.0f, 1.0f}, false)};
  Optimizer opt(oc, ts);
  ts[0].grad = {0.0f, 0.3f};
  ts[1].grad = {0.0f, 0.3f};
  opt.step(ts);
  // Adam's first step is lr * sign(g); the decay takes lr * 0.1 of the value.
  EXPECT_NEAR(ts[0].value[0], 2.0 * 0.999, 1e-6);
  EXPECT_NEAR(ts[0].value[1], -0.5 * 0.999 - 0.01, 1e-6);
  EXPECT_NEAR(ts[1].value[0], 1.0, 1e-7);  // not decayed
  EXPECT_NEAR(ts[1].value[1], 0.99, 1e-6);

  // With no gradient the decayed weight falls geometrically, by its size.
  ts = {parameter("w", {2.0f}, true)};
  Optimizer quiet(oc, ts);
  for (int i = 0; i < 100; ++i) quiet.step(ts);
  EXPECT_NEAR(ts[0].value[0], 2.0 * std::pow(0.999, 100), 1e-5);
}

TEST(Optimizer, AnL2TermUnderAdamMovesAWeightByTheRateWhateverItsCoefficient) {
  // Why weight decay is kept apart from Adam: the L2 gradient 2cw is
  // normalised, so a weight the data leave alone moves lr a step towards
  // zero even when c is tiny.
  OptimizerConfig oc;
  oc.kind = OptimizerKind::kAdam;
  oc.lr.base = 0.01;
  std::vector<Tensor<float>> ts = {parameter("w", {2.0f}, true)};
  Optimizer opt(oc, ts);
  for (int i = 0; i < 100; ++i) {
    ts[0].grad[0] = static_cast<float>(2 * 1e-6 * ts[0].value[0]);
    opt.step(ts);
  }
  // 100 steps of at most lr each; the same term under plain SGD would move
  // it by 4e-6.
  const double moved = 2.0 - ts[0].value[0];
  EXPECT_GT(moved, 0.5);
  EXPECT_LT(moved, 1.0 + 1e-4);
}

TEST(LrSchedule, ShapesAreAsDefined) {
  LrSchedule s;
  s.base = 0.1;
  EXPECT_DOUBLE_EQ(s.at(0), 0.1);
  s.kind = LrSchedule::Kind::kStep;
  s.step_every = 100;
  s.step_gamma = 0.5;
  EXPECT_DOUBLE_EQ(s.at(99), 0.1);
  EXPECT_DOUBLE_EQ(s.at(100), 0.05);
  EXPECT_DOUBLE_EQ(s.at(250), 0.025);
  s.kind = LrSchedule::Kind::kCosine;
  s.total_steps = 1000;
  s.min_lr = 0.0;
  s.warmup_steps = 10;
  EXPECT_DOUBLE_EQ(s.at(0), 0.01);  // warm-up: 1/10 of base
  EXPECT_DOUBLE_EQ(s.at(10), 0.1);
  EXPECT_NEAR(s.at(505), 0.05, 1e-12);
  EXPECT_NEAR(s.at(1000), 0.0, 1e-12);
  EXPECT_THROW(optimizer_kind("rmsprop"), NnError);
  EXPECT_THROW(schedule_kind("exponential"), NnError);
}

}  // namespace
}  // namespace arbor::nn
