// Deep Q-learning (Mnih et al. 2015): an MLP Q-function, experience replay,
// a frozen target network copied every `target_update_interval` steps,
// Huber loss, a linear epsilon schedule, and Double DQN (van Hasselt et al.
// 2016) as an option. The defaults are rl-zoo's tuned CartPole-v1 settings.
//
// Training runs episode by episode; each episode is reset with the seed
// plus its index, so a checkpoint taken between episodes resumes the run
// exactly: the same weights and the same curve as a run never stopped.
#pragma once

#include <string>
#include <vector>

#include "nn/mlp.h"
#include "rl/agents/deep.h"
#include "rl/agents/replay.h"
#include "rl/checkpoint.h"

namespace arbor::rl {

struct DqnConfig {
  std::vector<int> hidden{256, 256};
  double learning_rate = 2.3e-3;
  int batch = 64;
  long buffer = 100000;
  // Gradient steps once more than learning_starts transitions are stored
  // (Stable-Baselines3's `num_timesteps > learning_starts`; DdpgConfig alike).
  long learning_starts = 1000;
  double gamma = 0.99;
  long target_update_interval = 10;  // environment steps
  int train_freq = 256;              // environment steps between training rounds
  int gradient_steps = 128;          // per round
  double exploration_fraction = 0.16, exploration_initial = 1.0, exploration_final = 0.04;
  double max_grad_norm = 10;
  bool huber = true;  // else squared error
  bool double_dqn = false;
  long total_steps = 50000;
  long eval_every = 0;  // 0: no periodic evaluation
  int eval_episodes = 10;
  // Keep a copy of the Q-net of the best periodic evaluation (Stable-
  // Baselines3's EvalCallback best model; use_best() takes it): on CartPole
  // both DQNs swing between balancing to the end and falling late in
  // training, so the last net is a draw of that swing. Needs eval_every.
  bool keep_best = false;
};

class Dqn {
 public:
  Dqn(const DqnConfig& config, EnvMaker<DiscreteControlEnv> make_env, std::uint64_t seed);

  // Whole episodes while fewer than `steps` environment steps are done (the
  // last one is cut at total_steps).
  void train_until(long steps);
  void train() { train_until(config_.total_steps); }

  int greedy(const std::vector<double>& obs) const;
  double q_value(const std::vector<double>& obs, int action) const;
  double epsilon() const;
  // The best periodic evaluation's mean return so far (keep_best), or -1.
  double best_eval() const { return best_eval_; }
  // keep_best: the Q-net (and the target) become the best evaluation's.
  void use_best();
  const LearningCurve& curve() const { return curve_; }
  const nn::Mlp<float>& q_net() const { return q_; }
  long steps() const { return steps_; }

  // Federated averaging: the Q-net takes these weights (an average of the
  // clients'); the target net follows at its next copy, the optimizer's
  // moments and the replay stay this client's.
  void set_q_weights(const nn::Mlp<float>& q) { q_.copy_weights_from(q); }

  Checkpoint checkpoint() const;
  // Throws CheckpointError if it is for another architecture.
  void restore(const Checkpoint& c);

 private:
  void episode();
  void gradient_step();

  DqnConfig config_;
  EnvMaker<DiscreteControlEnv> make_env_;
  std::unique_ptr<DiscreteControlEnv> env_, eval_env_;
  std::uint64_t seed_;
  int obs_size_, actions_;
  nn::Mlp<float> q_, target_;
  nn::Mlp<float> best_;    // keep_best: the net of the best evaluation so far
  double best_eval_ = -1;  // its mean return (returns are never negative here)
  nn::Optimizer optimizer_;
  ReplayBuffer replay_;
  Rng rng_;
  long steps_ = 0, episodes_ = 0;
  LearningCurve curve_;
  // Scratch for a gradient step.
  std::vector<long> batch_;
  std::vector<float> x_, x_next_, q_out_, q_next_, q_next_online_, dq_;
};

}  // namespace arbor::rl
