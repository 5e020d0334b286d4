#include "rl/agents/dqn.h"

#include <algorithm>
#include <chrono>

#include "core/check.h"

namespace arbor::rl {
Dqn::Dqn(const DqnConfig& config, EnvMaker<DiscreteControlEnv> make_env, std::uint64_t seed)
    : config_(config),
      make_env_(std::move(make_env)),
      env_(make_env_()),
      eval_env_(make_env_()),
      seed_(seed),
      obs_size_(static_cast<int>(env_->observation_space().size())),
      actions_(static_cast<int>(env_->action_space().n())),
      q_({obs_size_, config.hidden, actions_, nn::Activation::kRelu, nn::Activation::kLinear}),
      target_(q_.config()),
      best_(q_.config()),
      optimizer_(adam(config.learning_rate, config.max_grad_norm), q_.tensors()),
      replay_(config.buffer, obs_size_),
      rng_(seed) {
  Rng init(seed ^ 0x51ED270B27D4F8A3ULL);
  q_.init(init);
  target_.copy_weights_from(q_);
}

double Dqn::epsilon() const {
  const double span = config_.exploration_fraction * static_cast<double>(config_.total_steps);
  const double progress = span > 0 ? std::min(1.0, static_cast<double>(steps_) / span) : 1.0;
  return config_.exploration_initial +
         progress * (config_.exploration_final - config_.exploration_initial);
}

int Dqn::greedy(const std::vector<double>& obs) const {
  std::vector<float> x(obs.size()), q(static_cast<std::size_t>(actions_));
  to_input(obs, x);
  q_.predict(x, q);
  return argmax(q);
}

double Dqn::q_value(const std::vector<double>& obs, int action) const {
  std::vector<float> x(obs.size()), q(static_cast<std::size_t>(actions_));
  to_input(obs, x);
  q_.predict(x, q);
  return q[static_cast<std::size_t>(action)];
}

void Dqn::train_until(long steps) {
  const auto start = std::chrono::steady_clock::now();
  const long until = std::min(steps, config_.total_steps);
  while (steps_ < until) episode();
  curve_.steps = steps_;
  curve_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void Dqn::use_best() {
  ARBOR_CHECK(config_.keep_best);
  if (best_eval_ < 0) return;  // never evaluated: the net is the only one
  q_.copy_weights_from(best_);
  target_.copy_weights_from(best_);
}

void Dqn::episode() {
  std::vector<double> obs = env_->reset(seed_ + static_cast<std::uint64_t>(episodes_)).first;
  ++episodes_;
  std::vector<float> x(static_cast<std::size_t>(obs_size_)), x_next(x.size());
  std::vector<float> q(static_cast<std::size_t>(actions_));
  double ret = 0;
  const long begin = steps_;
  while (steps_ < config_.total_steps) {
    to_input(obs, x);
    int action;
    if (rng_.uniform_double() < epsilon()) {
      action = static_cast<int>(rng_.uniform(static_cast<std::uint32_t>(actions_)));
    } else {
      q_.predict(x, q);
      action = argmax(q);
    }
    StepResult<std::vector<double>> r = env_->step(action);
    ++steps_;
    ret += r.reward;
    to_input(r.observation, x_next);
    const float stored = static_cast<float>(action);
    replay_.add(x, std::span(&stored, 1), r.reward, x_next, r.terminated);
    if (steps_ % config_.target_update_interval == 0) target_.copy_weights_from(q_);
    if (steps_ > config_.learning_starts && steps_ % config_.train_freq == 0)
      for (int g = 0; g < config_.gradient_steps; ++g) gradient_step();
    if (config_.eval_every > 0 && steps_ % config_.eval_every == 0) {
      const auto ev = evaluate<DiscreteControlEnv>(
          *eval_env_, [this](const std::vector<double>& o) { return std::int64_t{greedy(o)}; },
          config_.eval_episodes, seed_ + kEvalSeedOffset);
      curve_.eval_step.push_back(steps_);
      curve_.eval_mean.push_back(ev.mean);
      if (config_.keep_best && ev.mean > best_eval_) {
        best_eval_ = ev.mean;
        best_.copy_weights_from(q_);
      }
    }
    if (r.terminated || r.truncated) {
      curve_.add_episode(steps_, ret, steps_ - begin);
      return;
    }
    obs = std::move(r.observation);
  }
}

void Dqn::gradient_step() {
  const int n = config_.batch, a = actions_;
  replay_.sample(n, rng_, batch_);
  x_.resize(static_cast<std::size_t>(n) * obs_size_);
  x_next_.resize(x_.size());
  for (int k = 0; k < n; ++k) {
    const long i = batch_[static_cast<std::size_t>(k)];
    std::copy_n(replay_.obs(i).data(), obs_size_, x_.begin() + k * obs_size_);
    std::copy_n(replay_.next(i).data(), obs_size_, x_next_.begin() + k * obs_size_);
  }
  q_next_.resize(static_cast<std::size_t>(n) * a);
  target_.forward(x_next_, n, q_next_);
  if (config_.double_dqn) {
    q_next_online_.resize(q_next_.size());
    q_.forward(x_next_, n, q_next_online_);
  }
  q_out_.resize(q_next_.size());
  q_.forward(x_, n, q_out_);
  dq_.assign(q_out_.size(), 0.0f);
  for (int k = 0; k < n; ++k) {
    const long i = batch_[static_cast<std::size_t>(k)];
    const std::span<const float> next(q_next_.data() + k * a, static_cast<std::size_t>(a));
    // Double DQN: the online net chooses the next action, the target net values it.
    const int best = config_.double_dqn
                         ? argmax(std::span<const float>(q_next_online_.data() + k * a,
                                                         static_cast<std::size_t>(a)))
                         : argmax(next);
    const double y = td_target(replay_.reward(i), next[static_cast<std::size_t>(best)],
                               replay_.terminated(i), config_.gamma);
    const int act = static_cast<int>(replay_.action(i)[0]);
    const double delta = q_out_[static_cast<std::size_t>(k * a + act)] - y;
    const double grad = config_.huber ? std::clamp(delta, -1.0, 1.0) : 2 * delta;
    dq_[static_cast<std::size_t>(k * a + act)] = static_cast<float>(grad / n);
  }
  q_.zero_grad();
  q_.backward(dq_);
  optimizer_.step(q_.tensors());
}

Checkpoint Dqn::checkpoint() const {
  Checkpoint c;
  save(c, "q.", q_);
  save(c, "target.", target_);
  save(c, "adam.", optimizer_);
  save(c, "rng", rng_);
  c.put("counters", std::vector<std::uint64_t>{static_cast<std::uint64_t>(steps_),
                                               static_cast<std::uint64_t>(episodes_)});
  replay_.save(c, "replay.");
  save(c, "curve.", curve_);
  if (config_.keep_best) {
    save(c, "best.", best_);
    c.put("best_eval", std::vector<double>{best_eval_});
  }
  return c;
}

void Dqn::restore(const Checkpoint& c) {
  rl::restore(c, "q.", q_);
  rl::restore(c, "target.", target_);
  rl::restore(c, "adam.", optimizer_);
  rl::restore(c, "rng", rng_);
  const auto counters = c.words("counters", 2);
  steps_ = static_cast<long>(counters[0]);
  episodes_ = static_cast<long>(counters[1]);
  replay_.load(c, "replay.");
  rl::restore(c, "curve.", curve_);
  if (config_.keep_best) {
    rl::restore(c, "best.", best_);
    best_eval_ = c.doubles("best_eval", 1)[0];
  }
}

}  // namespace arbor::rl
