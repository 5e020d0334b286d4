// The network for search: BatchNorm folded into the convolutions, bias,
// residual and ReLU fused into each convolution's output pass, and every
// buffer allocated once, so a forward allocates nothing. Satisfies the
// Backend shape of engine/batching_evaluator.h.
//
// Not thread-safe: one InferenceNet per thread (or behind one batcher).
#pragma once

#include <vector>

#include "nn/model.h"
#include "nn/winograd.h"

namespace arbor::nn {

class InferenceNet {
 public:
  // Copies and folds the weights: later changes to `net` are not seen.
  explicit InferenceNet(const PolicyValueNet<float>& net, int max_batch = 32);

  const NetConfig& config() const { return config_; }
  int input_size() const { return config_.input_size(); }
  int num_actions() const { return config_.num_actions; }
  int max_batch() const { return max_batch_; }

  // inputs [batch][planes][height][width]; logits [batch][num_actions] (not
  // normalised: mask the illegal actions, then softmax); values [batch] in
  // [-1, 1] from the mover's view. Larger batches run in chunks.
  void evaluate(const float* inputs, int batch, float* logits, float* values);

 private:
  struct Conv {
    Conv3x3<float> conv;
    Buffer<float> bias;
  };
  struct Head {
    Buffer<float> weight;  // [out][channels], folded
    Buffer<float> bias;
  };
  void run(const float* inputs, int n, float* logits, float* values);
  void add_pooled(const Buffer<float>& map, int n);

  NetConfig config_;
  int max_batch_;
  Conv stem_;
  std::vector<Conv> convs_;  // two per block
  // Per block: its pooling map [channels][2 channels], empty if it pools not.
  std::vector<Buffer<float>> gpool_;
  Head policy_conv_, value_conv_;
  Buffer<float> policy_fc_w_, policy_fc_b_, value_fc1_w_, value_fc1_b_, value_fc2_w_;
  float value_fc2_b_ = 0;
  Buffer<float> x0_, a_, b_, pr_, vr_, vh_, pooled_, pool_bias_;
};

}  // namespace arbor::nn
