// Leaf evaluation by random playout. A game may supply a faster playout of
// its own (`state.playout(rng)` returning the final Returns, e.g. Go's
// eye-avoiding playout on the fast board); otherwise uniform random legal
// moves are played to the end.
#pragma once

#include "games/game.h"

namespace arbor {

template <Game S>
Returns random_playout(S state, Rng& rng) {
  if constexpr (requires {
                  { state.playout(rng) } -> std::same_as<Returns>;
                }) {
    return state.playout(rng);
  } else {
    ActionList actions;
    while (!state.is_terminal()) {
      state.legal_actions(actions);
      state.apply(actions[rng.uniform(static_cast<std::uint32_t>(actions.size()))]);
    }
    return state.returns();
  }
}

}  // namespace arbor
