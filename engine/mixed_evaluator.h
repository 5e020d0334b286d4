// AlphaGo's leaf value: V = (1 - lambda) * v + lambda * z, the value net's v
// mixed with the result z of a rollout from the leaf. lambda = 0 is value
// only (no rollout is played), lambda = 1 rollout only (the net still gives
// the priors).
#pragma once

#include "engine/evaluator.h"

namespace arbor {

template <class ValueEvaluator>
struct MixedEvaluator {
  static constexpr bool kGivesPriors = ValueEvaluator::kGivesPriors;
  ValueEvaluator value;
  float lambda = 0.5f;

  template <Game S>
  Returns evaluate(const S& state, const ActionList& actions, std::span<float> priors, Rng& rng) {
    const Returns v = value.evaluate(state, actions, priors, rng);
    if (lambda <= 0.0f) return v;
    const Returns z = random_playout(state, rng);
    if (lambda >= 1.0f) return z;
    return {(1.0f - lambda) * v[0] + lambda * z[0], (1.0f - lambda) * v[1] + lambda * z[1]};
  }
};

}  // namespace arbor
