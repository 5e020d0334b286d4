// The deep-RL chapters against the published results of Stable-Baselines3's
// rl-zoo (tuned hyperparameters, CartPole-v1 and Pendulum-v1): each seed is
// trained, then its greedy (deterministic) policy is evaluated over 100
// episodes, as rl-zoo reports; the chart shows the periodic evaluations.
#include <algorithm>
#include <cstdio>
#include <functional>

#include "rl/agents/ddpg.h"
#include "rl/agents/dqn.h"
#include "rl/agents/policy_gradient.h"
#include "rl/agents/tabular.h"
#include "rl/envs/classic_control.h"
#include "rl/envs/one_hot.h"
#include "rl/envs/toy_text.h"
#include "rl/experiment_helpers.h"

namespace arbor::rl {
namespace {

constexpr int kFinalEpisodes = 100;
constexpr std::uint64_t kFinalSeed = 424242;

std::unique_ptr<DiscreteControlEnv> cartpole() {
  return std::make_unique<TimeLimit<CartPole>>(make_cartpole());
}
std::unique_ptr<ContinuousControlEnv> pendulum() {
  return std::make_unique<TimeLimit<Pendulum>>(make_pendulum());
}

struct SeedResult {
  LearningCurve curve;
  double final_mean = 0;
  double start_bias = 0;  // DQN: Q of the start state less the return it then earns
};

// One agent over the seeds: its line in the chart (mean of the periodic
// evaluations) and its checks.
struct Line {
  std::string name;
  std::vector<SeedResult> seeds;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Fills the chart, the CSV and the checks: the median of the final
// evaluations within [low, high]; reported: seeds at the threshold, steps
// to the first periodic evaluation at it, seconds per run.
void report(ExperimentReport& r, const std::vector<Line>& lines, double threshold, double low,
            double high) {
  r.episodes_header = {"line", "seed", "episode", "end_step", "return", "length"};
  for (std::size_t l = 0; l < lines.size(); ++l)
    for (std::size_t s = 0; s < lines[l].seeds.size(); ++s) {
      const LearningCurve& lc = lines[l].seeds[s].curve;
      for (std::size_t e = 0; e < lc.episode_end.size(); ++e)
        r.episode_rows.push_back({static_cast<double>(l), static_cast<double>(s),
                                  static_cast<double>(e + 1),
                                  static_cast<double>(lc.episode_end[e]), lc.episode_return[e],
                                  static_cast<double>(lc.episode_length[e])});
    }
  for (const Line& line : lines) {
    const std::vector<long>& at = line.seeds[0].curve.eval_step;
    std::vector<double> x(at.begin(), at.end()), y(x.size(), 0.0);
    std::vector<double> finals;
    double reached = 0, seconds = 0, steps_to = 0;
    int reaching = 0;
    for (const SeedResult& s : line.seeds) {
      for (std::size_t i = 0; i < y.size() && i < s.curve.eval_mean.size(); ++i)
        y[i] += s.curve.eval_mean[i] / static_cast<double>(line.seeds.size());
      finals.push_back(s.final_mean);
      reached += s.final_mean >= threshold;
      seconds += s.curve.seconds / static_cast<double>(line.seeds.size());
      if (const long first = s.curve.first_eval_at(threshold); first >= 0) {
        steps_to += static_cast<double>(first);
        ++reaching;
      }
    }
    r.chart.series.push_back({line.name, x, y, {}, {}, false});
    const std::string n = std::to_string(line.seeds.size());
    r.checks.push_back({line.name + ": median over " + n + " seeds of the final mean return",
                        median(finals), low, high});
    r.checks.push_back({line.name + ": seeds whose final mean return reaches " +
                            std::to_string(static_cast<int>(threshold)) + " (reported)",
                        reached, -1e9, 1e9});
    r.checks.push_back(
        {line.name + ": mean steps to the first evaluation at the threshold (reported)",
         reaching ? steps_to / reaching : -1, -1e9, 1e9});
    r.checks.push_back({line.name + ": seconds per run (reported)", seconds, -1e9, 1e9});
  }
  if (!lines.empty() && !lines[0].seeds.empty() && !lines[0].seeds[0].curve.eval_step.empty())
    add_band(r.chart, "published", r.chart.series[0].x.front(), r.chart.series[0].x.back(), low,
             high);
  curves_to_csv(r, "step");
}

template <class Train>
Line run_seeds(const std::string& name, const ExperimentConfig& c, int runs, int line, int lines,
               const Train& train) {
  Line out{name, {}};
  for (int run = 0; run < runs; ++run) {
    out.seeds.push_back(train(c.seed + static_cast<std::uint64_t>(run)));
    if (c.progress) c.progress(static_cast<double>(line * runs + run + 1) / (lines * runs));
  }
  return out;
}

template <class Policy>
double final_mean(const Policy& policy) {
  auto env = cartpole();
  return evaluate<DiscreteControlEnv>(*env, policy, kFinalEpisodes, kFinalSeed).mean;
}

// The trained net's value of the start state, max over actions, less the
// discounted return its greedy policy then earns from it, over 20 starts:
// the overestimation Double DQN is meant to remove. (An episode cut at 500
// steps is bootstrapped in training, so a policy that balances to the end
// shows 0.99^500 / 0.01 = 0.66 here without any error of the net.)
double start_state_bias(const Dqn& agent, double gamma) {
  auto env = cartpole();
  constexpr int kStarts = 20;
  double sum = 0;
  for (int k = 0; k < kStarts; ++k) {
    std::vector<double> obs = env->reset(kFinalSeed + static_cast<std::uint64_t>(k)).first;
    const double q0 = std::max(agent.q_value(obs, 0), agent.q_value(obs, 1));
    double g = 0, discount = 1;
    for (;;) {
      StepResult<std::vector<double>> r = env->step(agent.greedy(obs));
      g += discount * r.reward;
      discount *= gamma;
      if (r.terminated || r.truncated) break;
      obs = std::move(r.observation);
    }
    sum += q0 - g;
  }
  return sum / kStarts;
}

// One training run, two nets: the last, and the best periodic evaluation's.
std::pair<SeedResult, SeedResult> run_dqn(const DqnConfig& cfg, std::uint64_t seed) {
  Dqn agent(cfg, cartpole, seed);
  agent.train();
  const auto greedy = [&](const std::vector<double>& o) { return std::int64_t{agent.greedy(o)}; };
  SeedResult last{agent.curve(), final_mean(greedy), start_state_bias(agent, cfg.gamma)};
  agent.use_best();
  SeedResult best{agent.curve(), final_mean(greedy), start_state_bias(agent, cfg.gamma)};
  return {last, best};
}

ExperimentReport dqn_cartpole(const ExperimentConfig& c, bool double_dqn) {
  const int runs = runs_or(c, 5);
  DqnConfig cfg;
  cfg.double_dqn = double_dqn;
  cfg.eval_every = 2500;
  cfg.keep_best = true;
  const std::string name = double_dqn ? "Double DQN" : "DQN";
  ExperimentReport r;
  r.summary = name +
              " on CartPole-v1 with rl-zoo's settings: 256x256 ReLU, Adam 2.3e-3, batch 64, "
              "replay 100k, learning from step 1,000, 128 gradient steps every 256 steps, target "
              "copied every 10 steps, eps 1 -> 0.04 over 16%, Huber loss, 50,000 steps; " +
              std::to_string(runs) +
              " seeds, each run's last net and the net of its best periodic evaluation (10 "
              "episodes every 2,500 steps, as SB3's EvalCallback keeps a best model) evaluated "
              "greedily over 100 other episodes (rl-zoo: 500 at 50k).";
  r.chart = {name + " on CartPole-v1: greedy evaluation (10 episodes)",
             "environment step",
             "mean return (mean of seeds)",
             {},
             0,
             510,
             720,
             420};
  Line last{name + ", the last net", {}}, best{name + ", the best evaluation's net", {}};
  for (int run = 0; run < runs; ++run) {
    auto [l, b] = run_dqn(cfg, c.seed + static_cast<std::uint64_t>(run));
    last.seeds.push_back(std::move(l));
    best.seeds.push_back(std::move(b));
    if (c.progress) c.progress(static_cast<double>(run + 1) / runs);
  }
  report(r, {last, best}, 475, 475, 500);
  for (const Line* line : {&last, &best}) {
    std::vector<double> bias;
    for (const SeedResult& s : line->seeds) bias.push_back(s.start_bias);
    r.checks.push_back(
        {line->name + ": median over seeds of Q(start) less the return earned (reported)",
         median(bias), -1e9, 1e9});
  }
  return r;
}

using PolicyGradientAlgorithm = PolicyGradientResult (*)(const PolicyGradientConfig&,
                                                         const EnvMaker<DiscreteControlEnv>&,
                                                         std::uint64_t);

// The agents that can stop and resume, run through once.
PolicyGradientResult reinforce_run(const PolicyGradientConfig& c,
                                   const EnvMaker<DiscreteControlEnv>& make_env,
                                   std::uint64_t seed) {
  return reinforce(c, make_env, seed);
}
PolicyGradientResult a2c_run(const PolicyGradientConfig& c,
                             const EnvMaker<DiscreteControlEnv>& make_env, std::uint64_t seed) {
  return a2c(c, make_env, seed);
}
PolicyGradientResult ppo_run(const PolicyGradientConfig& c,
                             const EnvMaker<DiscreteControlEnv>& make_env, std::uint64_t seed) {
  return ppo(c, make_env, seed);
}
PolicyGradientResult trpo_run(const PolicyGradientConfig& c,
                              const EnvMaker<DiscreteControlEnv>& make_env, std::uint64_t seed) {
  return trpo(c, make_env, seed);
}

SeedResult run_pg(PolicyGradientAlgorithm algorithm, const PolicyGradientConfig& cfg,
                  std::uint64_t seed) {
  PolicyGradientResult res = algorithm(cfg, cartpole, seed);
  return {res.curve, final_mean([&](const std::vector<double>& o) {
            return std::int64_t{res.nets.greedy(o)};
          })};
}

Chart cartpole_chart(const std::string& title) {
  return {title, "environment step", "mean return (mean of seeds)", {}, 0, 510, 720, 420};
}

Chart pendulum_chart(const std::string& title) {
  return {title, "environment step", "mean return (mean of seeds)", {}, -1600, 0, 720, 420};
}

double pendulum_final_mean(
    const std::function<std::vector<double>(const std::vector<double>&)>& policy) {
  auto env = pendulum();
  return evaluate<ContinuousControlEnv>(*env, policy, kFinalEpisodes, kFinalSeed).mean;
}

ExperimentReport reinforce_cartpole(const ExperimentConfig& c) {
  const int runs = runs_or(c, 5);
  PolicyGradientConfig with;
  with.total_steps = 200000;
  with.eval_every = 10000;
  with.learning_rate = with.value_learning_rate = 1e-3;
  with.policy_output_gain = 1;
  PolicyGradientConfig without = with;
  without.baseline = false;
  without.learning_rate = 5e-4;
  without.max_grad_norm = 0;
  without.episodes_per_update = 4;
  without.total_steps = 300000;
  ExperimentReport r;
  r.summary =
      "REINFORCE on CartPole-v1 (Sutton & Barto 13.3/13.4), 64x64 tanh actor, gamma "
      "0.99; with a learnt baseline (one Adam step per episode, rates 1e-3, clip 0.5, "
      "200,000 steps) and without (one step per 4 episodes, rate 5e-4, no clipping, "
      "300,000 steps); " +
      std::to_string(runs) + " seeds, 100 greedy episodes each.";
  r.chart = cartpole_chart("REINFORCE on CartPole-v1: greedy evaluation (10 episodes)");
  const Line a = run_seeds("REINFORCE with baseline", c, runs, 0, 2,
                           [&](std::uint64_t s) { return run_pg(reinforce_run, with, s); });
  const Line b = run_seeds("REINFORCE without baseline", c, runs, 1, 2,
                           [&](std::uint64_t s) { return run_pg(reinforce_run, without, s); });
  report(r, {a, b}, 475, 475, 500);
  return r;
}

// One policy-gradient agent on CartPole-v1 over the seeds: the summary (the
// agent's name, then its settings), the chart and the checks.
ExperimentReport cartpole_report(const ExperimentConfig& c, const std::string& agent,
                                 const std::string& settings, PolicyGradientAlgorithm algorithm,
                                 const PolicyGradientConfig& cfg) {
  const int runs = runs_or(c, 5);
  ExperimentReport r;
  r.summary = agent + " on CartPole-v1" + settings + "; " + std::to_string(runs) +
              " seeds, 100 greedy episodes each.";
  r.chart = cartpole_chart(agent + " on CartPole-v1: greedy evaluation (10 episodes)");
  report(
      r,
      {run_seeds(agent, c, runs, 0, 1, [&](std::uint64_t s) { return run_pg(algorithm, cfg, s); })},
      475, 475, 500);
  return r;
}

ExperimentReport actor_critic_cartpole(const ExperimentConfig& c) {
  PolicyGradientConfig cfg;
  cfg.total_steps = 200000;
  cfg.eval_every = 10000;
  cfg.learning_rate = 1e-4;
  cfg.value_learning_rate = 1e-3;
  cfg.max_grad_norm = 0;
  cfg.entropy_coef = 0.01;
  cfg.policy_output_gain = 1;
  return cartpole_report(c, "One-step actor-critic",
                         " (Sutton & Barto 13.5), the TD error as the advantage, an Adam step "
                         "every environment step (actor 1e-4, critic 1e-3, no clipping, entropy "
                         "0.01), 64x64 tanh, 200,000 steps",
                         actor_critic, cfg);
}

ExperimentReport a2c_cartpole(const ExperimentConfig& c) {
  PolicyGradientConfig cfg;
  cfg.total_steps = 300000;
  cfg.eval_every = 10000;
  return cartpole_report(c, "A2C",
                         " with rl-zoo's settings (8 environments, 5 steps, gamma 0.99, no "
                         "entropy bonus, clip 0.5) but Adam 7e-4 for RMSprop, 300,000 steps "
                         "(rl-zoo: 500 at 500k)",
                         a2c_run, cfg);
}

ExperimentReport a3c_cartpole(const ExperimentConfig& c) {
  PolicyGradientConfig cfg;
  cfg.total_steps = 300000;
  cfg.eval_every = 10000;
  cfg.threads = c.threads;
  cfg.anneal = true;
  return cartpole_report(c, "A3C",
                         ": " + std::to_string(cfg.threads) +
                             " worker threads, each with its own environment, 5-step returns, "
                             "gradients pushed to shared nets and one shared Adam (7e-4 falling "
                             "linearly to 0) under a short lock taken in round-robin order, "
                             "300,000 steps",
                         a3c, cfg);
}

ExperimentReport ppo_cartpole(const ExperimentConfig& c) {
  PolicyGradientConfig cfg;
  cfg.total_steps = 100000;
  cfg.envs = 8;
  cfg.n_steps = 32;
  cfg.minibatch = 256;
  cfg.gae_lambda = 0.8;
  cfg.gamma = 0.98;
  cfg.epochs = 20;
  cfg.learning_rate = cfg.value_learning_rate = 1e-3;
  cfg.anneal = true;
  cfg.clip = 0.2;
  cfg.eval_every = 5000;
  return cartpole_report(c, "PPO",
                         " (clipped surrogate, GAE) with rl-zoo's settings: 8 environments x 32 "
                         "steps, minibatch 256, 20 epochs, gamma 0.98, lambda 0.8, rate 1e-3 and "
                         "clip 0.2 falling linearly to 0, 100,000 steps (rl-zoo: 500 at 100k)",
                         ppo_run, cfg);
}

ExperimentReport trpo_cartpole(const ExperimentConfig& c) {
  PolicyGradientConfig cfg;
  cfg.total_steps = 100000;
  cfg.envs = 2;
  cfg.n_steps = 512;
  cfg.minibatch = 128;
  cfg.gae_lambda = 0.98;
  cfg.value_learning_rate = 1e-3;
  cfg.eval_every = 5000;
  return cartpole_report(c, "TRPO",
                         " with rl-zoo's settings: 2 environments x 512 steps, KL radius 0.01, "
                         "10 conjugate-gradient steps on exact Fisher-vector products (damping "
                         "0.1), a 10-step backtracking line search, the critic by 20 Adam epochs "
                         "(1e-3, minibatch 128), gamma 0.99, lambda 0.98, 100,000 steps (rl-zoo: "
                         "500 at 100k)",
                         trpo_run, cfg);
}

ExperimentReport ppo_pendulum(const ExperimentConfig& c) {
  const int runs = runs_or(c, 5);
  PolicyGradientConfig cfg;
  cfg.total_steps = 100000;
  cfg.envs = 4;
  cfg.n_steps = 1024;
  cfg.minibatch = 64;
  cfg.epochs = 10;
  cfg.gamma = 0.9;
  cfg.gae_lambda = 0.95;
  cfg.learning_rate = cfg.value_learning_rate = 1e-3;
  cfg.eval_every = 4096;
  ExperimentReport r;
  r.summary =
      "PPO with a Gaussian policy (state-independent log std) on Pendulum-v1 with "
      "rl-zoo's settings but without gSDE: 4 environments x 1,024 steps, minibatch 64, "
      "10 epochs, gamma 0.9, lambda 0.95, Adam 1e-3, clip 0.2, 64x64 tanh, 100,000 "
      "steps; " +
      std::to_string(runs) + " seeds, 100 deterministic episodes each.";
  r.chart = pendulum_chart("PPO on Pendulum-v1: deterministic evaluation (10 episodes)");
  const Line line = run_seeds("PPO", c, runs, 0, 1, [&](std::uint64_t s) {
    const GaussianPolicyResult res = ppo_gaussian(cfg, pendulum, s);
    return SeedResult{
        res.curve, pendulum_final_mean([&](const std::vector<double>& o) { return res.act(o); })};
  });
  report(r, {line}, -200, -200, 0);
  return r;
}

ExperimentReport ddpg_pendulum(const ExperimentConfig& c) {
  const int runs = runs_or(c, 5);
  DdpgConfig cfg;
  cfg.hidden = {64, 64};
  cfg.eval_every = 1000;
  ExperimentReport r;
  r.summary =
      "DDPG on Pendulum-v1 with rl-zoo's settings (random actions for 10,000 steps, "
      "Gaussian noise 0.1, gamma 0.98, tau 0.005, Adam 1e-3, batch 256, one gradient "
      "step a step, 20,000 steps) but a 64x64 net for 400x300 (rl-zoo: -152 at 20k); " +
      std::to_string(runs) + " seeds, 100 deterministic episodes each.";
  r.chart = pendulum_chart("DDPG on Pendulum-v1: deterministic evaluation (10 episodes)");
  const Line line = run_seeds("DDPG", c, runs, 0, 1, [&](std::uint64_t s) {
    Ddpg agent(cfg, pendulum, s);
    agent.train();
    return SeedResult{agent.curve(), pendulum_final_mean([&](const std::vector<double>& o) {
                        return agent.act(o);
                      })};
  });
  report(r, {line}, -200, -200, 0);
  return r;
}

// The length of the greedy path from the start (-1: it never arrives).
template <class Greedy>
int cliff_path(const Greedy& greedy) {
  OneHot<CliffWalking> env{CliffWalking()};
  auto obs = env.reset(0).first;
  for (int t = 1; t <= 200; ++t) {
    auto r = env.step(greedy(obs));
    if (r.terminated) return t;
    obs = std::move(r.observation);
  }
  return -1;
}

ExperimentReport dqn_cliff_walking(const ExperimentConfig& c) {
  const int runs = runs_or(c, 10);
  DqnConfig cfg;
  cfg.hidden = {};
  cfg.learning_rate = 0.003;
  cfg.batch = 32;
  cfg.buffer = 10000;
  cfg.learning_starts = 100;
  cfg.gamma = 1.0;
  cfg.train_freq = 1;
  cfg.gradient_steps = 1;
  cfg.target_update_interval = 100;
  cfg.exploration_initial = cfg.exploration_final = 0.1;
  cfg.max_grad_norm = 0;
  cfg.huber = false;
  cfg.total_steps = 20000;
  int dqn_paths = 0, tabular_paths = 0;
  std::vector<std::vector<double>> episode_rows;
  for (int run = 0; run < runs; ++run) {
    const std::uint64_t seed = c.seed + static_cast<std::uint64_t>(run);
    Dqn agent(
        cfg,
        [] {
          return std::make_unique<TimeLimit<OneHot<CliffWalking>>>(OneHot(CliffWalking()), 500);
        },
        seed);
    agent.train();
    const LearningCurve& lc = agent.curve();
    for (std::size_t e = 0; e < lc.episode_end.size(); ++e)
      episode_rows.push_back({static_cast<double>(run), static_cast<double>(e + 1),
                              static_cast<double>(lc.episode_end[e]), lc.episode_return[e],
                              static_cast<double>(lc.episode_length[e])});
    dqn_paths += cliff_path([&](const std::vector<double>& o) { return agent.greedy(o); }) == 13;
    CliffWalking env;
    env.reset(seed);
    Rng rng(seed);
    ControlConfig tab;
    const ControlResult q = td_control(env, TdControl::kQLearning, tab, rng);
    tabular_paths += cliff_path([&](const std::vector<double>& o) {
                       const auto s =
                           static_cast<int>(std::max_element(o.begin(), o.end()) - o.begin());
                       return greedy(q.q, s, env.num_actions());
                     }) == 13;
    if (c.progress) c.progress(static_cast<double>(run + 1) / runs);
  }
  ExperimentReport r;
  r.summary =
      "The tabular-to-deep bridge: DQN with one-hot states and no hidden layer (a "
      "Q-table plus a bias) on CliffWalking, eps 0.1, gamma 1, replay 10k, Adam 3e-3, "
      "20,000 steps, against tabular Q-learning (alpha 0.5, eps 0.1, 500 episodes); "
      "both should take the 13-step path along the cliff (Sutton & Barto Example "
      "6.6); " +
      std::to_string(runs) + " seeds.";
  r.chart = {"CliffWalking: runs whose greedy path is the 13-step optimal one",
             "method",
             "share of runs",
             {},
             0,
             1.05,
             720,
             420};
  r.chart.series.push_back(
      {"share",
       {1, 2},
       {static_cast<double>(dqn_paths) / runs, static_cast<double>(tabular_paths) / runs},
       {},
       {},
       true});
  r.checks = {{"share of DQN runs whose greedy path is 13 steps",
               static_cast<double>(dqn_paths) / runs, 0.9, 1.0},
              {"share of tabular Q-learning runs whose greedy path is 13 steps",
               static_cast<double>(tabular_paths) / runs, 0.9, 1.0}};
  curves_to_csv(r, "method");
  r.episodes_header = {"seed", "episode", "end_step", "return", "length"};
  r.episode_rows = std::move(episode_rows);
  return r;
}

}  // namespace

std::vector<Experiment> deep_experiments() {
  return {
      {"dqn-cartpole", "DQN with replay and a target network on CartPole-v1",
       [](const ExperimentConfig& c) { return dqn_cartpole(c, false); }},
      {"double-dqn-cartpole", "Double DQN on CartPole-v1",
       [](const ExperimentConfig& c) { return dqn_cartpole(c, true); }},
      {"dqn-cliff-walking", "DQN on one-hot CliffWalking against tabular Q-learning",
       dqn_cliff_walking},
      {"reinforce-cartpole", "REINFORCE with and without a baseline on CartPole-v1",
       reinforce_cartpole},
      {"actor-critic-cartpole", "one-step actor-critic on CartPole-v1", actor_critic_cartpole},
      {"a2c-cartpole", "synchronous advantage actor-critic on CartPole-v1", a2c_cartpole},
      {"a3c-cartpole", "asynchronous advantage actor-critic on CartPole-v1", a3c_cartpole},
      {"ppo-cartpole", "PPO with the clipped surrogate and GAE on CartPole-v1", ppo_cartpole},
      {"trpo-cartpole", "TRPO (natural gradient, KL line search) on CartPole-v1", trpo_cartpole},
      {"ddpg-pendulum", "DDPG on Pendulum-v1", ddpg_pendulum},
      {"ppo-pendulum", "PPO with a Gaussian policy on Pendulum-v1", ppo_pendulum},
  };
}

}  // namespace arbor::rl
