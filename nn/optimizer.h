// First-order optimizers over a network's trainable tensors, learning-rate
// schedules and global-norm gradient clipping. The state (moments and the
// step count) is plain data so that a weight file can carry it and training
// resumes exactly where it stopped.
#pragma once

#include <string>
#include <vector>

#include "nn/model.h"

namespace arbor::nn {

struct LrSchedule {
  enum class Kind { kConstant, kStep, kCosine, kLinear };
  Kind kind = Kind::kConstant;
  double base = 0.01;
  int warmup_steps = 0;   // linear ramp from 0 to base
  int step_every = 1000;  // kStep: multiply by step_gamma every step_every steps
  double step_gamma = 0.1;
  int total_steps = 0;  // kCosine, kLinear: reaches min_lr at total_steps
  double min_lr = 0;

  double at(long step) const;
};

enum class OptimizerKind { kSgd, kAdam };

struct OptimizerConfig {
  OptimizerKind kind = OptimizerKind::kSgd;
  LrSchedule lr;
  double momentum = 0.9;                              // SGD: v = momentum v + g, w -= lr v
  double beta1 = 0.9, beta2 = 0.999, epsilon = 1e-8;  // Adam
  double clip_norm = 0;                               // 0: no clipping
  // Decoupled weight decay (AdamW; Loshchilov & Hutter 2019): each step the
  // decayed tensors (Tensor::decay) shrink by lr * weight_decay of their
  // value, outside Adam's normalisation. An L2 term in the loss instead is
  // normalised like any gradient, so under Adam it pulls weights the data
  // hardly move to zero at the full learning rate.
  double weight_decay = 0;
};

// Parses "sgd" / "adam" and "constant" / "step" / "cosine" / "linear";
// throws NnError.
OptimizerKind optimizer_kind(const std::string& name);
LrSchedule::Kind schedule_kind(const std::string& name);
std::string to_string(OptimizerKind kind);

class Optimizer {
 public:
  Optimizer(const OptimizerConfig& config, const PolicyValueNet<float>& net);
  // Over any list of tensors (an MLP's); step() must get the same list.
  Optimizer(const OptimizerConfig& config, const std::vector<Tensor<float>>& tensors);

  // Clips the gradients (if configured), updates every trainable tensor and
  // refreshes the net. Returns the gradient norm before clipping.
  double step(PolicyValueNet<float>& net);
  double step(std::vector<Tensor<float>>& tensors);

  long steps() const { return step_; }
  double learning_rate() const { return config_.lr.at(step_) * rate_scale_; }
  // A factor on the schedule's rate, for callers that anneal by their own
  // progress (the RL agents by environment steps).
  void set_rate_scale(double scale) { rate_scale_ = scale; }
  const OptimizerConfig& config() const { return config_; }

  // The state, one slot per trainable tensor in the net's order: SGD keeps
  // one moment (velocity), Adam two.
  int moments_per_tensor() const { return config_.kind == OptimizerKind::kAdam ? 2 : 1; }
  std::vector<Buffer<float>>& state() { return state_; }
  const std::vector<Buffer<float>>& state() const { return state_; }
  void set_steps(long steps) { step_ = steps; }

 private:
  OptimizerConfig config_;
  long step_ = 0;
  double rate_scale_ = 1;
  std::vector<Buffer<float>> state_;
};

}  // namespace arbor::nn
