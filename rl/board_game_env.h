// Any of Arbor's board games as a turn-based two-agent environment, so that
// RL agents and the search engines can meet on the same boards. The game
// type is a parameter with the Game concept's shape (games/game.h); rl/
// does not include games/, the caller names the type.
//
// Agent i is player i. observe(i) is the position's feature planes as the
// game encodes them for its mover, taken when agent i last had the move (or
// now, when it has it): each agent sees the board from its own side. The
// mask marks the legal actions. A step by the agent to move applies its
// action; at the end each agent's reward is its return (+1 win, -1 loss,
// 0 draw), and 0 on every other step.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rl/multi_agent.h"

namespace arbor::rl {

template <class S>
class BoardGameEnv : public TurnEnv<Box, Discrete> {
 public:
  explicit BoardGameEnv(S start)
      : start_(start),
        state_(start),
        observations_(shape_of(start), -std::numeric_limits<double>::infinity(),
                      std::numeric_limits<double>::infinity()),
        actions_(start.num_actions()) {}

  int num_agents() const override { return 2; }
  std::string agent_name(int agent) const override {
    return std::string(S::kName) + "_player_" + std::to_string(agent);
  }
  // The start position is fixed; the seed is not used (the game has no
  // chance of its own).
  void reset(std::optional<std::uint64_t> = std::nullopt) override {
    state_ = start_;
    rewards_ = {0, 0};
    cumulative_ = {0, 0};
    seen_[0] = seen_[1] = {};
    seen_[state_.to_move()] = encode();
    live_ = !state_.is_terminal();
  }
  int agent_selection() const override { return state_.to_move(); }
  std::vector<double> observe(int agent) const override {
    if (agent != 0 && agent != 1) throw std::out_of_range("BoardGameEnv: agents are 0 and 1");
    const auto& planes = seen_[agent];
    return planes.empty() ? std::vector<double>(observations_.size(), 0.0) : planes;
  }
  std::vector<char> action_mask() const override {
    std::vector<char> mask(static_cast<std::size_t>(state_.num_actions()), 0);
    if (!state_.is_terminal())
      for (int a = 0; a < state_.num_actions(); ++a) mask[a] = state_.is_legal(a);
    return mask;
  }
  void step(const std::int64_t& action) override {
    check_action(actions_, action);
    if (!live_) throw std::logic_error("BoardGameEnv: step() before reset() or after the game");
    const auto a = static_cast<decltype(state_.num_actions())>(action);
    if (!state_.is_legal(a))
      throw SpaceError(std::string(S::kName) + ": illegal move " + state_.action_to_string(a));
    state_.apply(a);
    rewards_ = {0, 0};
    if (state_.is_terminal()) {
      const auto r = state_.returns();
      rewards_ = {r[0], r[1]};
      cumulative_ = rewards_;
      live_ = false;
    } else {
      seen_[state_.to_move()] = encode();
    }
  }
  const std::vector<double>& rewards() const override { return rewards_; }
  const std::vector<double>& cumulative_rewards() const override { return cumulative_; }
  bool terminated() const override { return !live_ && state_.is_terminal(); }
  bool truncated() const override { return false; }
  const Box& observation_space(int) const override { return observations_; }
  const Discrete& action_space(int) const override { return actions_; }

  const S& state() const { return state_; }

 private:
  static std::vector<int> shape_of(const S& s) {
    const auto shape = s.plane_shape();
    return {shape.planes, shape.height, shape.width};
  }
  std::vector<double> encode() const {
    std::vector<float> planes(static_cast<std::size_t>(state_.plane_shape().size()));
    state_.encode(planes);
    return {planes.begin(), planes.end()};
  }

  S start_, state_;
  Box observations_;
  Discrete actions_;
  std::vector<double> seen_[2];
  std::vector<double> rewards_{0, 0}, cumulative_{0, 0};
  bool live_ = false;
};

}  // namespace arbor::rl
