// Exact game values by exhaustive negamax with a transposition table: the
// independent truth that search tests compare against. For tiny games only.
#pragma once

#include <unordered_map>
#include <vector>

#include "games/game.h"

namespace arbor::testing {

template <Game S>
class Minimax {
 public:
  // Game-theoretic value for the player to move, in [-1, 1].
  float value(const S& state) {
    if (state.is_terminal()) return state.returns()[state.to_move()];
    const auto it = table_.find(state.hash());
    if (it != table_.end()) return it->second;
    ActionList actions;
    state.legal_actions(actions);
    float best = -2.0f;
    for (Action a : actions) {
      S next = state;
      next.apply(a);
      const float v = next.to_move() == state.to_move() ? value(next) : -value(next);
      best = std::max(best, v);
    }
    table_.emplace(state.hash(), best);
    return best;
  }

  // The actions that keep the game-theoretic value.
  std::vector<Action> optimal_actions(const S& state) {
    const float best = value(state);
    std::vector<Action> out;
    ActionList actions;
    state.legal_actions(actions);
    for (Action a : actions) {
      S next = state;
      next.apply(a);
      const float v = next.to_move() == state.to_move() ? value(next) : -value(next);
      if (v == best) out.push_back(a);
    }
    return out;
  }

 private:
  std::unordered_map<std::uint64_t, float> table_;
};

// Every non-terminal position reachable from `start`, each once (by hash).
template <Game S>
std::vector<S> reachable_positions(const S& start) {
  std::vector<S> out;
  std::unordered_map<std::uint64_t, bool> seen;
  std::vector<S> stack{start};
  while (!stack.empty()) {
    S s = stack.back();
    stack.pop_back();
    if (s.is_terminal() || !seen.emplace(s.hash(), true).second) continue;
    out.push_back(s);
    ActionList actions;
    s.legal_actions(actions);
    for (Action a : actions) {
      S next = s;
      next.apply(a);
      stack.push_back(next);
    }
  }
  return out;
}

}  // namespace arbor::testing
