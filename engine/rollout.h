// Leaf evaluation by random playout. A game may supply a faster playout of
// its own (`state.playout(rng)` returning the final Returns, e.g. Go's
// eye-avoiding playout on the fast board); otherwise uniform random legal
// moves are played to the end.
#pragma once

#include <span>
#include <utility>

#include "games/game.h"

namespace arbor {

// Uniform random legal moves to the end, whatever the game offers.
template <Game S>
Returns uniform_playout(S state, Rng& rng) {
  ActionList actions;
  while (!state.is_terminal()) {
    state.legal_actions(actions);
    state.apply(actions[rng.uniform(static_cast<std::uint32_t>(actions.size()))]);
  }
  return state.returns();
}

template <Game S>
Returns random_playout(S state, Rng& rng) {
  if constexpr (requires {
                  { state.playout(rng) } -> std::same_as<Returns>;
                }) {
    return state.playout(rng);
  } else {
    return uniform_playout(std::move(state), rng);
  }
}

// The playouts as a value: uniform random (or the game's own) ...
struct RandomRollout {
  template <Game S>
  Returns operator()(const S& state, Rng& rng) const {
    return random_playout(state, rng);
  }
};

// ... or drawn from a move policy over the game's move features, for a game
// that offers them (`state.playout_with(rng, score)`, Go); Policy has
// `float score(std::span<const int> feature_ids) const` (nn::LinearPolicy).
// Other games, and a rollout given no policy, fall back to random playouts.
template <class Policy>
struct PolicyRollout {
  const Policy* policy = nullptr;
  template <Game S>
  Returns operator()(const S& state, Rng& rng) const {
    if (policy == nullptr) return random_playout(state, rng);
    const auto score = [this](std::span<const int> ids) { return policy->score(ids); };
    if constexpr (requires { state.playout_with(rng, score); }) {
      return state.playout_with(rng, score);
    } else {
      return random_playout(state, rng);
    }
  }
};

}  // namespace arbor
