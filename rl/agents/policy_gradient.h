// Policy-gradient agents with a categorical policy (Sutton & Barto ch. 13;
// Mnih et al. 2016; Schulman et al. 2017), each with its own actor MLP and
// critic MLP:
//   reinforce      Monte Carlo policy gradient, with or without the critic
//                  as a baseline; one update per `episodes_per_update`
//                  episodes
//   actor_critic   one-step actor-critic, the TD error as the advantage,
//                  an update every step
//   a2c            synchronous advantage actor-critic over `envs` copies,
//                  n-step returns with GAE
//   a3c            asynchronous: `threads` workers, each with its own copy of
//                  the environment and of the nets, push gradients to the
//                  shared nets; the pushes take a short lock in a fixed
//                  round-robin order, so a seed and a thread count give
//                  the same run while the rollouts and gradients overlap
//   ppo            the clipped surrogate with GAE, epochs of minibatches
//   ppo_self_play  PPO on a two-player turn game, one policy playing both
//                  sides, illegal actions masked out of its softmax
//   trpo           the natural-gradient step (conjugate gradient on exact
//                  Fisher-vector products) scaled to a KL radius, checked by
//                  a backtracking line search; the critic by Adam
// Truncated episodes bootstrap from the critic's value of their final
// observation (added to the last reward, as Stable-Baselines3 does);
// terminated ones do not.
#pragma once

#include <functional>
#include <vector>

#include "nn/mlp.h"
#include "rl/agents/deep.h"
#include "rl/multi_agent.h"

namespace arbor::rl {

struct PolicyGradientConfig {
  std::vector<int> hidden{64, 64};
  nn::Activation activation = nn::Activation::kTanh;
  double learning_rate = 7e-4;        // the actor's
  double value_learning_rate = 7e-4;  // the critic's
  bool anneal = false;  // the rates (and PPO's clip) fall linearly to 0 over the steps
  double gamma = 0.99;
  double gae_lambda = 1.0;
  double entropy_coef = 0.0;
  double max_grad_norm = 0.5;  // per net, 0: none
  double policy_output_gain = 0.01;
  long total_steps = 100000;
  long eval_every = 0;
  int eval_episodes = 10;
  bool baseline = true;              // REINFORCE
  int episodes_per_update = 1;       // REINFORCE: episodes averaged in one step
  int envs = 8;                      // A2C, PPO
  int n_steps = 5;                   // A2C, A3C, PPO: steps per environment per update
  int threads = 2;                   // A3C
  int epochs = 10;                   // PPO
  int minibatch = 64;                // PPO
  double clip = 0.2;                 // PPO
  bool normalize_advantages = true;  // PPO, TRPO
  double max_kl = 0.01;              // TRPO: the trust region
  int cg_iterations = 10;            // TRPO
  double cg_damping = 0.1;           // TRPO: F + damping I
  int line_search_steps = 10;        // TRPO: each shrinking the step by 0.8
  int critic_epochs = 20;            // TRPO: passes over the batch per iteration
  // ppo_self_play: this share of moves is drawn uniformly among the legal
  // ones and not learnt from, so that the policy meets positions its own
  // play would not reach (a self-play policy that only meets itself draws
  // itself and cannot punish a weak opponent's moves).
  double random_move_share = 0.0;
  // ppo_self_play: this share of games is played against a past self (the
  // actor as it was, one of the last `past_selves` snapshots taken every
  // `snapshot_every` updates), whose moves are not learnt from: a side that
  // loses every game to the current self can still learn against weaker
  // ones what its moves are worth.
  double past_opponent_share = 0.0;
  int snapshot_every = 5;
  int past_selves = 20;
};

// Stopping and resuming an on-policy run exactly (REINFORCE, A2C, PPO,
// TRPO): a run given `resume` continues from that checkpoint (written by the
// same agent, config and seed); with `stop_after` > 0 it stops at the first
// update boundary at or past that many environment steps and writes its
// whole state (nets, optimizers, random streams, the environments'
// episodes under way, the curve) to `save`. Resumed, the run gives the
// same weights and the same curve as a run never stopped.
struct RunCheckpoint {
  const Checkpoint* resume = nullptr;
  long stop_after = 0;
  Checkpoint* save = nullptr;
};

class PolicyValueNets {
 public:
  PolicyValueNets(int obs_size, int actions, const PolicyGradientConfig& config, Rng& init);
  int greedy(const std::vector<double>& obs) const;
  double value(const std::vector<double>& obs) const;

  nn::Mlp<float> actor, critic;
  nn::Optimizer actor_opt, critic_opt;
};

struct PolicyGradientResult {
  LearningCurve curve;
  PolicyValueNets nets;
};

PolicyGradientResult reinforce(const PolicyGradientConfig& config,
                               const EnvMaker<DiscreteControlEnv>& make_env, std::uint64_t seed,
                               const RunCheckpoint& checkpoint = {});
PolicyGradientResult actor_critic(const PolicyGradientConfig& config,
                                  const EnvMaker<DiscreteControlEnv>& make_env, std::uint64_t seed);
PolicyGradientResult a2c(const PolicyGradientConfig& config,
                         const EnvMaker<DiscreteControlEnv>& make_env, std::uint64_t seed,
                         const RunCheckpoint& checkpoint = {});
PolicyGradientResult a3c(const PolicyGradientConfig& config,
                         const EnvMaker<DiscreteControlEnv>& make_env, std::uint64_t seed);
PolicyGradientResult ppo(const PolicyGradientConfig& config,
                         const EnvMaker<DiscreteControlEnv>& make_env, std::uint64_t seed,
                         const RunCheckpoint& checkpoint = {});
// PPO for continuous actions: a Gaussian policy whose mean is the actor's
// output and whose log standard deviation is one learnt number per action
// dimension (state-independent, starting at 0); actions are clipped to the
// space's bounds when stepped, the log-probabilities use the unclipped draw.
struct GaussianPolicyResult {
  LearningCurve curve;
  PolicyValueNets nets;
  std::vector<float> log_std;
  std::vector<double> low, high;
  // The mean action, clipped to the bounds.
  std::vector<double> act(const std::vector<double>& obs) const;
};
GaussianPolicyResult ppo_gaussian(const PolicyGradientConfig& config,
                                  const EnvMaker<ContinuousControlEnv>& make_env,
                                  std::uint64_t seed);

PolicyGradientResult trpo(const PolicyGradientConfig& config,
                          const EnvMaker<DiscreteControlEnv>& make_env, std::uint64_t seed,
                          const RunCheckpoint& checkpoint = {});

// PPO by self-play on a two-player zero-sum turn game (a TurnEnv with
// action masks, such as BoardGameEnv): one policy and one critic play both
// sides, each seeing the game from its own side. A side's moves are its own
// trajectory, rewarded by its result at the end; GAE runs over that side's
// turns (its gamma and lambda per own move). `envs` games are played per
// update, until `total_steps` moves in all; the rate schedule, clip,
// epochs, minibatches, entropy bonus and advantage normalisation are PPO's
// as above; random_move_share and past_opponent_share widen what the
// policy meets. The curve's episodes are the games, player 0's return each.
// `after_update` (if set) sees the nets and the moves so far after every
// update.
using TurnControlEnv = TurnEnv<Box, Discrete>;
PolicyGradientResult ppo_self_play(
    const PolicyGradientConfig& config, const EnvMaker<TurnControlEnv>& make_env,
    std::uint64_t seed,
    const std::function<void(long steps, const PolicyValueNets& nets)>& after_update = {});

// The most probable legal action of the policy (mask over its actions).
int masked_greedy(const PolicyValueNets& nets, const std::vector<double>& obs,
                  const std::vector<char>& mask);

}  // namespace arbor::rl
