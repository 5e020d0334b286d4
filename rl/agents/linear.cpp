#include "rl/agents/linear.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/random_argmax.h"
#include "rl/envs/classic_control.h"

namespace arbor::rl {

TileCoder::TileCoder(std::vector<double> low, std::vector<double> high, int tilings, int tiles)
    : low_(std::move(low)), tilings_(tilings), tiles_(tiles) {
  per_tiling_ = 1;
  for (std::size_t d = 0; d < low_.size(); ++d) {
    width_.push_back((high[d] - low_[d]) / tiles);
    per_tiling_ *= tiles + 1;
  }
}

void TileCoder::active(const std::vector<double>& x, std::vector<int>& out) const {
  out.clear();
  for (int k = 0; k < tilings_; ++k) {
    int index = 0;
    for (std::size_t d = 0; d < low_.size(); ++d) {
      const double offset = static_cast<double>(k) * static_cast<double>(2 * d + 1) / tilings_;
      int cell =
          static_cast<int>(std::floor((x[d] - low_[d]) / width_[d] + std::fmod(offset, 1.0)));
      cell = std::clamp(cell, 0, tiles_);
      index = index * (tiles_ + 1) + cell;
    }
    out.push_back(k * per_tiling_ + index);
  }
}

void linear_td_lambda(std::vector<double>& w, const Features& features,
                      const std::vector<int>& states, const std::vector<double>& rewards,
                      double alpha, double gamma, double lambda) {
  std::vector<double> z(w.size(), 0.0);
  std::vector<int> f, fn;
  const auto value = [&](const std::vector<int>& idx) {
    double v = 0;
    for (int i : idx) v += w[static_cast<std::size_t>(i)];
    return v;
  };
  for (std::size_t t = 0; t < rewards.size(); ++t) {
    features(states[t], f);
    const bool last = t + 1 == rewards.size();
    double next = 0;
    if (!last) {
      features(states[t + 1], fn);
      next = value(fn);
    }
    const double delta = rewards[t] + gamma * next - value(f);
    for (double& x : z) x *= gamma * lambda;
    for (int i : f) z[static_cast<std::size_t>(i)] += 1.0;
    for (std::size_t i = 0; i < w.size(); ++i) w[i] += alpha * delta * z[i];
  }
}

std::vector<int> mountain_car_sarsa(const MountainCarSarsaConfig& cfg, std::uint64_t seed) {
  MountainCar env;
  const TileCoder coder({MountainCar::kMinPosition, -MountainCar::kMaxSpeed},
                        {MountainCar::kMaxPosition, MountainCar::kMaxSpeed}, cfg.tilings,
                        cfg.tiles);
  const int A = 3;
  std::vector<double> w(static_cast<std::size_t>(coder.size() * A), 0.0);
  const double alpha = cfg.alpha / cfg.tilings;
  Rng rng(seed);
  std::vector<int> f;
  const auto q = [&](const std::vector<int>& idx, int a) {
    double v = 0;
    for (int i : idx) v += w[static_cast<std::size_t>(i * A + a)];
    return v;
  };
  const auto choose = [&](const std::vector<int>& idx) {
    if (cfg.epsilon > 0 && rng.uniform_double() < cfg.epsilon)
      return static_cast<int>(rng.uniform(A));
    RandomArgmax best(rng);
    int pick = 0;
    for (int a = 0; a < A; ++a)
      if (best.offer(q(idx, a))) pick = a;
    return pick;
  };
  std::vector<int> steps_per_episode;
  for (int ep = 0; ep < cfg.episodes; ++ep) {
    auto obs = env.reset(ep == 0 ? std::optional<std::uint64_t>(seed) : std::nullopt).first;
    coder.active(obs, f);
    int a = choose(f);
    int steps = 0;
    while (steps < cfg.max_steps) {
      const auto r = env.step(a);
      ++steps;
      const std::vector<int> f_old = f;
      double target = r.reward;
      int next_a = 0;
      if (!r.terminated) {
        coder.active(r.observation, f);
        next_a = choose(f);
        target += cfg.gamma * q(f, next_a);
      }
      const double delta = target - q(f_old, a);
      for (int i : f_old) w[static_cast<std::size_t>(i * A + a)] += alpha * delta;
      if (r.terminated) break;
      a = next_a;
    }
    steps_per_episode.push_back(steps);
  }
  return steps_per_episode;
}

}  // namespace arbor::rl
