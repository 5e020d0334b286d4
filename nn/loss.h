// The AlphaGo Zero loss, (z - v)^2 - pi^T log p + c ||theta||^2, per term,
// and the masked softmax that turns logits into priors over legal actions.
#pragma once

#include <cstdint>
#include <span>

namespace arbor::nn {

struct LossTerms {
  double policy = 0;  // mean over the batch of -sum pi log p
  double value = 0;   // mean over the batch of (z - v)^2
  double l2 = 0;      // c ||theta||^2
  // The aux heads' terms (0 for a net without them), unweighted.
  double ownership = 0;  // batch mean of mask * mean over points of (o - t)^2
  double score = 0;      // batch mean of mask * (s - t)^2
  double total() const { return policy + value + l2; }
};

// Batch means of the policy and value terms and their gradients by the
// logits [n][num_actions] and values [n]. `legal` ([n][num_actions], 1 for a
// legal action) may be empty, meaning all actions are legal; an illegal
// action takes no probability and a target on one is a caller's bug.
template <class T>
LossTerms policy_value_loss(std::span<const T> logits, std::span<const T> values,
                            std::span<const float> target_policy,
                            std::span<const float> target_value,
                            std::span<const std::uint8_t> legal, int n, int num_actions,
                            std::span<T> dlogits, std::span<T> dvalues);

// The aux heads' terms of `loss` and their gradients by the outputs. Only
// a sample of mask 1 (its game ended on the board) has targets; the means
// are over the whole batch, so the terms weigh as much as the share of
// such samples.
template <class T>
void aux_loss(std::span<const T> ownership, std::span<const T> score,
              std::span<const float> target_ownership, std::span<const float> target_score,
              std::span<const float> mask, int n, int area, std::span<T> downership,
              std::span<T> dscore, LossTerms& loss);

// priors[i] = softmax of logits over actions[i] only (the legal ones).
void masked_softmax(std::span<const float> logits, std::span<const int> actions,
                    std::span<float> priors);

}  // namespace arbor::nn
