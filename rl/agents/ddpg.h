// Deep deterministic policy gradient (Lillicrap et al. 2016): a tanh actor,
// a critic Q(s, a) on the observation and the action side by side, replay,
// Gaussian exploration noise, soft target updates. Actions are learnt in
// [-1, 1] and scaled to the action space's bounds. The defaults are
// rl-zoo's Pendulum-v1 settings. Like DQN, it trains episode by episode and
// a checkpoint between episodes resumes the run exactly.
#pragma once

#include <vector>

#include "nn/mlp.h"
#include "rl/agents/deep.h"
#include "rl/agents/replay.h"

namespace arbor::rl {

struct DdpgConfig {
  std::vector<int> hidden{400, 300};
  double actor_learning_rate = 1e-3, critic_learning_rate = 1e-3;
  int batch = 256;
  long buffer = 200000;
  // Uniform random actions for the first learning_starts steps; gradient
  // steps once more than learning_starts transitions are stored (as DqnConfig).
  long learning_starts = 10000;
  double gamma = 0.98;
  double tau = 0.005;
  double noise = 0.1;  // standard deviation, in the [-1, 1] action scale
  int train_freq = 1, gradient_steps = 1;
  long total_steps = 20000;
  long eval_every = 0;
  int eval_episodes = 10;
};

class Ddpg {
 public:
  Ddpg(const DdpgConfig& config, EnvMaker<ContinuousControlEnv> make_env, std::uint64_t seed);
  // Whole episodes while fewer than `steps` environment steps are done.
  void train_until(long steps);
  void train() { train_until(config_.total_steps); }
  long steps() const { return steps_; }
  const nn::Mlp<float>& actor() const { return actor_; }
  Checkpoint checkpoint() const;
  // Throws CheckpointError if it is for another architecture.
  void restore(const Checkpoint& c);
  // The actor's action for an observation, in the environment's bounds.
  std::vector<double> act(const std::vector<double>& obs) const;
  double q_value(const std::vector<double>& obs, const std::vector<double>& action) const;
  const LearningCurve& curve() const { return curve_; }

 private:
  void gradient_step();
  std::vector<double> to_env(std::span<const float> scaled) const;

  DdpgConfig config_;
  std::unique_ptr<ContinuousControlEnv> env_, eval_env_;
  std::uint64_t seed_;
  int obs_size_, act_size_;
  std::vector<double> low_, high_;
  nn::Mlp<float> actor_, critic_, actor_target_, critic_target_;
  nn::Optimizer actor_opt_, critic_opt_;
  ReplayBuffer replay_;
  Rng rng_;
  long steps_ = 0, episodes_ = 0;
  LearningCurve curve_;
  std::vector<long> batch_;
  std::vector<float> s_, a_, s2_, sa_, s2a2_, a2_, q_, q2_, dq_, dsa_, da_;
};

}  // namespace arbor::rl
