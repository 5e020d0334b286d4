#include "rl/agents/ddpg.h"

#include <algorithm>
#include <chrono>

#include "core/check.h"
#include "rl/random.h"

namespace arbor::rl {
Ddpg::Ddpg(const DdpgConfig& config, EnvMaker<ContinuousControlEnv> make_env, std::uint64_t seed)
    : config_(config),
      env_(make_env()),
      eval_env_(make_env()),
      seed_(seed),
      obs_size_(static_cast<int>(env_->observation_space().size())),
      act_size_(static_cast<int>(env_->action_space().size())),
      low_(env_->action_space().low()),
      high_(env_->action_space().high()),
      actor_({obs_size_, config.hidden, act_size_, nn::Activation::kRelu, nn::Activation::kTanh}),
      critic_({obs_size_ + act_size_, config.hidden, 1, nn::Activation::kRelu,
               nn::Activation::kLinear}),
      actor_target_(actor_.config()),
      critic_target_(critic_.config()),
      actor_opt_(adam(config.actor_learning_rate), actor_.tensors()),
      critic_opt_(adam(config.critic_learning_rate), critic_.tensors()),
      replay_(config.buffer, obs_size_, act_size_),
      rng_(seed) {
  Rng init(seed ^ 0x51ED270B27D4F8A3ULL);
  actor_.init(init);
  critic_.init(init);
  actor_target_.copy_weights_from(actor_);
  critic_target_.copy_weights_from(critic_);
}

std::vector<double> Ddpg::to_env(std::span<const float> scaled) const {
  std::vector<double> a(scaled.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    a[i] = low_[i] + (static_cast<double>(scaled[i]) + 1) * 0.5 * (high_[i] - low_[i]);
  return a;
}

std::vector<double> Ddpg::act(const std::vector<double>& obs) const {
  std::vector<float> x(obs.size()), a(static_cast<std::size_t>(act_size_));
  to_input(obs, x);
  actor_.predict(x, a);
  return to_env(a);
}

double Ddpg::q_value(const std::vector<double>& obs, const std::vector<double>& action) const {
  std::vector<float> x(obs.size() + action.size());
  to_input(obs, x);
  for (std::size_t i = 0; i < action.size(); ++i)
    x[obs.size() + i] = static_cast<float>(2 * (action[i] - low_[i]) / (high_[i] - low_[i]) - 1);
  float q = 0;
  critic_.predict(x, std::span(&q, 1));
  return q;
}

void Ddpg::train_until(long until) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<float> x(static_cast<std::size_t>(obs_size_)), x2(x.size());
  std::vector<float> a(static_cast<std::size_t>(act_size_));
  long& steps = steps_;
  until = std::min(until, config_.total_steps);
  while (steps < until) {
    std::vector<double> obs = env_->reset(seed_ + static_cast<std::uint64_t>(episodes_++)).first;
    double ret = 0;
    const long begin = steps;
    while (steps < config_.total_steps) {
      to_input(obs, x);
      if (steps < config_.learning_starts) {
        for (float& v : a) v = static_cast<float>(uniform(rng_, -1, 1));
      } else {
        actor_.predict(x, a);
        for (float& v : a)
          v = static_cast<float>(std::clamp(v + config_.noise * normal(rng_), -1.0, 1.0));
      }
      StepResult<std::vector<double>> r = env_->step(to_env(a));
      ++steps;
      ret += r.reward;
      to_input(r.observation, x2);
      replay_.add(x, a, r.reward, x2, r.terminated);
      if (steps > config_.learning_starts && steps % config_.train_freq == 0)
        for (int g = 0; g < config_.gradient_steps; ++g) gradient_step();
      if (config_.eval_every > 0 && steps % config_.eval_every == 0) {
        const auto ev = evaluate<ContinuousControlEnv>(
            *eval_env_, [this](const std::vector<double>& o) { return act(o); },
            config_.eval_episodes, seed_ + kEvalSeedOffset);
        curve_.eval_step.push_back(steps);
        curve_.eval_mean.push_back(ev.mean);
      }
      if (r.terminated || r.truncated) break;
      obs = std::move(r.observation);
    }
    curve_.add_episode(steps, ret, steps - begin);
  }
  curve_.steps = steps;
  curve_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Checkpoint Ddpg::checkpoint() const {
  Checkpoint c;
  save(c, "actor.", actor_);
  save(c, "critic.", critic_);
  save(c, "actor_target.", actor_target_);
  save(c, "critic_target.", critic_target_);
  save(c, "actor_adam.", actor_opt_);
  save(c, "critic_adam.", critic_opt_);
  save(c, "rng", rng_);
  c.put("counters", std::vector<std::uint64_t>{static_cast<std::uint64_t>(steps_),
                                               static_cast<std::uint64_t>(episodes_)});
  replay_.save(c, "replay.");
  save(c, "curve.", curve_);
  return c;
}

void Ddpg::restore(const Checkpoint& c) {
  rl::restore(c, "actor.", actor_);
  rl::restore(c, "critic.", critic_);
  rl::restore(c, "actor_target.", actor_target_);
  rl::restore(c, "critic_target.", critic_target_);
  rl::restore(c, "actor_adam.", actor_opt_);
  rl::restore(c, "critic_adam.", critic_opt_);
  rl::restore(c, "rng", rng_);
  const auto counters = c.words("counters", 2);
  steps_ = static_cast<long>(counters[0]);
  episodes_ = static_cast<long>(counters[1]);
  replay_.load(c, "replay.");
  rl::restore(c, "curve.", curve_);
}

void Ddpg::gradient_step() {
  const int n = config_.batch, d = obs_size_, m = act_size_;
  const auto rows = static_cast<std::size_t>(n);
  replay_.sample(n, rng_, batch_);
  s_.resize(rows * d);
  s2_.resize(rows * d);
  a_.resize(rows * m);
  sa_.resize(rows * (d + m));
  s2a2_.resize(rows * (d + m));
  for (int k = 0; k < n; ++k) {
    const long i = batch_[static_cast<std::size_t>(k)];
    std::copy_n(replay_.obs(i).data(), d, s_.begin() + k * d);
    std::copy_n(replay_.next(i).data(), d, s2_.begin() + k * d);
    std::copy_n(replay_.action(i).data(), m, a_.begin() + k * m);
    std::copy_n(replay_.obs(i).data(), d, sa_.begin() + k * (d + m));
    std::copy_n(replay_.action(i).data(), m, sa_.begin() + k * (d + m) + d);
  }
  // Critic: y = r + gamma Q'(s', mu'(s')) unless terminated.
  a2_.resize(rows * m);
  actor_target_.forward(s2_, n, a2_);
  for (int k = 0; k < n; ++k) {
    std::copy_n(s2_.begin() + k * d, d, s2a2_.begin() + k * (d + m));
    std::copy_n(a2_.begin() + k * m, m, s2a2_.begin() + k * (d + m) + d);
  }
  q2_.resize(rows);
  critic_target_.forward(s2a2_, n, q2_);
  q_.resize(rows);
  critic_.forward(sa_, n, q_);
  dq_.resize(rows);
  for (int k = 0; k < n; ++k) {
    const long i = batch_[static_cast<std::size_t>(k)];
    const auto r = static_cast<std::size_t>(k);
    const double y = td_target(replay_.reward(i), q2_[r], replay_.terminated(i), config_.gamma);
    dq_[r] = static_cast<float>(2 * (q_[r] - y) / n);
  }
  critic_.zero_grad();
  critic_.backward(dq_);
  critic_opt_.step(critic_.tensors());
  // Actor: ascend Q(s, mu(s)) through the critic's gradient by the action.
  actor_.forward(s_, n, a_);
  for (int k = 0; k < n; ++k) std::copy_n(a_.begin() + k * m, m, sa_.begin() + k * (d + m) + d);
  critic_.forward(sa_, n, q_);
  std::fill(dq_.begin(), dq_.end(), -1.0f / n);
  dsa_.resize(sa_.size());
  critic_.backward(dq_, dsa_);
  da_.resize(a_.size());
  for (int k = 0; k < n; ++k) std::copy_n(dsa_.begin() + k * (d + m) + d, m, da_.begin() + k * m);
  actor_.zero_grad();
  actor_.backward(da_);
  actor_opt_.step(actor_.tensors());
  actor_target_.soft_update(actor_, config_.tau);
  critic_target_.soft_update(critic_, config_.tau);
}

}  // namespace arbor::rl
