// The deep-RL agents: checkpoints that resume a run bit for bit, the
// truncation-versus-termination rule in every bootstrapped target (on an
// environment where getting it wrong gives another number), seeded
// reproducibility, and short runs that must learn (CartPole well above a
// random policy's ~22, Pendulum well above a random policy's ~-1,200).
#include <gtest/gtest.h>

#include <functional>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "rl/agents/ddpg.h"
#include "rl/agents/dqn.h"
#include "rl/agents/policy_gradient.h"
#include "rl/envs/classic_control.h"

namespace arbor::rl {
namespace {

// The sanitizer (Debug) build runs the learning tests' code paths with a
// tenth of the budget and leaves their figures to the Release build.
#ifdef NDEBUG
constexpr bool kFigures = true;
#else
constexpr bool kFigures = false;
#endif
constexpr long budget(long steps) { return kFigures ? steps : steps / 10; }
#define ARBOR_FIGURES_IN_RELEASE() \
  if (!kFigures) GTEST_SKIP() << "the learning figures are checked in the Release build"

std::unique_ptr<DiscreteControlEnv> cartpole() {
  return std::make_unique<TimeLimit<CartPole>>(make_cartpole());
}

double greedy_return(const std::function<std::int64_t(const std::vector<double>&)>& policy) {
  auto env = cartpole();
  return evaluate<DiscreteControlEnv>(*env, policy, 20, 777).mean;
}

// ---- checkpoints ------------------------------------------------------------

TEST(Checkpoint, RoundTripsAndRefusesDamage) {
  Checkpoint c;
  c.put("w", std::vector<float>{1.5f, -2.0f});
  c.put("d", std::vector<double>{0.1, 0.2, 0.3});
  c.put("n", std::uint64_t{42});
  const std::string bytes = c.serialize();
  const Checkpoint back = Checkpoint::parse(bytes, "x.ckpt");
  EXPECT_EQ(back.floats("w"), (std::vector<float>{1.5f, -2.0f}));
  EXPECT_EQ(back.doubles("d", 3)[2], 0.3);
  EXPECT_EQ(back.word("n"), 42u);
  auto message = [&](const std::string& damaged) {
    try {
      Checkpoint::parse(damaged, "x.ckpt");
    } catch (const CheckpointError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  std::string flipped = bytes;
  flipped[20] ^= 1;
  EXPECT_NE(message(flipped).find("checksum mismatch"), std::string::npos);
  EXPECT_NE(message(bytes.substr(0, 30)).find("x.ckpt"), std::string::npos);
  EXPECT_NE(message("hello").find("not an Arbor RL checkpoint"), std::string::npos);
  for (std::size_t cut = 0; cut < bytes.size(); cut += 7)
    EXPECT_NE(message(bytes.substr(0, cut)), "accepted");
  EXPECT_THROW(back.floats("missing"), CheckpointError);
  EXPECT_THROW(back.floats("d"), CheckpointError);     // another kind
  EXPECT_THROW(back.floats("w", 3), CheckpointError);  // another length
  EXPECT_THROW(Checkpoint::load("/nonexistent/x.ckpt"), CheckpointError);
}

DqnConfig small_dqn() {
  DqnConfig c;
  c.hidden = {32};
  c.total_steps = 3000;
  c.learning_starts = 200;
  c.train_freq = 4;
  c.gradient_steps = 2;
  c.buffer = 2000;
  c.eval_every = 1000;
  c.eval_episodes = 2;
  return c;
}

TEST(Dqn, ResumedFromACheckpointEqualsARunNeverStopped) {
  Dqn straight(small_dqn(), cartpole, 9);
  straight.train();

  const std::string path =
      (std::filesystem::temp_directory_path() / "arbor_dqn_resume.ckpt").string();
  {
    Dqn first(small_dqn(), cartpole, 9);
    first.train_until(1500);
    ASSERT_GE(first.steps(), 1500);
    ASSERT_LT(first.steps(), 3000);
    first.checkpoint().save(path);
  }
  Dqn resumed(small_dqn(), cartpole, 9);
  resumed.restore(Checkpoint::load(path));
  resumed.train();
  std::filesystem::remove(path);

  ASSERT_EQ(resumed.steps(), straight.steps());
  for (std::size_t t = 0; t < straight.q_net().tensors().size(); ++t)
    EXPECT_EQ(resumed.q_net().tensors()[t].value, straight.q_net().tensors()[t].value);
  EXPECT_EQ(resumed.curve().episode_return, straight.curve().episode_return);
  EXPECT_EQ(resumed.curve().eval_mean, straight.curve().eval_mean);

  DqnConfig other = small_dqn();
  other.hidden = {16};
  Dqn wrong(other, cartpole, 9);
  EXPECT_THROW(wrong.restore(straight.checkpoint()), CheckpointError);
}

// keep_best keeps the net of the best periodic evaluation: taken after
// training and evaluated on those episodes again, it scores the best of the
// curve's evaluations (not the last); and it survives a checkpoint like the
// rest of the run.
TEST(Dqn, KeepBestKeepsTheNetOfTheBestEvaluation) {
  DqnConfig c = small_dqn();
  c.keep_best = true;
  c.eval_every = 500;
  c.eval_episodes = 5;
  // A seed whose last evaluation is below its best, so that the test tells.
  std::uint64_t seed = 0;
  double best = 0;
  std::unique_ptr<Dqn> straight;
  for (std::uint64_t s = 1; s <= 20 && seed == 0; ++s) {
    straight = std::make_unique<Dqn>(c, cartpole, s);
    straight->train();
    const std::vector<double>& evals = straight->curve().eval_mean;
    ASSERT_EQ(evals.size(), 6u);
    best = *std::max_element(evals.begin(), evals.end());
    if (best > evals.back()) seed = s;
  }
  ASSERT_NE(seed, 0u);
  EXPECT_EQ(straight->best_eval(), best);
  straight->use_best();
  auto env = cartpole();
  const Evaluation again = evaluate<DiscreteControlEnv>(
      *env, [&](const std::vector<double>& o) { return std::int64_t{straight->greedy(o)}; },
      c.eval_episodes, seed + kEvalSeedOffset);
  EXPECT_EQ(again.mean, best);

  const std::string path =
      (std::filesystem::temp_directory_path() / "arbor_dqn_keep_best.ckpt").string();
  {
    Dqn first(c, cartpole, seed);
    first.train_until(1500);
    first.checkpoint().save(path);
  }
  Dqn resumed(c, cartpole, seed);
  resumed.restore(Checkpoint::load(path));
  resumed.train();
  std::filesystem::remove(path);
  EXPECT_EQ(resumed.best_eval(), best);
  resumed.use_best();
  for (std::size_t t = 0; t < straight->q_net().tensors().size(); ++t)
    EXPECT_EQ(resumed.q_net().tensors()[t].value, straight->q_net().tensors()[t].value);
}

// The on-policy agents stopped at an update boundary (mid-episode for the
// rollout agents: their environments' episodes travel in the checkpoint),
// written out and read back, then resumed: the same weights, curve and
// evaluations as a run never stopped.
TEST(OnPolicy, ResumedFromACheckpointEqualsARunNeverStopped) {
  using Run =
      std::function<PolicyGradientResult(const PolicyGradientConfig&, const RunCheckpoint&)>;
  PolicyGradientConfig c;
  c.hidden = {16};
  c.total_steps = 2400;
  c.eval_every = 500;
  c.eval_episodes = 2;
  c.envs = 4;
  c.n_steps = 32;
  c.epochs = 2;
  c.minibatch = 32;
  c.critic_epochs = 2;
  c.episodes_per_update = 2;
  c.anneal = true;
  const struct {
    const char* name;
    Run run;
  } agents[] = {
      {"REINFORCE", [](auto& cfg, auto& rc) { return reinforce(cfg, cartpole, 4, rc); }},
      {"A2C", [](auto& cfg, auto& rc) { return a2c(cfg, cartpole, 4, rc); }},
      {"PPO", [](auto& cfg, auto& rc) { return ppo(cfg, cartpole, 4, rc); }},
      {"TRPO", [](auto& cfg, auto& rc) { return trpo(cfg, cartpole, 4, rc); }},
  };
  for (const auto& agent : agents) {
    const PolicyGradientResult straight = agent.run(c, {});
    Checkpoint saved;
    const PolicyGradientResult first = agent.run(c, {nullptr, 1000, &saved});
    ASSERT_GE(first.curve.steps, 1000) << agent.name;
    ASSERT_LT(first.curve.steps, straight.curve.steps) << agent.name;
    const Checkpoint read = Checkpoint::parse(saved.serialize(), "run.ckpt");
    const PolicyGradientResult resumed = agent.run(c, {&read, 0, nullptr});
    ASSERT_EQ(resumed.curve.steps, straight.curve.steps) << agent.name;
    for (std::size_t t = 0; t < straight.nets.actor.tensors().size(); ++t)
      EXPECT_EQ(resumed.nets.actor.tensors()[t].value, straight.nets.actor.tensors()[t].value)
          << agent.name;
    for (std::size_t t = 0; t < straight.nets.critic.tensors().size(); ++t)
      EXPECT_EQ(resumed.nets.critic.tensors()[t].value, straight.nets.critic.tensors()[t].value)
          << agent.name;
    EXPECT_EQ(resumed.curve.episode_return, straight.curve.episode_return) << agent.name;
    EXPECT_EQ(resumed.curve.episode_end, straight.curve.episode_end) << agent.name;
    EXPECT_EQ(resumed.curve.eval_step, straight.curve.eval_step) << agent.name;
    EXPECT_EQ(resumed.curve.eval_mean, straight.curve.eval_mean) << agent.name;
    EXPECT_GE(straight.curve.eval_step.size(), 4u) << agent.name;
  }
  // A checkpoint of another architecture is refused by name.
  Checkpoint saved;
  ppo(c, cartpole, 4, {nullptr, 1000, &saved});
  PolicyGradientConfig other = c;
  other.hidden = {8};
  EXPECT_THROW(ppo(other, cartpole, 4, {&saved, 0, nullptr}), CheckpointError);
}

TEST(Ddpg, ResumedFromACheckpointEqualsARunNeverStopped) {
  DdpgConfig c;
  c.hidden = {16, 16};
  c.batch = 32;
  c.learning_starts = 300;
  c.total_steps = 1200;
  c.eval_every = 400;
  c.eval_episodes = 1;
  const auto make = [] { return std::make_unique<TimeLimit<Pendulum>>(make_pendulum()); };
  Ddpg straight(c, make, 8);
  straight.train();
  Ddpg first(c, make, 8);
  first.train_until(500);  // stops at the end of the episode: step 600
  ASSERT_EQ(first.steps(), 600);
  const std::string bytes = first.checkpoint().serialize();
  Ddpg resumed(c, make, 8);
  resumed.restore(Checkpoint::parse(bytes, "ddpg.ckpt"));
  resumed.train();
  for (std::size_t t = 0; t < straight.actor().tensors().size(); ++t)
    EXPECT_EQ(resumed.actor().tensors()[t].value, straight.actor().tensors()[t].value);
  EXPECT_EQ(resumed.curve().episode_return, straight.curve().episode_return);
  EXPECT_EQ(resumed.curve().eval_mean, straight.curve().eval_mean);
}

// ---- truncation against termination -------------------------------------------

// One state, reward 1 a step. Endless: the episode is only ever truncated
// (by a time limit of 10), so the true value is 1 / (1 - gamma) = 10 at
// gamma 0.9. Treating the truncation as a termination would teach the mean
// discounted remainder of a 10-step episode, 10 - (0.9 + ... + 0.9^10) =
// 4.1 (the agents land between 4.0 and 5.6 with the bug planted). Ending:
// the episode terminates after every step, so the value is exactly 1.
template <class ActSpace>
class Treadmill : public Env<Box, ActSpace> {
 public:
  using Action = typename Env<Box, ActSpace>::Action;
  Treadmill(ActSpace act, bool ends) : act_(std::move(act)), ends_(ends) {}
  std::pair<std::vector<double>, Info> reset(std::optional<std::uint64_t> = std::nullopt) override {
    return {{0.0}, {}};
  }
  StepResult<std::vector<double>> step(const Action&) override {
    return {{0.0}, 1.0, ends_, false, {}};
  }
  const Box& observation_space() const override { return obs_; }
  const ActSpace& action_space() const override { return act_; }

 private:
  Box obs_{{1}, -1.0, 1.0};
  ActSpace act_;
  bool ends_;
};

template <class ActSpace>
std::unique_ptr<Env<Box, ActSpace>> treadmill(ActSpace act, bool ends) {
  return std::make_unique<TimeLimit<Treadmill<ActSpace>>>(Treadmill<ActSpace>(act, ends), 10);
}

constexpr double kTrue = 10.0;  // 1 / (1 - 0.9)

TEST(Bootstrap, DqnBootstrapsTruncatedEpisodesOnly) {
  for (const bool ends : {false, true}) {
    DqnConfig c = small_dqn();
    c.gamma = 0.9;
    c.total_steps = 4000;
    c.eval_every = 0;
    c.learning_rate = 3e-3;
    c.huber = false;
    Dqn agent(
        c, [&] { return treadmill(Discrete(2), ends); }, 3);
    agent.train();
    EXPECT_NEAR(agent.q_value({0.0}, 0), ends ? 1.0 : kTrue, 0.5) << (ends ? "ending" : "endless");
  }
}

TEST(Bootstrap, CriticsBootstrapTruncatedEpisodesOnly) {
  for (const bool ends : {false, true}) {
    PolicyGradientConfig c;
    c.gamma = 0.9;
    c.total_steps = budget(8000);
    c.value_learning_rate = 3e-3;
    c.max_grad_norm = 0;
    const auto make = [&] { return treadmill(Discrete(2), ends); };
    const double want = ends ? 1.0 : kTrue;
    const char* which = ends ? "ending" : "endless";
    const double values[] = {a2c(c, make, 1).nets.value({0.0}), ppo(c, make, 1).nets.value({0.0}),
                             trpo(c, make, 1).nets.value({0.0}),
                             actor_critic(c, make, 1).nets.value({0.0}),
                             reinforce(c, make, 1).nets.value({0.0})};
    const char* names[] = {"A2C", "PPO", "TRPO", "actor-critic", "REINFORCE"};
    for (int k = 0; k < 5 && kFigures; ++k)
      EXPECT_NEAR(values[k], want, 0.5) << names[k] << ", " << which;
  }
  ARBOR_FIGURES_IN_RELEASE();
}

TEST(Bootstrap, DdpgBootstrapsTruncatedEpisodesOnly) {
  for (const bool ends : {false, true}) {
    DdpgConfig c;
    c.hidden = {32, 32};
    c.gamma = 0.9;
    c.tau = 0.05;
    c.batch = 32;
    c.learning_starts = 200;
    c.total_steps = 3000;
    Ddpg agent(
        c, [&] { return treadmill(Box({1}, -1.0, 1.0), ends); }, 4);
    agent.train();
    EXPECT_NEAR(agent.q_value({0.0}, {0.0}), ends ? 1.0 : kTrue, 0.5)
        << (ends ? "ending" : "endless");
  }
}

// ---- seeds ----------------------------------------------------------------------

TEST(Seeds, TheSameSeedAndThreadCountGiveTheSameCurve) {
  PolicyGradientConfig c;
  c.total_steps = 6000;
  c.threads = 2;
  const auto first = a3c(c, cartpole, 5), second = a3c(c, cartpole, 5);
  EXPECT_EQ(first.curve.episode_return, second.curve.episode_return);
  EXPECT_EQ(first.nets.actor.tensors()[0].value, second.nets.actor.tensors()[0].value);
  const auto third = a3c(c, cartpole, 6);
  EXPECT_NE(first.curve.episode_return, third.curve.episode_return);
  EXPECT_EQ(ppo(c, cartpole, 5).curve.episode_return, ppo(c, cartpole, 5).curve.episode_return);
}

// ---- learning -------------------------------------------------------------------

constexpr double kLearnt = 150;  // a random policy averages ~22

TEST(Learns, DqnOnCartPole) {
  DqnConfig c;
  c.hidden = {64, 64};
  c.total_steps = budget(15000);
  c.learning_starts = budget(1000);
  Dqn agent(c, cartpole, 1);
  agent.train();
  ARBOR_FIGURES_IN_RELEASE();
  EXPECT_GT(greedy_return([&](const std::vector<double>& o) { return agent.greedy(o); }), kLearnt);
}

TEST(Learns, PolicyGradientsOnCartPole) {
  PolicyGradientConfig ppo_cfg;
  // The RL Zoo's budget for PPO on CartPole. At 40,000 steps seed 1 learnt or
  // not by the float rounding of the machine's vector width (142 with AVX2).
  ppo_cfg.total_steps = budget(100000);
  ppo_cfg.n_steps = 32;
  ppo_cfg.minibatch = 256;
  ppo_cfg.epochs = 10;
  ppo_cfg.gamma = 0.98;
  ppo_cfg.gae_lambda = 0.8;
  ppo_cfg.learning_rate = ppo_cfg.value_learning_rate = 1e-3;
  PolicyGradientConfig a2c_cfg;
  a2c_cfg.total_steps = budget(60000);
  PolicyGradientConfig reinforce_cfg;
  reinforce_cfg.total_steps = budget(60000);
  reinforce_cfg.learning_rate = reinforce_cfg.value_learning_rate = 1e-3;
  reinforce_cfg.policy_output_gain = 1;
  PolicyGradientConfig ac_cfg;
  ac_cfg.total_steps = budget(30000);
  ac_cfg.learning_rate = 1e-4;
  ac_cfg.value_learning_rate = 1e-3;
  ac_cfg.max_grad_norm = 0;
  ac_cfg.entropy_coef = 0.01;
  ac_cfg.policy_output_gain = 1;
  PolicyGradientConfig trpo_cfg;
  trpo_cfg.total_steps = budget(20000);
  trpo_cfg.envs = 2;
  trpo_cfg.n_steps = 512;
  trpo_cfg.minibatch = 128;
  trpo_cfg.gae_lambda = 0.98;
  trpo_cfg.value_learning_rate = 1e-3;
  trpo_cfg.critic_epochs = 10;
  const struct {
    const char* name;
    std::function<PolicyGradientResult(const PolicyGradientConfig&,
                                       const EnvMaker<DiscreteControlEnv>&, std::uint64_t)>
        run;
    PolicyGradientConfig cfg;
  } cases[] = {
      {"PPO", [](auto& c, auto& m, auto s) { return ppo(c, m, s); }, ppo_cfg},
      {"TRPO", [](auto& c, auto& m, auto s) { return trpo(c, m, s); }, trpo_cfg},
      {"A2C", [](auto& c, auto& m, auto s) { return a2c(c, m, s); }, a2c_cfg},
      {"A3C", a3c, a2c_cfg},
      {"REINFORCE", [](auto& c, auto& m, auto s) { return reinforce(c, m, s); }, reinforce_cfg},
      {"actor-critic", actor_critic, ac_cfg}};
  for (const auto& k : cases) {
    const PolicyGradientResult r = k.run(k.cfg, cartpole, 1);
    if (kFigures) {
      EXPECT_GT(greedy_return([&](const std::vector<double>& o) { return r.nets.greedy(o); }),
                kLearnt)
          << k.name;
    }
  }
  ARBOR_FIGURES_IN_RELEASE();
}

double pendulum_return(
    const std::function<std::vector<double>(const std::vector<double>&)>& policy) {
  auto env = make_pendulum();
  return evaluate<ContinuousControlEnv>(env, policy, 10, 31).mean;
}

TEST(Learns, GaussianPpoOnPendulum) {
  PolicyGradientConfig c;
  c.total_steps = budget(30000);
  c.envs = 4;
  c.n_steps = 256;
  c.gamma = 0.9;
  c.gae_lambda = 0.95;
  c.learning_rate = c.value_learning_rate = 2e-3;
  const GaussianPolicyResult r = ppo_gaussian(
      c, [] { return std::make_unique<TimeLimit<Pendulum>>(make_pendulum()); }, 1);
  ARBOR_FIGURES_IN_RELEASE();
  EXPECT_GT(pendulum_return([&](const std::vector<double>& o) { return r.act(o); }), -600);
}

TEST(Learns, DdpgOnPendulum) {
  DdpgConfig c;
  c.hidden = {64, 64};
  c.learning_starts = budget(1000);
  c.total_steps = budget(6000);
  Ddpg agent(
      c, [] { return std::make_unique<TimeLimit<Pendulum>>(make_pendulum()); }, 1);
  agent.train();
  ARBOR_FIGURES_IN_RELEASE();
  // Random torques: about -1,200.
  EXPECT_GT(pendulum_return([&](const std::vector<double>& o) { return agent.act(o); }), -400);
}

}  // namespace
}  // namespace arbor::rl
