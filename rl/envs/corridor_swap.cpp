#include "rl/envs/corridor_swap.h"

#include <stdexcept>

namespace arbor::rl {
namespace {

const std::vector<std::string> kMap = {"##.##", "0...1"};
constexpr int kDr[CorridorSwap::kMoves] = {0, -1, 0, 1, 0};
constexpr int kDc[CorridorSwap::kMoves] = {0, 0, 1, 0, -1};

}  // namespace

CorridorSwap::CorridorSwap(int max_steps) : max_steps_(max_steps) {
  if (max_steps < 1) throw std::invalid_argument("CorridorSwap: max_steps must be at least 1");
  std::vector<std::vector<int>> index(kMap.size(), std::vector<int>(kMap[0].size(), -1));
  for (int r = 0; r < static_cast<int>(kMap.size()); ++r)
    for (int c = 0; c < static_cast<int>(kMap[r].size()); ++c) {
      const char ch = kMap[r][c];
      if (ch == '#') continue;
      index[r][c] = static_cast<int>(cells_.size());
      if (ch == '0') start_[0] = goal_[1] = index[r][c];
      if (ch == '1') start_[1] = goal_[0] = index[r][c];
      cells_.push_back({r, c});
    }
  for (const auto& [r, c] : cells_) {
    std::array<int, kMoves> to{};
    for (int m = 0; m < kMoves; ++m) {
      const int nr = r + kDr[m], nc = c + kDc[m];
      const bool open = nr >= 0 && nr < static_cast<int>(kMap.size()) && nc >= 0 &&
                        nc < static_cast<int>(kMap[nr].size()) && index[nr][nc] >= 0;
      to[m] = open ? index[nr][nc] : index[r][c];
    }
    neighbour_.push_back(to);
  }
  observations_ = Discrete(num_states());
}

bool CorridorSwap::is_goal(int state) const {
  return state / num_cells() == goal_[0] && state % num_cells() == goal_[1];
}

int CorridorSwap::next_state(int state, int a0, int a1) const {
  const int p0 = state / num_cells(), p1 = state % num_cells();
  int t0 = neighbour_[p0][a0], t1 = neighbour_[p1][a1];
  if (t0 == t1 || (t0 == p1 && t1 == p0)) {
    t0 = p0;  // bound for one cell, or through each other
    t1 = p1;
  } else if (t0 == p1 && t1 == p1) {
    t0 = p0;  // into the cell of one that stays
  } else if (t1 == p0 && t0 == p0) {
    t1 = p1;
  }
  return t0 * num_cells() + t1;
}

std::pair<std::vector<std::int64_t>, std::vector<Info>> CorridorSwap::reset(
    std::optional<std::uint64_t>) {
  state_ = start_state();
  steps_ = 0;
  guard_.started();
  return {{state_, state_}, {{}, {}}};
}

ParallelStep<std::int64_t> CorridorSwap::step(const std::vector<std::int64_t>& actions) {
  if (actions.size() != 2)
    throw SpaceError("CorridorSwap: one action for each of the 2 agents, got " +
                     std::to_string(actions.size()));
  check_action(actions_, actions[0]);
  check_action(actions_, actions[1]);
  guard_.check();
  state_ = next_state(state_, static_cast<int>(actions[0]), static_cast<int>(actions[1]));
  const bool done = is_goal(state_);
  const bool cut = !done && ++steps_ >= max_steps_;
  guard_.ended(done || cut);
  ParallelStep<std::int64_t> s;
  s.observations = {state_, state_};
  s.rewards = {-1.0, -1.0};
  s.terminations = {done, done};
  s.truncations = {cut, cut};
  s.infos = {{}, {}};
  return s;
}

CorridorSwapJoint::CorridorSwapJoint(const CorridorSwap& task)
    : TabularEnv(task.num_states(), CorridorSwap::kMoves * CorridorSwap::kMoves,
                 task.start_state()) {
  for (int s = 0; s < task.num_states(); ++s) {
    if (task.is_goal(s)) mark_terminal(s);
    for (int a = 0; a < num_actions(); ++a) {
      if (task.is_goal(s)) {
        set(s, a, {{1.0, s, 0.0, true}});
        continue;
      }
      const int next = task.next_state(s, a / CorridorSwap::kMoves, a % CorridorSwap::kMoves);
      set(s, a, {{1.0, next, -1.0, task.is_goal(next)}});
    }
  }
}

}  // namespace arbor::rl
