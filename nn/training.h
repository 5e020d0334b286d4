// One optimisation step of the policy-value net on a batch of (planes, pi, z).
#pragma once

#include <cstdint>
#include <vector>

#include "nn/buffer.h"
#include "nn/loss.h"
#include "nn/model.h"
#include "nn/optimizer.h"

namespace arbor::nn {

struct TrainingBatch {
  int size = 0;
  Buffer<float> inputs;             // [size][planes][height][width]
  Buffer<float> policy;             // [size][num_actions], each row sums to 1
  Buffer<float> value;              // [size], z from the mover's view
  std::vector<std::uint8_t> legal;  // [size][num_actions] or empty (all legal)
  // Weights of the two loss terms: a supervised policy trains with value
  // weight 0, a value net with policy weight 0.
  float policy_weight = 1.0f;
  float value_weight = 1.0f;
  // The aux heads' targets (allocated for a net with them; see AuxSpans):
  // a sample of aux_mask 0 has none (its game was resigned).
  Buffer<float> ownership;        // [size][area]
  Buffer<float> score;            // [size]
  Buffer<float> aux_mask;         // [size], 1 or 0
  float ownership_weight = 0.0f;  // 0 (both): the aux heads are frozen
  float score_weight = 0.0f;

  void resize(const NetConfig& config, int n, bool with_legal);
};

struct StepReport {
  LossTerms loss;
  double grad_norm = 0;
  double learning_rate = 0;
};

// Forward in training mode, loss, backward, L2 as weight decay, update. A
// head whose loss weight is 0 is frozen: the step leaves it exactly as it was
// (the aux heads when both their weights are 0).
StepReport train_step(PolicyValueNet<float>& net, Optimizer& optimizer, const TrainingBatch& batch,
                      double l2);

// The loss on a batch with the running BatchNorm statistics, no update.
LossTerms evaluate_loss(PolicyValueNet<float>& net, const TrainingBatch& batch, double l2);

}  // namespace arbor::nn
