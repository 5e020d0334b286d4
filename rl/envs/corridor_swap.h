// A cooperative task for two agents that needs coordination: they swap the
// ends of a corridor that has one bay beside its middle,
//     ##.##
//     0...1
// agent 0 starting at the left end bound for the right, agent 1 the other
// way. They cannot pass each other in the corridor, so one must step into
// the bay and wait. Moves are simultaneous (0 stay, 1 up, 2 right, 3 down,
// 4 left); a move into a wall stays put; two agents bound for one cell, or
// for each other's cells, both stay; an agent cannot enter the cell of one
// that stays. Every step costs both agents 1 (one shared reward); the
// episode ends when both stand on their goals at once, or is truncated
// after max_steps.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "rl/envs/toy_text.h"
#include "rl/multi_agent.h"

namespace arbor::rl {

class CorridorSwap : public ParallelEnv<Discrete, Discrete> {
 public:
  static constexpr int kMoves = 5;
  explicit CorridorSwap(int max_steps = 50);

  int num_agents() const override { return 2; }
  std::string agent_name(int agent) const override { return "agent_" + std::to_string(agent); }
  // Both agents observe the joint state: agent 0's cell * cells + agent 1's.
  std::pair<std::vector<std::int64_t>, std::vector<Info>> reset(
      std::optional<std::uint64_t> seed = std::nullopt) override;
  ParallelStep<std::int64_t> step(const std::vector<std::int64_t>& actions) override;
  const Discrete& observation_space(int) const override { return observations_; }
  const Discrete& action_space(int) const override { return actions_; }

  int num_cells() const { return static_cast<int>(cells_.size()); }
  int num_states() const { return num_cells() * num_cells(); }
  int start_state() const { return start_[0] * num_cells() + start_[1]; }
  bool is_goal(int state) const;
  // Where the joint moves (a0, a1) take the joint `state`.
  int next_state(int state, int a0, int a1) const;
  int max_steps() const { return max_steps_; }

 private:
  std::vector<std::array<int, 2>> cells_;           // (row, column) of each open cell
  std::vector<std::array<int, kMoves>> neighbour_;  // the cell each move leads to
  int start_[2] = {0, 0}, goal_[2] = {0, 0};
  int max_steps_, steps_ = 0, state_ = 0;
  Discrete observations_{1}, actions_{kMoves};
  EpisodeGuard guard_;
};

// The same task as one MDP over joint actions (a0 * 5 + a1): what a joint
// action learner, and dynamic programming, see.
class CorridorSwapJoint : public TabularEnv {
 public:
  explicit CorridorSwapJoint(const CorridorSwap& task);
};

}  // namespace arbor::rl
