// AlphaGo's leaf value: V = (1 - lambda) * v + lambda * z, the value net's v
// mixed with the result z of a rollout from the leaf. lambda = 0 is value
// only (no rollout is played), lambda = 1 rollout only (the net still gives
// the priors).
#pragma once

#include <optional>
#include <vector>

#include "engine/evaluator.h"

namespace arbor {

template <class ValueEvaluator, class Rollout = RandomRollout>
struct MixedEvaluator {
  static constexpr bool kGivesPriors = ValueEvaluator::kGivesPriors;
  ValueEvaluator value;
  float lambda = 0.5f;
  Rollout rollout{};

  template <Game S>
  Returns evaluate(const S& state, const ActionList& actions, std::span<float> priors, Rng& rng) {
    const Returns v = value.evaluate(state, actions, priors, rng);
    if (lambda <= 0.0f) return v;
    const Returns z = rollout(state, rng);
    if (lambda >= 1.0f) return z;
    return {(1.0f - lambda) * v[0] + lambda * z[0], (1.0f - lambda) * v[1] + lambda * z[1]};
  }
};

// AlphaGo's two nets at a leaf: the priors from one (the SL policy), the
// value from another (the value net). Without a value evaluator the value
// is a draw, which only a rollout-only search (lambda = 1) may use, since
// it never reads it.
template <class PriorEvaluator, class ValueEvaluator>
struct PriorAndValue {
  static constexpr bool kGivesPriors = true;
  PriorEvaluator prior;
  std::optional<ValueEvaluator> value;

  template <Game S>
  Returns evaluate(const S& state, const ActionList& actions, std::span<float> priors, Rng& rng) {
    prior.evaluate(state, actions, priors, rng);  // its value head is not the value net
    if (!value) return kDraw;
    thread_local std::vector<float> unused;
    unused.resize(priors.size());
    return value->evaluate(state, actions, unused, rng);
  }
};

}  // namespace arbor
