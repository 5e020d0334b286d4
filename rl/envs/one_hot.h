// A finite-state environment seen through one-hot observations, so the
// function-approximation agents (DQN) run on the tabular worlds: with no
// hidden layer, the Q-network over one-hot inputs is a Q-table plus a bias.
#pragma once

#include <memory>

#include "rl/env.h"

namespace arbor::rl {

template <class E>
class OneHot : public Env<Box, Discrete> {
 public:
  explicit OneHot(E env)
      : env_(std::move(env)),
        obs_({static_cast<int>(env_.observation_space().n())}, 0.0, 1.0, DType::kFloat32) {}
  std::pair<std::vector<double>, Info> reset(
      std::optional<std::uint64_t> seed = std::nullopt) override {
    auto [s, info] = env_.reset(seed);
    return {encode(s), info};
  }
  StepResult<std::vector<double>> step(const std::int64_t& action) override {
    auto r = env_.step(action);
    return {encode(r.observation), r.reward, r.terminated, r.truncated, r.info};
  }
  const Box& observation_space() const override { return obs_; }
  const Discrete& action_space() const override { return env_.action_space(); }
  E& inner() { return env_; }

 private:
  std::vector<double> encode(std::int64_t s) const {
    std::vector<double> x(obs_.size(), 0.0);
    x[static_cast<std::size_t>(s - env_.observation_space().start())] = 1.0;
    return x;
  }
  E env_;
  Box obs_;
};

}  // namespace arbor::rl
