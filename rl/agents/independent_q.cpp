#include "rl/agents/independent_q.h"

namespace arbor::rl {

IndependentQResult independent_q_learning(DiscreteParallelEnv& env, const ControlConfig& cfg,
                                          Rng& rng) {
  const int n = env.num_agents();
  IndependentQResult r;
  std::vector<int> actions(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    actions[i] = static_cast<int>(env.action_space(i).n());
    r.q.emplace_back(static_cast<std::size_t>(env.observation_space(i).n() * actions[i]), 0.0);
  }
  for (int ep = 0; ep < cfg.episodes; ++ep) {
    auto [obs, infos] = env.reset();
    double ret = 0;
    while (true) {
      std::vector<std::int64_t> a(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i)
        a[i] = epsilon_greedy(r.q[i], static_cast<int>(obs[i]), actions[i], cfg.epsilon, rng);
      const auto s = env.step(a);
      ret += s.rewards[0];
      for (int i = 0; i < n; ++i) {
        double target = s.rewards[i];
        if (!s.terminations[i]) {
          const int next = static_cast<int>(s.observations[i]);
          target += cfg.gamma * r.q[i][static_cast<std::size_t>(next * actions[i] +
                                                                greedy(r.q[i], next, actions[i]))];
        }
        double& q = r.q[i][static_cast<std::size_t>(obs[i] * actions[i] + a[i])];
        q += cfg.alpha * (target - q);
      }
      obs = s.observations;
      if (s.terminations[0] || s.truncations[0]) break;
    }
    r.returns.push_back(ret);
  }
  return r;
}

double play_episode(DiscreteParallelEnv& env,
                    const std::function<std::int64_t(int, std::int64_t)>& act) {
  auto [obs, infos] = env.reset();
  double ret = 0;
  while (true) {
    std::vector<std::int64_t> a;
    for (int i = 0; i < env.num_agents(); ++i) a.push_back(act(i, obs[i]));
    const auto s = env.step(a);
    ret += s.rewards[0];
    obs = s.observations;
    if (s.terminations[0] || s.truncations[0]) return ret;
  }
}

}  // namespace arbor::rl
