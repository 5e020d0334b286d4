// Federated averaging against exact truth: one local SGD step on each
// client, averaged by sample counts, is one central SGD step on all the
// clients' samples (the gradient of a mean is the mean of the gradients);
// a federated DQN run is the same for a seed whatever the thread count;
// CartPole's physics as the clients vary it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "nn/optimizer.h"
#include "rl/agents/fedavg.h"
#include "rl/envs/classic_control.h"
#include "rl/experiment_helpers.h"

namespace arbor::rl {
namespace {

// One SGD step (no momentum) of 0.5 * mean squared error on the rows of x.
void sgd_step(nn::Mlp<float>& net, const std::vector<float>& x, const std::vector<float>& y,
              int rows) {
  const int out = net.config().outputs;
  std::vector<float> pred(static_cast<std::size_t>(rows * out)), dy(pred.size());
  net.zero_grad();
  net.forward(x, rows, pred);
  for (std::size_t i = 0; i < pred.size(); ++i) dy[i] = (pred[i] - y[i]) / static_cast<float>(rows);
  net.backward(dy);
  nn::OptimizerConfig c;
  c.kind = nn::OptimizerKind::kSgd;
  c.momentum = 0;
  c.lr.base = 0.1;
  nn::Optimizer opt(c, net.tensors());
  opt.step(net.tensors());
}

TEST(FedAvg, OneLocalStepAveragedBySamplesIsOneCentralStepOnAllSamples) {
  const nn::MlpConfig config{3, {8}, 2, nn::Activation::kTanh, nn::Activation::kLinear};
  nn::Mlp<float> start(config);
  Rng rng(5);
  start.init(rng);
  const int sizes[] = {2, 4, 6};  // unequal: the weights matter
  std::vector<std::vector<float>> xs, ys;
  std::vector<float> all_x, all_y;
  for (int n : sizes) {
    std::vector<float> x(static_cast<std::size_t>(3 * n)), y(static_cast<std::size_t>(2 * n));
    for (float& v : x) v = static_cast<float>(rng.uniform_double() * 2 - 1);
    for (float& v : y) v = static_cast<float>(rng.uniform_double() * 2 - 1);
    all_x.insert(all_x.end(), x.begin(), x.end());
    all_y.insert(all_y.end(), y.begin(), y.end());
    xs.push_back(x);
    ys.push_back(y);
  }
  std::vector<std::unique_ptr<nn::Mlp<float>>> clients;
  std::vector<const nn::Mlp<float>*> nets;
  std::vector<double> weights;
  for (std::size_t k = 0; k < 3; ++k) {
    clients.push_back(std::make_unique<nn::Mlp<float>>(config));
    clients[k]->copy_weights_from(start);
    sgd_step(*clients[k], xs[k], ys[k], sizes[k]);
    nets.push_back(clients[k].get());
    weights.push_back(sizes[k]);
  }
  nn::Mlp<float> averaged(config);
  federated_average(nets, weights, averaged);
  nn::Mlp<float> central(config);
  central.copy_weights_from(start);
  sgd_step(central, all_x, all_y, 12);
  double largest_move = 0;
  for (std::size_t t = 0; t < central.tensors().size(); ++t)
    for (std::size_t j = 0; j < central.tensors()[t].value.size(); ++j) {
      EXPECT_NEAR(averaged.tensors()[t].value[j], central.tensors()[t].value[j], 2e-7);
      largest_move = std::max<double>(
          largest_move, std::abs(central.tensors()[t].value[j] - start.tensors()[t].value[j]));
    }
  EXPECT_GT(largest_move, 1e-3);  // the step moved the weights: the check has teeth
  // Equal weights would not do: the clients' batches differ in size.
  nn::Mlp<float> equal(config);
  federated_average(nets, std::vector<double>{1, 1, 1}, equal);
  double gap = 0;
  for (std::size_t t = 0; t < central.tensors().size(); ++t)
    for (std::size_t j = 0; j < central.tensors()[t].value.size(); ++j)
      gap = std::max<double>(gap,
                             std::abs(equal.tensors()[t].value[j] - central.tensors()[t].value[j]));
  EXPECT_GT(gap, 1e-5);
  EXPECT_THROW(federated_average(nets, std::vector<double>{1, 0, 1}, equal), std::invalid_argument);
  nn::Mlp<float> other({3, {4}, 2, nn::Activation::kTanh, nn::Activation::kLinear});
  EXPECT_THROW(federated_average(nets, weights, other), std::invalid_argument);
}

// Small federated runs: three CartPoles, 3 rounds of 200 steps.
FedAvgConfig small_config() {
  FedAvgConfig c;
  c.dqn.hidden = {16};
  c.dqn.learning_starts = 100;
  c.dqn.train_freq = 4;
  c.dqn.gradient_steps = 1;
  c.dqn.buffer = 1000;
  c.local_steps = 200;
  c.rounds = 3;
  return c;
}

std::vector<EnvMaker<DiscreteControlEnv>> three_poles() {
  std::vector<EnvMaker<DiscreteControlEnv>> clients;
  for (double length : {0.4, 0.6, 0.8})
    clients.push_back([length] {
      return std::make_unique<TimeLimit<CartPole>>(make_cartpole({1.0, 0.1, length}));
    });
  return clients;
}

TEST(FedAvg, AFederatedDqnRunIsTheSameForASeedOnOneThreadOrTwo) {
  FedAvgConfig c = small_config();
  const auto clients = three_poles();
  c.threads = 1;
  const FedAvgResult one = fedavg_dqn(c, clients, 3);
  c.threads = 2;
  const FedAvgResult two = fedavg_dqn(c, clients, 3);
  EXPECT_EQ(one.rounds, 3);
  ASSERT_EQ(one.client_steps.size(), 3u);
  for (long steps : one.client_steps) EXPECT_GE(steps, 600);
  EXPECT_EQ(one.client_steps, two.client_steps);
  for (std::size_t t = 0; t < one.global->tensors().size(); ++t)
    EXPECT_EQ(one.global->tensors()[t].value, two.global->tensors()[t].value);
  auto env = clients[0]();
  const Evaluation ev = evaluate_q_net(*one.global, *env, 3, 11);
  EXPECT_EQ(ev.returns.size(), 3u);
  EXPECT_GE(ev.mean, 1.0);
}

TEST(FedAvg, ClientsAsProcessesGiveTheRunOfClientsAsThreads) {
  FedAvgConfig c = small_config();
  const auto clients = three_poles();
  c.threads = 2;
  const FedAvgResult threads = fedavg_dqn(c, clients, 5);
  c.transport = ClientTransport::kProcesses;
  std::vector<std::vector<float>> seen;
  const FedAvgResult processes = fedavg_dqn(c, clients, 5, [&](int, const nn::Mlp<float>& q) {
    const auto& v = q.tensors()[0].value;
    seen.emplace_back(v.data(), v.data() + v.size());
  });
  EXPECT_EQ(processes.rounds, 3);
  EXPECT_EQ(seen.size(), 3u);
  EXPECT_NE(seen[0], seen[2]);  // the rounds moved the average
  EXPECT_EQ(processes.client_steps, threads.client_steps);
  for (long steps : processes.client_steps) EXPECT_GE(steps, 600);
  ASSERT_EQ(processes.global->tensors().size(), threads.global->tensors().size());
  for (std::size_t t = 0; t < threads.global->tensors().size(); ++t)
    EXPECT_EQ(processes.global->tensors()[t].value, threads.global->tensors()[t].value);
}

// CartPole that fails after `steps` steps: a client whose process dies.
class FailingCartPole : public TimeLimit<CartPole> {
 public:
  explicit FailingCartPole(long steps)
      : TimeLimit<CartPole>(make_cartpole({1.0, 0.1, 0.5})), left_(steps) {}
  StepResult<std::vector<double>> step(const std::int64_t& action) override {
    if (--left_ < 0) throw std::runtime_error("the pole broke");
    return TimeLimit<CartPole>::step(action);
  }

 private:
  long left_;
};

TEST(FedAvg, AClientProcessThatDiesEndsTheRunWithItsNameAndRound) {
  FedAvgConfig c = small_config();
  c.transport = ClientTransport::kProcesses;
  auto clients = three_poles();
  // Client 2 fails in its second round (steps 201 to 400).
  clients[1] = [] { return std::make_unique<FailingCartPole>(300); };
  try {
    fedavg_dqn(c, clients, 5);
    FAIL() << "a dead client went unnoticed";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("client 2's process ended in round 2 (exit status 1)"), std::string::npos)
        << what;
  }
  // The server is still usable: the healthy clients alone run to the end.
  clients.erase(clients.begin() + 1);
  EXPECT_EQ(fedavg_dqn(c, clients, 5).rounds, 3);
}

TEST(FedAvgExperiment, EveryArmOnEveryClientTheSameWhateverTheThreadsOrProcesses) {
  ExperimentConfig c;
  c.runs = 2;
  c.threads = 1;
  const ExperimentReport one = fedavg_cartpole(c, 3, 400);
  c.threads = 2;
  const ExperimentReport two = fedavg_cartpole(c, 3, 400);
  c.client_processes = true;
  const ExperimentReport forked = fedavg_cartpole(c, 3, 400);
  // Four clients x four figures, then eight over all clients.
  ASSERT_EQ(one.checks.size(), 4u * 4u + 8u);
  ASSERT_EQ(two.checks.size(), one.checks.size());
  ASSERT_EQ(forked.checks.size(), one.checks.size());
  for (std::size_t i = 0; i < one.checks.size(); ++i) {
    EXPECT_EQ(one.checks[i].what, two.checks[i].what);
    EXPECT_EQ(one.checks[i].value, two.checks[i].value) << one.checks[i].what;
    EXPECT_EQ(one.checks[i].value, forked.checks[i].value) << one.checks[i].what;
  }
  EXPECT_NE(forked.summary.find("clients as processes"), std::string::npos);
  for (std::size_t i = 0; i < 16; ++i) {  // greedy CartPole returns: 1 to 500 steps
    EXPECT_GE(one.checks[i].value, 1.0) << one.checks[i].what;
    EXPECT_LE(one.checks[i].value, 500.0) << one.checks[i].what;
  }
  EXPECT_NE(one.checks[0].what.find("client 1 (pole "), std::string::npos) << one.checks[0].what;
  ASSERT_EQ(one.chart.series.size(), 4u);  // federated, local (own, others), central
  for (const auto& s : one.chart.series) {
    EXPECT_EQ(s.x, (std::vector<double>{400, 800, 1200})) << s.name;
    EXPECT_EQ(s.y.size(), 3u) << s.name;
  }
  EXPECT_EQ(one.csv_rows.size(), 3u);
}

TEST(CartPolePhysics, ADoubledPoleTurnsAtHalfTheRateFromRest) {
  // From rest, upright: theta_acc = -temp / (l (4/3 - m_p / M)); doubling l
  // halves it exactly (a power of two).
  CartPole short_pole({1.0, 0.1, 0.5}), long_pole({1.0, 0.1, 1.0});
  short_pole.set_state({0, 0, 0, 0});
  long_pole.set_state({0, 0, 0, 0});
  const double a = short_pole.step(1).observation[3], b = long_pole.step(1).observation[3];
  EXPECT_NE(a, 0.0);
  EXPECT_EQ(a, 2 * b);
  // The default is Gymnasium's pole.
  EXPECT_EQ(CartPole().physics().length, CartPole::kLength);
  EXPECT_THROW(CartPole({1.0, 0.0, 0.5}), std::invalid_argument);
}

}  // namespace
}  // namespace arbor::rl
