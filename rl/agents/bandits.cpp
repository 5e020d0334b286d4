#include "rl/agents/bandits.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/random_argmax.h"
#include "rl/envs/toy_text.h"
#include "rl/random.h"

namespace arbor::rl {
namespace {

// A greedy agent must not favour the first arm while all values are equal.
int argmax(const std::vector<double>& v, Rng& rng) {
  RandomArgmax best(rng);
  int pick = 0;
  for (int i = 0; i < static_cast<int>(v.size()); ++i)
    if (best.offer(v[static_cast<std::size_t>(i)])) pick = i;
  return pick;
}

}  // namespace

BanditAgent::BanditAgent(const BanditAgentConfig& config, int arms)
    : cfg_(config),
      q_(static_cast<std::size_t>(arms), config.initial),
      h_(static_cast<std::size_t>(arms), 0.0),
      n_(static_cast<std::size_t>(arms), 0),
      wins_(static_cast<std::size_t>(arms), 0.0),
      losses_(static_cast<std::size_t>(arms), 0.0) {}

int BanditAgent::act(Rng& rng) {
  ++t_;
  const int k = static_cast<int>(q_.size());
  using Rule = BanditAgentConfig::Rule;
  switch (cfg_.rule) {
    case Rule::kEpsilonGreedy:
    case Rule::kDecayingEpsilon: {
      // Decaying: epsilon_t = min(1, epsilon * 100 / t), greedy in the limit
      // and fully exploring for the first steps.
      const double eps = cfg_.rule == Rule::kEpsilonGreedy
                             ? cfg_.epsilon
                             : std::min(1.0, cfg_.epsilon * 100.0 / static_cast<double>(t_));
      if (rng.uniform_double() < eps)
        return static_cast<int>(rng.uniform(static_cast<std::uint32_t>(k)));
      return argmax(q_, rng);
    }
    case Rule::kUcb: {
      std::vector<double> u(q_.size());
      for (std::size_t a = 0; a < q_.size(); ++a) {
        if (n_[a] == 0) return static_cast<int>(a);  // every arm once first
        u[a] = q_[a] +
               cfg_.c * std::sqrt(std::log(static_cast<double>(t_)) / static_cast<double>(n_[a]));
      }
      return argmax(u, rng);
    }
    case Rule::kGradient: {
      const double top = *std::max_element(h_.begin(), h_.end());
      double total = 0;
      std::vector<double> p(h_.size());
      for (std::size_t a = 0; a < h_.size(); ++a) total += (p[a] = std::exp(h_[a] - top));
      double x = rng.uniform_double() * total;
      for (std::size_t a = 0; a < p.size(); ++a)
        if ((x -= p[a]) < 0) return static_cast<int>(a);
      return k - 1;
    }
    case Rule::kThompson: {
      std::vector<double> draw(q_.size());
      for (std::size_t a = 0; a < q_.size(); ++a)
        draw[a] = beta(rng, 1.0 + wins_[a], 1.0 + losses_[a]);
      return argmax(draw, rng);
    }
  }
  return 0;
}

void BanditAgent::update(int arm, double reward) {
  const auto a = static_cast<std::size_t>(arm);
  ++n_[a];
  const double step = cfg_.step_size > 0 ? cfg_.step_size : 1.0 / static_cast<double>(n_[a]);
  q_[a] += step * (reward - q_[a]);
  if (cfg_.rule == BanditAgentConfig::Rule::kThompson) (reward > 0.5 ? wins_[a] : losses_[a]) += 1;
  if (cfg_.rule == BanditAgentConfig::Rule::kGradient) {
    const double baseline = cfg_.baseline ? mean_reward_ : 0.0;
    const double top = *std::max_element(h_.begin(), h_.end());
    double total = 0;
    std::vector<double> p(h_.size());
    for (std::size_t b = 0; b < h_.size(); ++b) total += (p[b] = std::exp(h_[b] - top));
    for (std::size_t b = 0; b < h_.size(); ++b) {
      const double pi = p[b] / total;
      h_[b] += cfg_.alpha * (reward - baseline) * ((b == a ? 1.0 : 0.0) - pi);
    }
  }
  mean_reward_ += (reward - mean_reward_) / static_cast<double>(t_);
}

BanditCurves run_bandit(const BanditAgentConfig& agent, int arms, int runs, int steps,
                        std::uint64_t seed, const std::vector<double>& bernoulli,
                        double mean_shift) {
  BanditCurves out;
  out.reward.assign(static_cast<std::size_t>(steps), 0.0);
  out.optimal.assign(static_cast<std::size_t>(steps), 0.0);
  out.regret.assign(static_cast<std::size_t>(steps), 0.0);
  for (int run = 0; run < runs; ++run) {
    Bandit env = bernoulli.empty() ? Bandit::gaussian(arms) : Bandit::bernoulli(bernoulli);
    env.reset(seed + static_cast<std::uint64_t>(run));
    std::vector<double> means = env.means();
    for (double& m : means) m += mean_shift;
    const int best = env.optimal_arm();
    BanditAgent a(agent, env.arms());
    Rng rng(seed * 7919 + static_cast<std::uint64_t>(run));
    double regret = 0;
    for (int t = 0; t < steps; ++t) {
      const int arm = a.act(rng);
      const double r = env.step(arm).reward + mean_shift;
      a.update(arm, r);
      regret += means[static_cast<std::size_t>(best)] - means[static_cast<std::size_t>(arm)];
      out.reward[static_cast<std::size_t>(t)] += r / runs;
      out.optimal[static_cast<std::size_t>(t)] += (arm == best ? 1.0 : 0.0) / runs;
      out.regret[static_cast<std::size_t>(t)] += regret / runs;
    }
  }
  return out;
}

}  // namespace arbor::rl
