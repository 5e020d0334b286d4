// What the deep-RL agents share: the environment types they take, the
// learning curve they return, greedy evaluation, and the small pieces of
// arithmetic every algorithm repeats (observations as float inputs, the
// categorical policy, bootstrapped targets).
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "core/rng.h"
#include "nn/mlp.h"
#include "nn/optimizer.h"
#include "rl/checkpoint.h"
#include "rl/env.h"

namespace arbor::rl {

using DiscreteControlEnv = Env<Box, Discrete>;
using ContinuousControlEnv = Env<Box, Box>;
// Each agent builds the environments it needs (one, or one per worker).
template <class E>
using EnvMaker = std::function<std::unique_ptr<E>()>;

struct LearningCurve {
  // One entry per finished training episode: the environment step at which
  // it ended, its return and its length.
  std::vector<long> episode_end;
  std::vector<double> episode_return;
  std::vector<long> episode_length;
  // Periodic greedy evaluations: step, mean return.
  std::vector<long> eval_step;
  std::vector<double> eval_mean;
  long steps = 0;
  double seconds = 0;

  void add_episode(long at, double ret, long length) {
    episode_end.push_back(at);
    episode_return.push_back(ret);
    episode_length.push_back(length);
  }
  // The first evaluation at or above the threshold (-1: none).
  long first_eval_at(double threshold) const;
};

struct Evaluation {
  double mean = 0, stddev = 0;
  std::vector<double> returns;
};

// Episodes k = 0..n-1 reset with seed + k; the policy maps an observation
// to an action. Throws SpaceError if the policy answers out of the space.
template <class E>
Evaluation evaluate(E& env,
                    const std::function<typename E::Action(const std::vector<double>&)>& policy,
                    int episodes, std::uint64_t seed) {
  Evaluation ev;
  for (int k = 0; k < episodes; ++k) {
    auto obs = env.reset(seed + static_cast<std::uint64_t>(k)).first;
    double ret = 0;
    while (true) {
      auto r = env.step(policy(obs));
      ret += r.reward;
      if (r.terminated || r.truncated) break;
      obs = std::move(r.observation);
    }
    ev.returns.push_back(ret);
  }
  double sum = 0, sq = 0;
  for (double r : ev.returns) sum += r;
  ev.mean = sum / episodes;
  for (double r : ev.returns) sq += (r - ev.mean) * (r - ev.mean);
  ev.stddev = std::sqrt(sq / episodes);
  return ev;
}

// Evaluation episodes use their own seeds, far from the training ones.
inline constexpr std::uint64_t kEvalSeedOffset = 1'000'000'007ULL;

inline void to_input(const std::vector<double>& obs, std::span<float> out) {
  for (std::size_t i = 0; i < obs.size(); ++i) out[i] = static_cast<float>(obs[i]);
}

// The one-step bootstrapped target. A terminated episode has no future; a
// truncated one (a time limit) does: next_value must then be the value of
// the final observation, not of the next episode's first.
inline double td_target(double reward, double next_value, bool terminated, double gamma) {
  return terminated ? reward : reward + gamma * next_value;
}

// Softmax of logits into probs (max-shifted).
void softmax(std::span<const float> logits, std::span<float> probs);
// An index drawn from probs.
int sample_categorical(std::span<const float> probs, Rng& rng);
// The first index of the largest logit.
int argmax(std::span<const float> values);

// Adam with a constant rate and optional global-norm clipping.
nn::OptimizerConfig adam(double learning_rate, double clip_norm = 0);

// The parts of an agent a checkpoint carries, each under a name prefix.
// restore() throws CheckpointError for a missing entry or another shape.
void save(Checkpoint& c, const std::string& prefix, const nn::Mlp<float>& net);
void restore(const Checkpoint& c, const std::string& prefix, nn::Mlp<float>& net);
void save(Checkpoint& c, const std::string& prefix, const nn::Optimizer& opt);
void restore(const Checkpoint& c, const std::string& prefix, nn::Optimizer& opt);
void save(Checkpoint& c, const std::string& prefix, const LearningCurve& curve);
void restore(const Checkpoint& c, const std::string& prefix, LearningCurve& curve);

}  // namespace arbor::rl
