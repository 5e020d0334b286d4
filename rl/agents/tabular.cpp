#include "rl/agents/tabular.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "core/random_argmax.h"

namespace arbor::rl {
namespace {

double backup(const TabularEnv& env, const std::vector<double>& v, int s, int a, double gamma) {
  double q = 0;
  for (const Transition& t : env.transitions(s, a))
    q += t.probability *
         (t.reward + (t.terminated ? 0.0 : gamma * v[static_cast<std::size_t>(t.next)]));
  return q;
}

std::vector<int> greedy_of(const TabularEnv& env, const std::vector<double>& v, double gamma) {
  std::vector<int> pi(static_cast<std::size_t>(env.num_states()), 0);
  for (int s = 0; s < env.num_states(); ++s) {
    double best = -std::numeric_limits<double>::infinity();
    for (int a = 0; a < env.num_actions(); ++a) {
      const double q = backup(env, v, s, a, gamma);
      if (q > best + 1e-12) best = q, pi[static_cast<std::size_t>(s)] = a;
    }
  }
  return pi;
}

}  // namespace

DpResult value_iteration(const TabularEnv& env, double gamma, double theta) {
  DpResult r;
  r.v.assign(static_cast<std::size_t>(env.num_states()), 0.0);
  for (double delta = theta + 1; delta > theta && r.sweeps < 100000; ++r.sweeps) {
    delta = 0;
    for (int s = 0; s < env.num_states(); ++s) {
      if (env.is_terminal(s)) continue;
      double best = -std::numeric_limits<double>::infinity();
      for (int a = 0; a < env.num_actions(); ++a)
        best = std::max(best, backup(env, r.v, s, a, gamma));
      delta = std::max(delta, std::abs(best - r.v[static_cast<std::size_t>(s)]));
      r.v[static_cast<std::size_t>(s)] = best;
    }
  }
  r.policy = greedy_of(env, r.v, gamma);
  return r;
}

std::vector<double> evaluate_policy(const TabularEnv& env, const std::vector<int>& policy,
                                    double gamma, double theta) {
  std::vector<double> v(static_cast<std::size_t>(env.num_states()), 0.0);
  for (double delta = theta + 1; delta > theta;) {
    delta = 0;
    for (int s = 0; s < env.num_states(); ++s) {
      if (env.is_terminal(s)) continue;
      const double x = backup(env, v, s, policy[static_cast<std::size_t>(s)], gamma);
      delta = std::max(delta, std::abs(x - v[static_cast<std::size_t>(s)]));
      v[static_cast<std::size_t>(s)] = x;
    }
  }
  return v;
}

DpResult policy_iteration(const TabularEnv& env, double gamma) {
  DpResult r;
  r.policy.assign(static_cast<std::size_t>(env.num_states()), 0);
  while (true) {
    ++r.sweeps;
    r.v = evaluate_policy(env, r.policy, gamma);
    bool stable = true;
    for (int s = 0; s < env.num_states(); ++s) {
      if (env.is_terminal(s)) continue;
      const auto us = static_cast<std::size_t>(s);
      const double current = backup(env, r.v, s, r.policy[us], gamma);
      for (int a = 0; a < env.num_actions(); ++a) {
        if (backup(env, r.v, s, a, gamma) > current + 1e-10) {
          r.policy[us] = a;
          stable = false;
          break;
        }
      }
    }
    if (stable) break;
  }
  return r;
}

double success_probability(const TabularEnv& env, const std::vector<int>& policy, int horizon) {
  // p[s]: the chance of a rewarded ending within the steps left.
  std::vector<double> p(static_cast<std::size_t>(env.num_states()), 0.0), next = p;
  for (int k = 0; k < horizon; ++k) {
    for (int s = 0; s < env.num_states(); ++s) {
      double x = 0;
      if (!env.is_terminal(s))
        for (const Transition& t : env.transitions(s, policy[static_cast<std::size_t>(s)]))
          x += t.probability *
               (t.terminated ? (t.reward > 0 ? 1.0 : 0.0) : p[static_cast<std::size_t>(t.next)]);
      next[static_cast<std::size_t>(s)] = x;
    }
    std::swap(p, next);
  }
  return p[static_cast<std::size_t>(env.start_state())];
}

Episode run_episode(TabularEnv& env, const Policy& policy, Rng& rng, int max_steps) {
  Episode e;
  int s = static_cast<int>(env.reset().first);
  e.states.push_back(s);
  for (int t = 0; t < max_steps; ++t) {
    const int a = policy(s, rng);
    const auto r = env.step(a);
    e.actions.push_back(a);
    e.rewards.push_back(r.reward);
    s = static_cast<int>(r.observation);
    e.states.push_back(s);
    if (r.terminated) break;
  }
  return e;
}

void mc_first_visit(std::vector<double>& v, const Episode& e, double alpha, double gamma) {
  const std::size_t T = e.rewards.size();
  std::vector<double> g(T + 1, 0.0);
  for (std::size_t t = T; t-- > 0;) g[t] = e.rewards[t] + gamma * g[t + 1];
  std::vector<bool> seen(v.size(), false);
  std::vector<double> update(v.size(), 0.0);
  for (std::size_t t = 0; t < T; ++t) {
    const auto s = static_cast<std::size_t>(e.states[t]);
    if (seen[s]) continue;
    seen[s] = true;
    update[s] = alpha * (g[t] - v[s]);
  }
  for (std::size_t s = 0; s < v.size(); ++s) v[s] += update[s];
}

void td0(std::vector<double>& v, const Episode& e, double alpha, double gamma) {
  const std::size_t T = e.rewards.size();
  for (std::size_t t = 0; t < T; ++t) {
    const auto s = static_cast<std::size_t>(e.states[t]),
               n = static_cast<std::size_t>(e.states[t + 1]);
    const double target = e.rewards[t] + (t + 1 == T ? 0.0 : gamma * v[n]);
    v[s] += alpha * (target - v[s]);
  }
}

void lambda_return_offline(std::vector<double>& v, const Episode& e, double alpha, double gamma,
                           double lambda) {
  const std::size_t T = e.rewards.size();
  // G^lambda_t = r_{t+1} + gamma ((1 - lambda) v(s_{t+1}) + lambda G^lambda_{t+1}),
  // with v = 0 at the end; all from the values before the episode.
  std::vector<double> g(T + 1, 0.0);
  for (std::size_t t = T; t-- > 0;) {
    const double vn = t + 1 == T ? 0.0 : v[static_cast<std::size_t>(e.states[t + 1])];
    g[t] = e.rewards[t] + gamma * ((1 - lambda) * vn + lambda * g[t + 1]);
  }
  std::vector<double> update(v.size(), 0.0);
  for (std::size_t t = 0; t < T; ++t) {
    const auto s = static_cast<std::size_t>(e.states[t]);
    update[s] += alpha * (g[t] - v[s]);
  }
  for (std::size_t s = 0; s < v.size(); ++s) v[s] += update[s];
}

void td_lambda_backward(std::vector<double>& v, const Episode& e, double alpha, double gamma,
                        double lambda, bool online) {
  const std::size_t T = e.rewards.size();
  std::vector<double> z(v.size(), 0.0), update(v.size(), 0.0);
  // Offline, v stays as it was until the end, so every delta uses the values
  // before the episode.
  for (std::size_t t = 0; t < T; ++t) {
    const auto s = static_cast<std::size_t>(e.states[t]),
               n = static_cast<std::size_t>(e.states[t + 1]);
    const double delta = e.rewards[t] + (t + 1 == T ? 0.0 : gamma * v[n]) - v[s];
    for (double& x : z) x *= gamma * lambda;
    z[s] += 1.0;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (online) {
        v[k] += alpha * delta * z[k];
      } else {
        update[k] += alpha * delta * z[k];
      }
    }
  }
  if (!online)
    for (std::size_t k = 0; k < v.size(); ++k) v[k] += update[k];
}

int greedy(const std::vector<double>& q, int state, int actions) {
  const auto base = static_cast<std::size_t>(state * actions);
  int best = 0;
  for (int a = 1; a < actions; ++a)
    if (q[base + static_cast<std::size_t>(a)] > q[base + static_cast<std::size_t>(best)]) best = a;
  return best;
}

int epsilon_greedy(const std::vector<double>& q, int state, int actions, double epsilon, Rng& rng) {
  if (rng.uniform_double() < epsilon)
    return static_cast<int>(rng.uniform(static_cast<std::uint32_t>(actions)));
  const auto base = static_cast<std::size_t>(state * actions);
  RandomArgmax best(rng);
  int pick = 0;
  for (int a = 0; a < actions; ++a)
    if (best.offer(q[base + static_cast<std::size_t>(a)])) pick = a;
  return pick;
}

std::vector<int> greedy_policy(const std::vector<double>& q, int states, int actions) {
  std::vector<int> pi(static_cast<std::size_t>(states));
  for (int s = 0; s < states; ++s) pi[static_cast<std::size_t>(s)] = greedy(q, s, actions);
  return pi;
}

ControlResult td_control(TabularEnv& env, TdControl method, const ControlConfig& cfg, Rng& rng,
                         std::vector<double> initial_q) {
  const int S = env.num_states(), A = env.num_actions();
  ControlResult r;
  r.q = std::move(initial_q);
  if (r.q.size() != static_cast<std::size_t>(S * A))
    r.q.assign(static_cast<std::size_t>(S * A), 0.0);
  auto Q = [&](int s, int a) -> double& { return r.q[static_cast<std::size_t>(s * A + a)]; };
  for (int ep = 0; ep < cfg.episodes; ++ep) {
    int s = static_cast<int>(env.reset().first);
    int a = epsilon_greedy(r.q, s, A, cfg.epsilon, rng);
    double ret = 0;
    int steps = 0;
    for (; steps < cfg.max_steps; ++steps) {
      const auto out = env.step(a);
      const int n = static_cast<int>(out.observation);
      ret += out.reward;
      const int next_a = epsilon_greedy(r.q, n, A, cfg.epsilon, rng);
      double target = out.reward;
      if (!out.terminated) {
        if (method == TdControl::kSarsa) {
          target += cfg.gamma * Q(n, next_a);
        } else if (method == TdControl::kQLearning) {
          target += cfg.gamma * Q(n, greedy(r.q, n, A));
        } else {
          // The expectation under the epsilon-greedy policy (ties share the
          // greedy mass).
          double top = -std::numeric_limits<double>::infinity();
          for (int b = 0; b < A; ++b) top = std::max(top, Q(n, b));
          int ties = 0;
          for (int b = 0; b < A; ++b) ties += Q(n, b) == top;
          double expect = 0;
          for (int b = 0; b < A; ++b)
            expect +=
                (cfg.epsilon / A + (Q(n, b) == top ? (1 - cfg.epsilon) / ties : 0.0)) * Q(n, b);
          target += cfg.gamma * expect;
        }
      }
      Q(s, a) += cfg.alpha * (target - Q(s, a));
      s = n;
      a = next_a;
      if (out.terminated) {
        ++steps;
        break;
      }
    }
    r.returns.push_back(ret);
    r.lengths.push_back(steps);
  }
  return r;
}

ControlResult mc_control(TabularEnv& env, const ControlConfig& cfg, Rng& rng) {
  const int S = env.num_states(), A = env.num_actions();
  ControlResult r;
  r.q.assign(static_cast<std::size_t>(S * A), 0.0);
  std::vector<long> n(r.q.size(), 0);
  for (int ep = 0; ep < cfg.episodes; ++ep) {
    const Episode e = run_episode(
        env, [&](int s, Rng& g) { return epsilon_greedy(r.q, s, A, cfg.epsilon, g); }, rng,
        cfg.max_steps);
    const std::size_t T = e.rewards.size();
    double g = 0;
    std::vector<double> returns(T);
    for (std::size_t t = T; t-- > 0;) returns[t] = g = e.rewards[t] + cfg.gamma * g;
    std::vector<bool> seen(r.q.size(), false);
    for (std::size_t t = 0; t < T; ++t) {
      const auto k = static_cast<std::size_t>(e.states[t] * A + e.actions[t]);
      if (seen[k]) continue;
      seen[k] = true;
      ++n[k];
      r.q[k] += (returns[t] - r.q[k]) / static_cast<double>(n[k]);
    }
    r.returns.push_back(T ? returns[0] : 0.0);
    r.lengths.push_back(static_cast<int>(T));
  }
  return r;
}

ControlResult dyna_q(TabularEnv& env, int planning, const ControlConfig& cfg, Rng& rng) {
  const int S = env.num_states(), A = env.num_actions();
  ControlResult r;
  r.q.assign(static_cast<std::size_t>(S * A), 0.0);
  struct Outcome {
    double reward;
    int next;
    bool terminated;
  };
  std::map<int, Outcome> model;  // state * A + action -> last outcome seen
  std::vector<int> seen;         // keys of the model, for uniform sampling
  auto update = [&](int s, int a, double reward, int n, bool terminated) {
    const double target =
        reward +
        (terminated ? 0.0 : cfg.gamma * r.q[static_cast<std::size_t>(n * A + greedy(r.q, n, A))]);
    double& q = r.q[static_cast<std::size_t>(s * A + a)];
    q += cfg.alpha * (target - q);
  };
  for (int ep = 0; ep < cfg.episodes; ++ep) {
    int s = static_cast<int>(env.reset().first);
    int steps = 0;
    double ret = 0;
    for (; steps < cfg.max_steps;) {
      const int a = epsilon_greedy(r.q, s, A, cfg.epsilon, rng);
      const auto out = env.step(a);
      ++steps;
      ret += out.reward;
      const int n = static_cast<int>(out.observation);
      update(s, a, out.reward, n, out.terminated);
      const int key = s * A + a;
      if (model.emplace(key, Outcome{out.reward, n, out.terminated}).second)
        seen.push_back(key);
      else
        model[key] = Outcome{out.reward, n, out.terminated};
      for (int k = 0; k < planning; ++k) {
        const int pick = seen[rng.uniform(static_cast<std::uint32_t>(seen.size()))];
        const Outcome& o = model[pick];
        update(pick / A, pick % A, o.reward, o.next, o.terminated);
      }
      s = n;
      if (out.terminated) break;
    }
    r.returns.push_back(ret);
    r.lengths.push_back(steps);
  }
  return r;
}

}  // namespace arbor::rl
