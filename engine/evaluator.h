// How the search values a leaf. An evaluator returns the leaf's value for
// each player; one with kGivesPriors also fills prior probabilities for the
// leaf's legal actions, and the search then expands and evaluates in one
// step (PUCT with a net). One without priors (rollouts) gets uniform priors,
// and the search descends one step further after expanding (classic UCT).
#pragma once

#include <span>

#include "engine/rollout.h"
#include "games/game.h"

namespace arbor {

template <class E, class S>
concept Evaluator = Game<S> &&
    requires(E& e, const S& s, const ActionList& actions, std::span<float> priors, Rng& rng) {
  { E::kGivesPriors } -> std::convertible_to<bool>;
  { e.evaluate(s, actions, priors, rng) } -> std::same_as<Returns>;
};

// Value by one random playout to the end of the game.
struct RolloutEvaluator {
  static constexpr bool kGivesPriors = false;
  template <Game S>
  Returns evaluate(const S& state, const ActionList& /*actions*/, std::span<float> /*priors*/,
                   Rng& rng) {
    return random_playout(state, rng);
  }
};

// Priors from the game's own hand-made move scores (gomoku: its threat
// patterns, `state.move_priors(actions, priors)`; uniform for a game
// without them) and the value of one of its playouts: PUCT without a net.
struct HeuristicPriorRolloutEvaluator {
  static constexpr bool kGivesPriors = true;
  template <Game S>
  Returns evaluate(const S& state, const ActionList& actions, std::span<float> priors, Rng& rng) {
    if (!priors.empty()) {
      if constexpr (requires { state.move_priors(actions, priors); }) {
        state.move_priors(actions, priors);
      } else {
        for (float& x : priors) x = 1.0f / static_cast<float>(actions.size());
      }
    }
    return random_playout(state, rng);
  }
};

// Value by one uniform random playout, ignoring the game's own (tactical)
// playout: pure MCTS, the yardstick an engine's tactics are measured by.
struct UniformRolloutEvaluator {
  static constexpr bool kGivesPriors = false;
  template <Game S>
  Returns evaluate(const S& state, const ActionList& /*actions*/, std::span<float> /*priors*/,
                   Rng& rng) {
    return uniform_playout(state, rng);
  }
};

// Uniform priors and a value of 0 (terminal states aside): PUCT without a
// net, so engine tests need no trained weights.
struct UniformEvaluator {
  static constexpr bool kGivesPriors = true;
  template <Game S>
  Returns evaluate(const S& /*state*/, const ActionList& actions, std::span<float> priors,
                   Rng& /*rng*/) {
    const float p = actions.empty() ? 0.0f : 1.0f / static_cast<float>(actions.size());
    for (float& x : priors) x = p;
    return kDraw;
  }
};

}  // namespace arbor
