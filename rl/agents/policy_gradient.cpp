#include "rl/agents/policy_gradient.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <numeric>
#include <thread>
#include <tuple>

#include "core/check.h"
#include "rl/random.h"

namespace arbor::rl {
namespace {

// With `anneal`, the rates fall linearly to 0 over the run's environment
// steps, as Stable-Baselines3's linear schedules do.
double rate_scale(const PolicyGradientConfig& c, long steps) {
  if (!c.anneal) return 1.0;
  return std::max(0.0, 1.0 - static_cast<double>(steps) / static_cast<double>(c.total_steps));
}

// Transitions gathered for one update, row-major observations.
struct Batch {
  int obs_size = 0;
  std::vector<float> obs;
  std::vector<int> actions;           // categorical policies
  std::vector<float> action_vectors;  // Gaussian policies, row-major, unclipped
  std::vector<float> advantages, returns, old_logp;
  // Legal actions, row-major (actions a row); empty: every action is.
  std::vector<char> masks;
  std::size_t size() const { return returns.size(); }
  void clear() {
    masks.clear();
    obs.clear();
    actions.clear();
    action_vectors.clear();
    advantages.clear();
    returns.clear();
    old_logp.clear();
  }
};

enum class Surrogate { kVanilla, kClipped };

// The rows' observations, row-major.
std::vector<float> gather_obs(const Batch& b, std::span<const std::size_t> rows) {
  const int d = b.obs_size;
  std::vector<float> x(rows.size() * static_cast<std::size_t>(d));
  for (std::size_t k = 0; k < rows.size(); ++k)
    std::copy_n(b.obs.begin() + static_cast<long>(rows[k]) * d, d,
                x.begin() + static_cast<long>(k) * d);
  return x;
}

// The critic's gradient of half the mean squared error to the returns.
void critic_gradient(PolicyValueNets& nets, const Batch& b, std::span<const std::size_t> rows,
                     const std::vector<float>& x) {
  const auto n = static_cast<int>(rows.size());
  std::vector<float> v(rows.size()), dv(rows.size());
  nets.critic.forward(x, n, v);
  for (std::size_t k = 0; k < rows.size(); ++k) dv[k] = (v[k] - b.returns[rows[k]]) / n;
  nets.critic.zero_grad();
  nets.critic.backward(dv);
}

// Mean and standard deviation of the rows' advantages.
std::pair<double, double> advantage_moments(const Batch& b, std::span<const std::size_t> rows) {
  const auto n = static_cast<double>(rows.size());
  double mean = 0, sq = 0;
  for (std::size_t r : rows) mean += b.advantages[r] / n;
  for (std::size_t r : rows) sq += (b.advantages[r] - mean) * (b.advantages[r] - mean);
  return {mean, std::sqrt(sq / std::max(1.0, n - 1))};
}

// The multiplier of d log pi in the policy loss: -A for the vanilla
// gradient; PPO's clipped surrogate passes the ratio-weighted advantage
// only where the min picks the unclipped term.
double surrogate_weight(Surrogate surrogate, double adv, double logp, double old_logp,
                        double clip) {
  if (surrogate == Surrogate::kVanilla) return adv;
  const double ratio = std::exp(logp - old_logp);
  const double clipped = std::clamp(ratio, 1 - clip, 1 + clip);
  return ratio * adv <= clipped * adv ? ratio * adv : 0.0;
}

// One gradient step of both nets on the rows `rows` of the batch: the policy
// by -A log pi (or PPO's clipped ratio) minus entropy, the critic by half
// the squared error to the return. Returns the mean approximate KL.
void update(PolicyValueNets& nets, const Batch& b, std::span<const std::size_t> rows,
            Surrogate surrogate, double clip, double entropy_coef, bool normalize) {
  const int n = static_cast<int>(rows.size());
  const int a = nets.actor.config().outputs;
  const std::vector<float> x = gather_obs(b, rows);
  std::vector<float> logits(static_cast<std::size_t>(n) * a), dlogits(logits.size());
  nets.actor.forward(x, n, logits);
  if (!b.masks.empty())
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < a; ++j)
        if (!b.masks[rows[static_cast<std::size_t>(k)] * static_cast<std::size_t>(a) +
                     static_cast<std::size_t>(j)])
          logits[static_cast<std::size_t>(k * a + j)] = -std::numeric_limits<float>::infinity();
  const auto [mean, sd] = advantage_moments(b, rows);
  std::vector<float> p(static_cast<std::size_t>(a));
  for (int k = 0; k < n; ++k) {
    const std::size_t r = rows[static_cast<std::size_t>(k)];
    softmax(std::span<const float>(logits.data() + k * a, static_cast<std::size_t>(a)), p);
    const int act = b.actions[r];
    const double adv = normalize ? (b.advantages[r] - mean) / (sd + 1e-8) : b.advantages[r];
    const double logp = std::log(std::max(p[static_cast<std::size_t>(act)], 1e-30f));
    const double weight = surrogate_weight(
        surrogate, adv, logp, surrogate == Surrogate::kClipped ? b.old_logp[r] : 0, clip);
    double entropy = 0;
    for (float q : p) entropy -= q > 0 ? q * std::log(q) : 0;
    for (int j = 0; j < a; ++j) {
      const double pj = p[static_cast<std::size_t>(j)];
      const double dlogp = (j == act ? 1.0 : 0.0) - pj;
      const double dentropy = pj > 0 ? -pj * (std::log(pj) + entropy) : 0.0;
      dlogits[static_cast<std::size_t>(k * a + j)] =
          static_cast<float>((-weight * dlogp - entropy_coef * dentropy) / n);
    }
  }
  nets.actor.zero_grad();
  nets.actor.backward(dlogits);
  critic_gradient(nets, b, rows, x);
}

void set_rate_scale(PolicyValueNets& nets, double scale) {
  nets.actor_opt.set_rate_scale(scale);
  nets.critic_opt.set_rate_scale(scale);
}

void step_optimizers(PolicyValueNets& nets) {
  nets.actor_opt.step(nets.actor.tensors());
  nets.critic_opt.step(nets.critic.tensors());
}

struct Sampled {
  int action;
  float logp, value;
};

Sampled sample(const PolicyValueNets& nets, std::span<const float> x, Rng& rng) {
  thread_local std::vector<float> logits, p;
  logits.resize(static_cast<std::size_t>(nets.actor.config().outputs));
  p.resize(logits.size());
  nets.actor.predict(x, logits);
  softmax(logits, p);
  const int action = sample_categorical(p, rng);
  float v = 0;
  nets.critic.predict(x, std::span(&v, 1));
  return {action, std::log(std::max(p[static_cast<std::size_t>(action)], 1e-30f)), v};
}

float value_of(const PolicyValueNets& nets, const std::vector<double>& obs) {
  thread_local std::vector<float> x;
  x.resize(obs.size());
  to_input(obs, x);
  float v = 0;
  nets.critic.predict(x, std::span(&v, 1));
  return v;
}

// Evaluations at every multiple of eval_every that `steps` has passed.
template <class E = DiscreteControlEnv>
class EvaluationSchedule {
 public:
  using Policy = std::function<typename E::Action(const std::vector<double>&)>;
  EvaluationSchedule(const PolicyGradientConfig& c, const EnvMaker<E>& make_env, std::uint64_t seed)
      : every_(c.eval_every), episodes_(c.eval_episodes), seed_(seed + kEvalSeedOffset) {
    if (every_ > 0) env_ = make_env();
  }
  void at(long steps, const Policy& policy, LearningCurve& curve) {
    if (every_ <= 0) return;
    while (next_ + every_ <= steps) {
      next_ += every_;
      const auto ev = evaluate<E>(*env_, policy, episodes_, seed_);
      curve.eval_step.push_back(next_);
      curve.eval_mean.push_back(ev.mean);
    }
  }
  void at(long steps, const PolicyValueNets& nets, LearningCurve& curve) {
    at(
        steps, [&](const std::vector<double>& o) { return std::int64_t{nets.greedy(o)}; }, curve);
  }
  // The step of the last evaluation, for a checkpoint.
  long next() const { return next_; }
  void set_next(long next) { next_ = next; }

 private:
  long every_;
  int episodes_;
  std::uint64_t seed_;
  long next_ = 0;
  std::unique_ptr<E> env_;
};

template <class A>
struct Drawn {
  A action;  // what the environment gets
  float logp, value;
};

// The categorical policy for Rollouts: draws from the actor's softmax and
// records the action index in the batch.
struct CategoricalPolicy {
  const PolicyValueNets& nets;
  Drawn<std::int64_t> draw(std::span<const float> x, Rng& rng, Batch& b) const {
    const Sampled s = sample(nets, x, rng);
    b.actions.push_back(s.action);
    return {s.action, s.logp, s.value};
  }
};

// `envs` copies stepped in lockstep, reset in the same step when an episode
// ends, with their episode statistics. The policy draws the actions.
template <class E = DiscreteControlEnv>
class Rollouts {
 public:
  Rollouts(const EnvMaker<E>& make_env, int count, std::uint64_t seed) : seed_(seed) {
    for (int i = 0; i < count; ++i) {
      envs_.push_back(make_env());
      obs_.push_back(envs_.back()->reset(next_seed()).first);
    }
    returns_.assign(envs_.size(), 0.0);
    lengths_.assign(envs_.size(), 0);
    obs_size_ = static_cast<int>(envs_[0]->observation_space().size());
  }

  // n_steps steps of every copy into the batch, GAE advantages included.
  void collect(const PolicyValueNets& nets, const PolicyGradientConfig& c, Rng& rng, Batch& b,
               long& steps, LearningCurve& curve) {
    collect(CategoricalPolicy{nets}, nets, c, rng, b, steps, curve);
  }
  template <class Policy>
  void collect(const Policy& policy, const PolicyValueNets& nets, const PolicyGradientConfig& c,
               Rng& rng, Batch& b, long& steps, LearningCurve& curve) {
    const std::size_t e = envs_.size();
    const auto t_max = static_cast<std::size_t>(c.n_steps);
    b.clear();
    b.obs_size = obs_size_;
    std::vector<float> rewards(t_max * e), values(t_max * e), dones(t_max * e);
    std::vector<float> x(static_cast<std::size_t>(obs_size_));
    std::vector<std::vector<float>> obs_rows(t_max * e);
    for (std::size_t t = 0; t < t_max; ++t)
      for (std::size_t i = 0; i < e; ++i) {
        to_input(obs_[i], x);
        const auto s = policy.draw(x, rng, b);
        StepResult<std::vector<double>> r = envs_[i]->step(s.action);
        ++steps;
        const std::size_t k = t * e + i;
        obs_rows[k] = x;
        b.old_logp.push_back(s.logp);
        values[k] = s.value;
        rewards[k] = static_cast<float>(r.reward);
        returns_[i] += r.reward;
        if (r.truncated && !r.terminated)
          rewards[k] += static_cast<float>(c.gamma * value_of(nets, r.observation));
        dones[k] = r.terminated || r.truncated;
        if (r.terminated || r.truncated) {
          curve.add_episode(steps, returns_[i], lengths_[i] + 1);
          returns_[i] = 0;
          lengths_[i] = 0;
          obs_[i] = envs_[i]->reset(next_seed()).first;
        } else {
          obs_[i] = std::move(r.observation);
          ++lengths_[i];
        }
      }
    for (const auto& row : obs_rows) b.obs.insert(b.obs.end(), row.begin(), row.end());
    b.advantages.assign(t_max * e, 0.0f);
    b.returns.assign(t_max * e, 0.0f);
    for (std::size_t i = 0; i < e; ++i) {
      double next_value = value_of(nets, obs_[i]), gae = 0;
      for (std::size_t t = t_max; t-- > 0;) {
        const std::size_t k = t * e + i;
        const double live = 1.0 - dones[k];
        const double delta = rewards[k] + c.gamma * next_value * live - values[k];
        gae = delta + c.gamma * c.gae_lambda * live * gae;
        b.advantages[k] = static_cast<float>(gae);
        b.returns[k] = static_cast<float>(gae + values[k]);
        next_value = values[k];
      }
    }
  }

  // Every copy's episode under way, its observation, return and length so
  // far, and the episode counter that seeds the resets.
  void save(Checkpoint& c) const {
    for (std::size_t i = 0; i < envs_.size(); ++i) {
      const std::string p = "rollouts." + std::to_string(i) + ".";
      envs_[i]->save(c, p);
      c.put(p + "obs", std::span<const double>(obs_[i]));
    }
    c.put("rollouts.returns", std::span<const double>(returns_));
    std::vector<std::uint64_t> lengths(lengths_.begin(), lengths_.end());
    c.put("rollouts.lengths", std::span<const std::uint64_t>(lengths));
    c.put("rollouts.episodes", episodes_);
  }
  void restore(const Checkpoint& c) {
    for (std::size_t i = 0; i < envs_.size(); ++i) {
      const std::string p = "rollouts." + std::to_string(i) + ".";
      envs_[i]->restore(c, p);
      obs_[i] = c.doubles(p + "obs", obs_[i].size());
    }
    returns_ = c.doubles("rollouts.returns", envs_.size());
    const auto lengths = c.words("rollouts.lengths", envs_.size());
    lengths_.assign(lengths.begin(), lengths.end());
    episodes_ = c.word("rollouts.episodes");
  }

 private:
  std::uint64_t next_seed() { return seed_ + episodes_++; }
  std::vector<std::unique_ptr<E>> envs_;
  std::vector<std::vector<double>> obs_;
  std::vector<double> returns_;
  std::vector<long> lengths_;
  std::uint64_t seed_, episodes_ = 0;
  int obs_size_ = 0;
};

std::vector<std::size_t> all_rows(std::size_t n) {
  std::vector<std::size_t> rows(n);
  std::iota(rows.begin(), rows.end(), 0);
  return rows;
}

// What every on-policy agent carries between updates; `counter` is the
// agent's own (PPO's update index, REINFORCE's episode index).
void save_run(Checkpoint& c, const PolicyValueNets& nets, const Rng& rng, long steps,
              std::uint64_t counter, const LearningCurve& curve, long next_eval) {
  save(c, "actor.", nets.actor);
  save(c, "critic.", nets.critic);
  save(c, "actor_opt.", nets.actor_opt);
  save(c, "critic_opt.", nets.critic_opt);
  save(c, "rng", rng);
  c.put("steps", static_cast<std::uint64_t>(steps));
  c.put("counter", counter);
  save(c, "curve.", curve);
  c.put("next_eval", static_cast<std::uint64_t>(next_eval));
}

void restore_run(const Checkpoint& c, PolicyValueNets& nets, Rng& rng, long& steps,
                 std::uint64_t& counter, LearningCurve& curve, long& next_eval) {
  restore(c, "actor.", nets.actor);
  restore(c, "critic.", nets.critic);
  restore(c, "actor_opt.", nets.actor_opt);
  restore(c, "critic_opt.", nets.critic_opt);
  restore(c, "rng", rng);
  steps = static_cast<long>(c.word("steps"));
  counter = c.word("counter");
  restore(c, "curve.", curve);
  next_eval = static_cast<long>(c.word("next_eval"));
}

// The run's checkpoint at an update boundary: true if the run stops here.
template <class Schedule>
bool stop_here(const RunCheckpoint& rc, const PolicyValueNets& nets, const Rng& rng, long steps,
               std::uint64_t counter, LearningCurve& curve, const Schedule& evaluator,
               const std::function<void(Checkpoint&)>& more = {}) {
  if (rc.stop_after <= 0 || steps < rc.stop_after) return false;
  curve.steps = steps;
  if (rc.save) {
    *rc.save = Checkpoint();
    save_run(*rc.save, nets, rng, steps, counter, curve, evaluator.next());
    if (more) more(*rc.save);
  }
  return true;
}

// `epochs` passes over the batch in minibatches of `size` rows, reshuffled
// by Fisher-Yates on Arbor's Rng each pass (the same seed, the same
// minibatches); the last minibatch takes what is left when the batch does
// not divide.
template <class Step>
void for_minibatches(std::size_t rows_in_batch, int epochs, int size, Rng& rng, const Step& step) {
  std::vector<std::size_t> rows = all_rows(rows_in_batch);
  const auto m = static_cast<std::size_t>(std::max(1, size));
  for (int epoch = 0; epoch < epochs; ++epoch) {
    for (std::size_t i = rows.size(); i > 1; --i)
      std::swap(rows[i - 1], rows[rng.uniform(static_cast<std::uint32_t>(i))]);
    for (std::size_t from = 0; from < rows.size(); from += m)
      step(std::span<const std::size_t>(rows.data() + from, std::min(m, rows.size() - from)));
  }
}

PolicyValueNets make_nets(const PolicyGradientConfig& c, const DiscreteControlEnv& env,
                          std::uint64_t seed) {
  Rng init(seed ^ 0x51ED270B27D4F8A3ULL);
  return PolicyValueNets(static_cast<int>(env.observation_space().size()),
                         static_cast<int>(env.action_space().n()), c, init);
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

PolicyValueNets::PolicyValueNets(int obs_size, int actions, const PolicyGradientConfig& c,
                                 Rng& init)
    : actor({obs_size, c.hidden, actions, c.activation, nn::Activation::kLinear}),
      critic({obs_size, c.hidden, 1, c.activation, nn::Activation::kLinear}),
      actor_opt(adam(c.learning_rate, c.max_grad_norm), actor.tensors()),
      critic_opt(adam(c.value_learning_rate, c.max_grad_norm), critic.tensors()) {
  actor.init(init, c.policy_output_gain);
  critic.init(init);
}

int PolicyValueNets::greedy(const std::vector<double>& obs) const {
  std::vector<float> x(obs.size()), logits(static_cast<std::size_t>(actor.config().outputs));
  to_input(obs, x);
  actor.predict(x, logits);
  return argmax(logits);
}

double PolicyValueNets::value(const std::vector<double>& obs) const { return value_of(*this, obs); }

PolicyGradientResult reinforce(const PolicyGradientConfig& c,
                               const EnvMaker<DiscreteControlEnv>& make_env, std::uint64_t seed,
                               const RunCheckpoint& rc) {
  const auto start = std::chrono::steady_clock::now();
  auto env = make_env();
  PolicyGradientResult out{{}, make_nets(c, *env, seed)};
  EvaluationSchedule<> evaluator(c, make_env, seed);
  Rng rng(seed);
  Batch b;
  b.obs_size = static_cast<int>(env->observation_space().size());
  std::vector<float> x(static_cast<std::size_t>(b.obs_size));
  std::vector<float> rewards, values;
  long steps = 0;
  int pending = 0;  // episodes in the batch
  // Each episode is reset with seed + its index: a checkpoint between
  // updates carries no environment state.
  std::uint64_t first = 0;
  if (rc.resume) {
    long next_eval = 0;
    restore_run(*rc.resume, out.nets, rng, steps, first, out.curve, next_eval);
    evaluator.set_next(next_eval);
  }
  for (std::uint64_t episode = first; steps < c.total_steps; ++episode) {
    if (pending == 0 && stop_here(rc, out.nets, rng, steps, episode, out.curve, evaluator)) break;
    rewards.clear();
    values.clear();
    std::vector<double> obs = env->reset(seed + episode).first;
    double ret = 0, tail = 0;
    const long begin = steps;
    while (true) {
      to_input(obs, x);
      const Sampled s = sample(out.nets, x, rng);
      StepResult<std::vector<double>> r = env->step(s.action);
      ++steps;
      b.obs.insert(b.obs.end(), x.begin(), x.end());
      b.actions.push_back(s.action);
      rewards.push_back(static_cast<float>(r.reward));
      values.push_back(s.value);
      ret += r.reward;
      evaluator.at(steps, out.nets, out.curve);
      if (r.terminated || r.truncated || steps >= c.total_steps) {
        // A cut episode's return goes on past the cut: with a critic, its
        // estimate stands in for the rest.
        if (!r.terminated && c.baseline) tail = value_of(out.nets, r.observation);
        break;
      }
      obs = std::move(r.observation);
    }
    out.curve.add_episode(steps, ret, steps - begin);
    // This episode's rows follow those of the episodes before it in the batch.
    const std::size_t t_max = rewards.size(), row = b.returns.size();
    b.advantages.resize(row + t_max);
    b.returns.resize(row + t_max);
    double g = tail;
    for (std::size_t t = t_max; t-- > 0;) {
      g = rewards[t] + c.gamma * g;
      b.returns[row + t] = static_cast<float>(g);
      b.advantages[row + t] = static_cast<float>(c.baseline ? g - values[t] : g);
    }
    if (++pending < c.episodes_per_update && steps < c.total_steps) continue;
    update(out.nets, b, all_rows(b.size()), Surrogate::kVanilla, 0, c.entropy_coef, false);
    set_rate_scale(out.nets, rate_scale(c, steps));
    out.nets.actor_opt.step(out.nets.actor.tensors());
    if (c.baseline) out.nets.critic_opt.step(out.nets.critic.tensors());
    b.clear();
    pending = 0;
  }
  out.curve.steps = steps;
  out.curve.seconds = seconds_since(start);
  return out;
}

PolicyGradientResult actor_critic(const PolicyGradientConfig& c,
                                  const EnvMaker<DiscreteControlEnv>& make_env,
                                  std::uint64_t seed) {
  const auto start = std::chrono::steady_clock::now();
  auto env = make_env();
  PolicyGradientResult out{{}, make_nets(c, *env, seed)};
  EvaluationSchedule<> evaluator(c, make_env, seed);
  Rng rng(seed);
  Batch b;
  b.obs_size = static_cast<int>(env->observation_space().size());
  std::vector<float> x(static_cast<std::size_t>(b.obs_size));
  const std::vector<std::size_t> row{0};
  long steps = 0;
  for (std::uint64_t episode = 0; steps < c.total_steps; ++episode) {
    std::vector<double> obs = env->reset(seed + episode).first;
    double ret = 0;
    const long begin = steps;
    while (steps < c.total_steps) {
      to_input(obs, x);
      const Sampled s = sample(out.nets, x, rng);
      StepResult<std::vector<double>> r = env->step(s.action);
      ++steps;
      ret += r.reward;
      const double next = r.terminated ? 0.0 : value_of(out.nets, r.observation);
      const double target = td_target(r.reward, next, r.terminated, c.gamma);
      b.clear();
      b.obs = x;
      b.actions = {s.action};
      b.returns = {static_cast<float>(target)};
      b.advantages = {static_cast<float>(target - s.value)};
      update(out.nets, b, row, Surrogate::kVanilla, 0, c.entropy_coef, false);
      set_rate_scale(out.nets, rate_scale(c, steps));
      step_optimizers(out.nets);
      evaluator.at(steps, out.nets, out.curve);
      if (r.terminated || r.truncated) break;
      obs = std::move(r.observation);
    }
    out.curve.add_episode(steps, ret, steps - begin);
  }
  out.curve.steps = steps;
  out.curve.seconds = seconds_since(start);
  return out;
}

// A resumed run's state back in place: the nets, streams, counters, curve,
// the evaluation schedule and the environments' episodes under way.
template <class Schedule>
std::uint64_t resume_rollout_run(const RunCheckpoint& rc, PolicyValueNets& nets, Rng& rng,
                                 long& steps, LearningCurve& curve, Schedule& evaluator,
                                 Rollouts<>& rollouts) {
  std::uint64_t counter = 0;
  if (!rc.resume) return counter;
  long next_eval = 0;
  restore_run(*rc.resume, nets, rng, steps, counter, curve, next_eval);
  evaluator.set_next(next_eval);
  rollouts.restore(*rc.resume);
  return counter;
}

PolicyGradientResult a2c(const PolicyGradientConfig& c,
                         const EnvMaker<DiscreteControlEnv>& make_env, std::uint64_t seed,
                         const RunCheckpoint& rc) {
  const auto start = std::chrono::steady_clock::now();
  Rollouts<> rollouts(make_env, c.envs, seed);
  PolicyGradientResult out{{}, make_nets(c, *make_env(), seed)};
  EvaluationSchedule<> evaluator(c, make_env, seed);
  Rng rng(seed);
  Batch b;
  long steps = 0;
  resume_rollout_run(rc, out.nets, rng, steps, out.curve, evaluator, rollouts);
  const auto save_rollouts = [&](Checkpoint& ck) { rollouts.save(ck); };
  while (steps < c.total_steps) {
    if (stop_here(rc, out.nets, rng, steps, 0, out.curve, evaluator, save_rollouts)) break;
    rollouts.collect(out.nets, c, rng, b, steps, out.curve);
    set_rate_scale(out.nets, rate_scale(c, steps));
    update(out.nets, b, all_rows(b.size()), Surrogate::kVanilla, 0, c.entropy_coef, false);
    step_optimizers(out.nets);
    evaluator.at(steps, out.nets, out.curve);
  }
  out.curve.steps = steps;
  out.curve.seconds = seconds_since(start);
  return out;
}

PolicyGradientResult ppo(const PolicyGradientConfig& c,
                         const EnvMaker<DiscreteControlEnv>& make_env, std::uint64_t seed,
                         const RunCheckpoint& rc) {
  const auto start = std::chrono::steady_clock::now();
  Rollouts<> rollouts(make_env, c.envs, seed);
  PolicyGradientResult out{{}, make_nets(c, *make_env(), seed)};
  EvaluationSchedule<> evaluator(c, make_env, seed);
  Rng rng(seed);
  Batch b;
  long steps = 0;
  const long updates = std::max(1L, c.total_steps / (static_cast<long>(c.envs) * c.n_steps));
  const auto first = static_cast<long>(
      resume_rollout_run(rc, out.nets, rng, steps, out.curve, evaluator, rollouts));
  const auto save_rollouts = [&](Checkpoint& ck) { rollouts.save(ck); };
  for (long u = first; u < updates; ++u) {
    if (stop_here(rc, out.nets, rng, steps, static_cast<std::uint64_t>(u), out.curve, evaluator,
                  save_rollouts))
      break;
    rollouts.collect(out.nets, c, rng, b, steps, out.curve);
    set_rate_scale(out.nets, rate_scale(c, steps));
    const double clip = c.anneal ? c.clip * (1.0 - static_cast<double>(u) / updates) : c.clip;
    for_minibatches(b.size(), c.epochs, c.minibatch, rng, [&](std::span<const std::size_t> rows) {
      update(out.nets, b, rows, Surrogate::kClipped, clip, c.entropy_coef, c.normalize_advantages);
      step_optimizers(out.nets);
    });
    evaluator.at(steps, out.nets, out.curve);
  }
  out.curve.steps = steps;
  out.curve.seconds = seconds_since(start);
  return out;
}

namespace {

constexpr double kHalfLogTwoPi = 0.91893853320467274178;

struct GaussianDrawer {
  const PolicyValueNets& nets;
  const std::vector<float>& log_std;
  const std::vector<double>& low;
  const std::vector<double>& high;
  Drawn<std::vector<double>> draw(std::span<const float> x, Rng& rng, Batch& b) const {
    const std::size_t m = log_std.size();
    std::vector<float> mean(m);
    nets.actor.predict(x, mean);
    std::vector<double> action(m);
    double logp = 0;
    for (std::size_t j = 0; j < m; ++j) {
      const double z = normal(rng), a = mean[j] + std::exp(log_std[j]) * z;
      b.action_vectors.push_back(static_cast<float>(a));
      logp += -0.5 * z * z - log_std[j] - kHalfLogTwoPi;
      action[j] = std::clamp(a, low[j], high[j]);
    }
    float v = 0;
    nets.critic.predict(x, std::span(&v, 1));
    return {action, static_cast<float>(logp), v};
  }
};

// PPO's clipped step for the Gaussian policy: gradients into the actor (by
// the mean) and into log_std, and the critic's.
void update_gaussian(PolicyValueNets& nets, nn::Tensor<float>& log_std, const Batch& b,
                     std::span<const std::size_t> rows, double clip, double entropy_coef,
                     bool normalize) {
  const int n = static_cast<int>(rows.size());
  const auto m = log_std.size();
  const std::vector<float> x = gather_obs(b, rows);
  std::vector<float> mean(static_cast<std::size_t>(n) * m), dmean(mean.size());
  nets.actor.forward(x, n, mean);
  const auto [mu, sd] = advantage_moments(b, rows);
  std::fill(log_std.grad.begin(), log_std.grad.end(), 0.0f);
  for (int k = 0; k < n; ++k) {
    const std::size_t r = rows[static_cast<std::size_t>(k)];
    double logp = 0;
    for (std::size_t j = 0; j < m; ++j) {
      const double z = (b.action_vectors[r * m + j] - mean[k * m + j]) / std::exp(log_std.value[j]);
      logp += -0.5 * z * z - log_std.value[j] - kHalfLogTwoPi;
    }
    const double adv = normalize ? (b.advantages[r] - mu) / (sd + 1e-8) : b.advantages[r];
    const double weight = surrogate_weight(Surrogate::kClipped, adv, logp, b.old_logp[r], clip);
    for (std::size_t j = 0; j < m; ++j) {
      const double sigma = std::exp(log_std.value[j]);
      const double diff = b.action_vectors[r * m + j] - mean[k * m + j];
      // d log pi / d mean = diff / sigma^2; d log pi / d log sigma = diff^2 / sigma^2 - 1;
      // the entropy grows by 1 per unit of log sigma.
      dmean[k * m + j] = static_cast<float>(-weight * diff / (sigma * sigma) / n);
      log_std.grad[j] +=
          static_cast<float>((-weight * (diff * diff / (sigma * sigma) - 1) - entropy_coef) / n);
    }
  }
  nets.actor.zero_grad();
  nets.actor.backward(dmean);
  critic_gradient(nets, b, rows, x);
}

std::vector<double> flat_grads(const nn::Mlp<float>& net) {
  std::vector<double> g;
  for (const auto& t : net.tensors()) g.insert(g.end(), t.grad.begin(), t.grad.end());
  return g;
}

std::vector<float> flat_values(const nn::Mlp<float>& net) {
  std::vector<float> v;
  for (const auto& t : net.tensors()) v.insert(v.end(), t.value.begin(), t.value.end());
  return v;
}

// Weights = base + scale * step.
void set_values(nn::Mlp<float>& net, const std::vector<float>& base,
                const std::vector<double>& step, double scale) {
  std::size_t i = 0;
  for (auto& t : net.tensors())
    for (float& w : t.value) {
      w = static_cast<float>(base[i] + scale * step[i]);
      ++i;
    }
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

void critic_step(PolicyValueNets& nets, const Batch& b, std::span<const std::size_t> rows) {
  critic_gradient(nets, b, rows, gather_obs(b, rows));
  nets.critic_opt.step(nets.critic.tensors());
}

}  // namespace

std::vector<double> GaussianPolicyResult::act(const std::vector<double>& obs) const {
  std::vector<float> x(obs.size()), mean(log_std.size());
  to_input(obs, x);
  nets.actor.predict(x, mean);
  std::vector<double> a(mean.size());
  for (std::size_t j = 0; j < a.size(); ++j) a[j] = std::clamp<double>(mean[j], low[j], high[j]);
  return a;
}

GaussianPolicyResult ppo_gaussian(const PolicyGradientConfig& c,
                                  const EnvMaker<ContinuousControlEnv>& make_env,
                                  std::uint64_t seed) {
  const auto start = std::chrono::steady_clock::now();
  Rollouts<ContinuousControlEnv> rollouts(make_env, c.envs, seed);
  const auto probe = make_env();
  const int m = static_cast<int>(probe->action_space().size());
  Rng init(seed ^ 0x51ED270B27D4F8A3ULL);
  GaussianPolicyResult out{
      {},
      PolicyValueNets(static_cast<int>(probe->observation_space().size()), m, c, init),
      {},
      probe->action_space().low(),
      probe->action_space().high()};
  std::vector<nn::Tensor<float>> log_std(1);
  log_std[0].name = "log_std";
  log_std[0].shape = {m};
  log_std[0].value.assign(static_cast<std::size_t>(m), 0.0f);
  log_std[0].grad.assign(static_cast<std::size_t>(m), 0.0f);
  nn::Optimizer log_std_opt(adam(c.learning_rate, c.max_grad_norm), log_std);
  EvaluationSchedule<ContinuousControlEnv> evaluator(c, make_env, seed);
  Rng rng(seed);
  Batch b;
  long steps = 0;
  const long updates = std::max(1L, c.total_steps / (static_cast<long>(c.envs) * c.n_steps));
  for (long u = 0; u < updates; ++u) {
    out.log_std.assign(log_std[0].value.begin(), log_std[0].value.end());
    rollouts.collect(GaussianDrawer{out.nets, out.log_std, out.low, out.high}, out.nets, c, rng, b,
                     steps, out.curve);
    set_rate_scale(out.nets, rate_scale(c, steps));
    log_std_opt.set_rate_scale(rate_scale(c, steps));
    const double clip = c.anneal ? c.clip * (1.0 - static_cast<double>(u) / updates) : c.clip;
    for_minibatches(b.size(), c.epochs, c.minibatch, rng, [&](std::span<const std::size_t> rows) {
      update_gaussian(out.nets, log_std[0], b, rows, clip, c.entropy_coef, c.normalize_advantages);
      step_optimizers(out.nets);
      log_std_opt.step(log_std);
    });
    out.log_std.assign(log_std[0].value.begin(), log_std[0].value.end());
    evaluator.at(
        steps, [&](const std::vector<double>& o) { return out.act(o); }, out.curve);
  }
  out.curve.steps = steps;
  out.curve.seconds = seconds_since(start);
  return out;
}

PolicyGradientResult trpo(const PolicyGradientConfig& c,
                          const EnvMaker<DiscreteControlEnv>& make_env, std::uint64_t seed,
                          const RunCheckpoint& rc) {
  const auto start = std::chrono::steady_clock::now();
  Rollouts<> rollouts(make_env, c.envs, seed);
  PolicyGradientResult out{{}, make_nets(c, *make_env(), seed)};
  nn::Mlp<float>& actor = out.nets.actor;
  EvaluationSchedule<> evaluator(c, make_env, seed);
  Rng rng(seed);
  Batch b;
  long steps = 0;
  const int a = actor.config().outputs;
  resume_rollout_run(rc, out.nets, rng, steps, out.curve, evaluator, rollouts);
  const auto save_rollouts = [&](Checkpoint& ck) { rollouts.save(ck); };
  while (steps < c.total_steps) {
    if (stop_here(rc, out.nets, rng, steps, 0, out.curve, evaluator, save_rollouts)) break;
    rollouts.collect(out.nets, c, rng, b, steps, out.curve);
    set_rate_scale(out.nets, rate_scale(c, steps));
    const int n = static_cast<int>(b.size());
    std::vector<double> adv(b.advantages.begin(), b.advantages.end());
    if (c.normalize_advantages) {
      double mean = 0, sq = 0;
      for (double v : adv) mean += v / n;
      for (double v : adv) sq += (v - mean) * (v - mean);
      const double sd = std::sqrt(sq / std::max(1, n - 1)) + 1e-8;
      for (double& v : adv) v = (v - mean) / sd;
    }
    std::vector<float> logits(static_cast<std::size_t>(n) * a), p_old(logits.size());
    actor.forward(b.obs, n, logits);
    for (int k = 0; k < n; ++k)
      softmax(std::span<const float>(logits.data() + k * a, static_cast<std::size_t>(a)),
              std::span<float>(p_old.data() + k * a, static_cast<std::size_t>(a)));
    // g: the gradient of the surrogate mean(A log pi(a)) at the old policy.
    std::vector<float> dlogits(logits.size());
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < a; ++j) {
        const auto i = static_cast<std::size_t>(k * a + j);
        const double onehot = j == b.actions[static_cast<std::size_t>(k)] ? 1.0 : 0.0;
        dlogits[i] = static_cast<float>(adv[static_cast<std::size_t>(k)] * (onehot - p_old[i]) / n);
      }
    actor.zero_grad();
    actor.backward(dlogits);
    const std::vector<double> g = flat_grads(actor);
    // Fisher-vector product: J^T (diag(p) - p p^T) J v / n + damping v, with
    // J the Jacobian of the logits (forward mode, then backward).
    std::vector<float> dir(g.size()), jv(logits.size()), u(logits.size());
    auto fisher = [&](const std::vector<double>& v) {
      std::transform(v.begin(), v.end(), dir.begin(),
                     [](double x) { return static_cast<float>(x); });
      actor.jvp(dir, jv);
      for (int k = 0; k < n; ++k) {
        double pj = 0;
        for (int j = 0; j < a; ++j)
          pj +=
              p_old[static_cast<std::size_t>(k * a + j)] * jv[static_cast<std::size_t>(k * a + j)];
        for (int j = 0; j < a; ++j) {
          const auto i = static_cast<std::size_t>(k * a + j);
          u[i] = static_cast<float>(p_old[i] * (jv[i] - pj) / n);
        }
      }
      actor.zero_grad();
      actor.backward(u);
      std::vector<double> fv = flat_grads(actor);
      for (std::size_t i = 0; i < fv.size(); ++i) fv[i] += c.cg_damping * v[i];
      return fv;
    };
    // Conjugate gradient for F x = g.
    std::vector<double> x(g.size(), 0.0), r = g, d = g;
    double rr = dot(r, r);
    for (int it = 0; it < c.cg_iterations && rr > 1e-10; ++it) {
      const std::vector<double> fd = fisher(d);
      const double alpha = rr / std::max(dot(d, fd), 1e-30);
      for (std::size_t i = 0; i < x.size(); ++i) {
        x[i] += alpha * d[i];
        r[i] -= alpha * fd[i];
      }
      const double rr_new = dot(r, r);
      for (std::size_t i = 0; i < d.size(); ++i) d[i] = r[i] + rr_new / rr * d[i];
      rr = rr_new;
    }
    const double shs = dot(x, fisher(x));
    const double beta = shs > 0 ? std::sqrt(2 * c.max_kl / shs) : 0.0;
    // Backtracking: the largest fraction of the step inside the trust region
    // that improves the surrogate.
    const std::vector<float> old = flat_values(actor);
    std::vector<float> p_new(logits.size());
    bool accepted = false;
    double fraction = 1;
    for (int ls = 0; ls < c.line_search_steps && beta > 0; ++ls, fraction *= 0.8) {
      set_values(actor, old, x, beta * fraction);
      actor.forward(b.obs, n, logits);
      double surrogate = 0, kl = 0;
      for (int k = 0; k < n; ++k) {
        const std::span<float> pn(p_new.data() + k * a, static_cast<std::size_t>(a));
        softmax(std::span<const float>(logits.data() + k * a, static_cast<std::size_t>(a)), pn);
        const auto act = static_cast<std::size_t>(k * a + b.actions[static_cast<std::size_t>(k)]);
        surrogate += adv[static_cast<std::size_t>(k)] * (p_new[act] / p_old[act] - 1) / n;
        for (int j = 0; j < a; ++j) {
          const auto i = static_cast<std::size_t>(k * a + j);
          if (p_old[i] > 0) kl += p_old[i] * std::log(p_old[i] / std::max(p_new[i], 1e-30f)) / n;
        }
      }
      if (kl <= c.max_kl && surrogate > 0) {
        accepted = true;
        break;
      }
    }
    if (!accepted) set_values(actor, old, x, 0.0);
    for_minibatches(b.size(), c.critic_epochs, c.minibatch, rng,
                    [&](std::span<const std::size_t> rows) { critic_step(out.nets, b, rows); });
    evaluator.at(steps, out.nets, out.curve);
  }
  out.curve.steps = steps;
  out.curve.seconds = seconds_since(start);
  return out;
}

PolicyGradientResult a3c(const PolicyGradientConfig& c,
                         const EnvMaker<DiscreteControlEnv>& make_env, std::uint64_t seed) {
  const auto start = std::chrono::steady_clock::now();
  const int workers = std::max(1, c.threads);
  PolicyGradientResult out{{}, make_nets(c, *make_env(), seed)};
  EvaluationSchedule<> evaluator(c, make_env, seed);
  PolicyGradientConfig one = c;
  one.envs = 1;
  const long per_round = static_cast<long>(workers) * c.n_steps;
  const long rounds = std::max(1L, c.total_steps / per_round);
  std::mutex mutex;
  std::condition_variable turn_changed;
  long turn = 0, steps = 0;
  std::vector<LearningCurve> curves(static_cast<std::size_t>(workers));
  std::vector<PolicyValueNets> locals(static_cast<std::size_t>(workers), out.nets);
  auto work = [&](int w) {
    Rng rng(seed + 7919 * static_cast<std::uint64_t>(w + 1));
    Rollouts<> rollouts(make_env, 1, seed + 1'000'003ULL * static_cast<std::uint64_t>(w));
    PolicyValueNets& local = locals[static_cast<std::size_t>(w)];
    Batch b;
    long local_steps = 0;
    for (long round = 0; round < rounds; ++round) {
      rollouts.collect(local, one, rng, b, local_steps, curves[static_cast<std::size_t>(w)]);
      update(local, b, all_rows(b.size()), Surrogate::kVanilla, 0, c.entropy_coef, false);
      std::unique_lock lock(mutex);
      turn_changed.wait(lock, [&] { return turn == round * workers + w; });
      // The push: the worker's gradients into the shared nets, one shared
      // optimizer step, then the fresh weights back to the worker.
      auto push = [](nn::Mlp<float>& from, nn::Mlp<float>& to, nn::Optimizer& opt) {
        for (std::size_t i = 0; i < to.tensors().size(); ++i)
          to.tensors()[i].grad = from.tensors()[i].grad;
        opt.step(to.tensors());
        from.copy_weights_from(to);
      };
      set_rate_scale(out.nets, rate_scale(c, steps));
      push(local.actor, out.nets.actor, out.nets.actor_opt);
      push(local.critic, out.nets.critic, out.nets.critic_opt);
      steps += c.n_steps;
      evaluator.at(steps, out.nets, out.curve);
      ++turn;
      lock.unlock();
      turn_changed.notify_all();
    }
  };
  std::vector<std::thread> threads;
  for (int w = 0; w < workers; ++w) threads.emplace_back(work, w);
  for (std::thread& t : threads) t.join();
  // Episodes by the global step count at which they ended: worker w's k-th
  // step is global step (k / n) * per_round + w * n + k % n + 1.
  std::vector<std::tuple<long, double, long>> episodes;
  for (int w = 0; w < workers; ++w) {
    const LearningCurve& lc = curves[static_cast<std::size_t>(w)];
    for (std::size_t i = 0; i < lc.episode_end.size(); ++i) {
      const long k = lc.episode_end[i] - 1;
      episodes.emplace_back((k / c.n_steps) * per_round + w * c.n_steps + k % c.n_steps + 1,
                            lc.episode_return[i], lc.episode_length[i]);
    }
  }
  std::sort(episodes.begin(), episodes.end());
  for (const auto& [at, ret, length] : episodes) out.curve.add_episode(at, ret, length);
  out.curve.steps = steps;
  out.curve.seconds = seconds_since(start);
  return out;
}

namespace {

// The actor's softmax over the legal actions only; an illegal action gets
// probability 0 exactly.
void masked_policy(const nn::Mlp<float>& actor, std::span<const float> x,
                   const std::vector<char>& mask, std::vector<float>& p) {
  thread_local std::vector<float> logits;  // a move's scratch, as sample() keeps
  logits.resize(static_cast<std::size_t>(actor.config().outputs));
  ARBOR_CHECK_EQ(logits.size(), mask.size());
  actor.predict(x, logits);
  bool any = false;
  for (std::size_t j = 0; j < logits.size(); ++j) {
    if (!mask[j]) logits[j] = -std::numeric_limits<float>::infinity();
    any = any || mask[j];
  }
  ARBOR_CHECK(any);
  p.resize(logits.size());
  softmax(logits, p);
}

// An action drawn from a masked policy; the last legal one if rounding
// runs past the end.
int draw_legal(const std::vector<float>& p, const std::vector<char>& mask, Rng& rng) {
  double u = rng.uniform_double();
  int action = -1;
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (!mask[j]) continue;
    action = static_cast<int>(j);
    if ((u -= p[j]) < 0) break;
  }
  return action;
}

// One side's moves of a game, as batch rows.
struct SideTrajectory {
  std::vector<std::size_t> rows;
};

}  // namespace

int masked_greedy(const PolicyValueNets& nets, const std::vector<double>& obs,
                  const std::vector<char>& mask) {
  std::vector<float> x(obs.size()), p;
  to_input(obs, x);
  masked_policy(nets.actor, x, mask, p);
  return argmax(p);
}

PolicyGradientResult ppo_self_play(
    const PolicyGradientConfig& c, const EnvMaker<TurnControlEnv>& make_env, std::uint64_t seed,
    const std::function<void(long steps, const PolicyValueNets& nets)>& after_update) {
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<TurnControlEnv> env = make_env();
  ARBOR_CHECK_EQ(env->num_agents(), 2);
  const int obs_size = static_cast<int>(env->observation_space(0).size());
  const int actions = static_cast<int>(env->action_space(0).n());
  Rng init(seed ^ 0x51ED270B27D4F8A3ULL);
  PolicyGradientResult out{{}, PolicyValueNets(obs_size, actions, c, init)};
  Rng rng(seed);
  Batch b;
  long steps = 0;
  std::uint64_t games = 0;
  long updates = 0;
  std::vector<std::unique_ptr<nn::Mlp<float>>> pool;  // past actors
  std::vector<float> x(static_cast<std::size_t>(obs_size)), p;
  while (steps < c.total_steps) {
    b.clear();
    b.obs_size = obs_size;
    std::vector<float> values;
    for (int g = 0; g < c.envs && steps < c.total_steps; ++g) {
      env->reset(seed + games++);
      SideTrajectory side[2];
      long length = 0;
      // Against a past self, one side (drawn) is the past actor's, unlearnt.
      const nn::Mlp<float>* past = nullptr;
      int past_side = -1;
      if (!pool.empty() && c.past_opponent_share > 0 &&
          rng.uniform_double() < c.past_opponent_share) {
        past = pool[rng.uniform(static_cast<std::uint32_t>(pool.size()))].get();
        past_side = static_cast<int>(rng.uniform(2));
      }
      while (!env->terminated() && !env->truncated()) {
        const int agent = env->agent_selection();
        to_input(env->observe(agent), x);
        const std::vector<char> mask = env->action_mask();
        if (agent == past_side) {
          masked_policy(*past, x, mask, p);
          env->step(draw_legal(p, mask, rng));
          ++steps;
          ++length;
          continue;
        }
        if (c.random_move_share > 0 && rng.uniform_double() < c.random_move_share) {
          std::vector<int> legal;
          for (std::size_t j = 0; j < mask.size(); ++j)
            if (mask[j]) legal.push_back(static_cast<int>(j));
          env->step(legal[rng.uniform(static_cast<std::uint32_t>(legal.size()))]);
          ++steps;
          ++length;
          continue;
        }
        masked_policy(out.nets.actor, x, mask, p);
        const int action = draw_legal(p, mask, rng);
        float v = 0;
        out.nets.critic.predict(x, std::span(&v, 1));
        side[agent].rows.push_back(b.size());
        b.obs.insert(b.obs.end(), x.begin(), x.end());
        b.masks.insert(b.masks.end(), mask.begin(), mask.end());
        b.actions.push_back(action);
        b.old_logp.push_back(std::log(std::max(p[static_cast<std::size_t>(action)], 1e-30f)));
        b.returns.push_back(0.0f);  // set below, with the advantages
        b.advantages.push_back(0.0f);
        values.push_back(v);
        env->step(action);
        ++steps;
        ++length;
      }
      // Each side's GAE over its own turns, the game's result as its last
      // reward; a truncated game's sides bootstrap from their last values.
      const bool cut = !env->terminated();
      for (int agent = 0; agent < 2; ++agent) {
        const std::vector<std::size_t>& rows = side[agent].rows;
        double next_value = cut && !rows.empty() ? values[rows.back()] : 0.0, gae = 0;
        for (std::size_t t = rows.size(); t-- > 0;) {
          const std::size_t k = rows[t];
          const bool last = t + 1 == rows.size();
          const double reward =
              last ? env->cumulative_rewards()[static_cast<std::size_t>(agent)] : 0.0;
          const double delta = reward + c.gamma * next_value - values[k];
          gae = delta + c.gamma * c.gae_lambda * gae;
          b.advantages[k] = static_cast<float>(gae);
          b.returns[k] = static_cast<float>(gae + values[k]);
          next_value = values[k];
        }
      }
      out.curve.add_episode(steps, env->cumulative_rewards()[0], length);
    }
    set_rate_scale(out.nets, rate_scale(c, steps));
    const double clip = c.anneal
                            ? c.clip * std::max(0.0, 1.0 - static_cast<double>(steps) /
                                                               static_cast<double>(c.total_steps))
                            : c.clip;
    for_minibatches(b.size(), c.epochs, c.minibatch, rng, [&](std::span<const std::size_t> rows) {
      update(out.nets, b, rows, Surrogate::kClipped, clip, c.entropy_coef, c.normalize_advantages);
      step_optimizers(out.nets);
    });
    if (c.past_opponent_share > 0 && ++updates % std::max(1, c.snapshot_every) == 0) {
      pool.push_back(std::make_unique<nn::Mlp<float>>(out.nets.actor.config()));
      pool.back()->copy_weights_from(out.nets.actor);
      if (static_cast<int>(pool.size()) > std::max(1, c.past_selves)) pool.erase(pool.begin());
    }
    if (after_update) after_update(steps, out.nets);
  }
  out.curve.steps = steps;
  out.curve.seconds = seconds_since(start);
  return out;
}

}  // namespace arbor::rl
