#include "nn/optimizer.h"

#include <cmath>
#include <numbers>

#include "core/check.h"

namespace arbor::nn {

double LrSchedule::at(long step) const {
  if (warmup_steps > 0 && step < warmup_steps)
    return base * static_cast<double>(step + 1) / warmup_steps;
  switch (kind) {
    case Kind::kConstant:
      return base;
    case Kind::kStep:
      return base * std::pow(step_gamma, static_cast<double>(step / std::max(1, step_every)));
    case Kind::kCosine: {
      if (total_steps <= warmup_steps) return base;
      const double t =
          std::min(1.0, static_cast<double>(step - warmup_steps) / (total_steps - warmup_steps));
      return min_lr + 0.5 * (base - min_lr) * (1 + std::cos(std::numbers::pi * t));
    }
    case Kind::kLinear: {
      if (total_steps <= warmup_steps) return base;
      const double t =
          std::min(1.0, static_cast<double>(step - warmup_steps) / (total_steps - warmup_steps));
      return base + t * (min_lr - base);
    }
  }
  return base;
}

OptimizerKind optimizer_kind(const std::string& name) {
  if (name == "sgd") return OptimizerKind::kSgd;
  if (name == "adam") return OptimizerKind::kAdam;
  throw NnError("unknown optimizer '" + name + "' (known: sgd, adam)");
}

LrSchedule::Kind schedule_kind(const std::string& name) {
  if (name == "constant") return LrSchedule::Kind::kConstant;
  if (name == "step") return LrSchedule::Kind::kStep;
  if (name == "cosine") return LrSchedule::Kind::kCosine;
  if (name == "linear") return LrSchedule::Kind::kLinear;
  throw NnError("unknown learning-rate schedule '" + name +
                "' (known: constant, step, cosine, linear)");
}

std::string to_string(OptimizerKind kind) { return kind == OptimizerKind::kAdam ? "adam" : "sgd"; }

Optimizer::Optimizer(const OptimizerConfig& config, const PolicyValueNet<float>& net)
    : Optimizer(config, net.tensors()) {}

Optimizer::Optimizer(const OptimizerConfig& config, const std::vector<Tensor<float>>& tensors)
    : config_(config) {
  for (const Tensor<float>& t : tensors)
    if (t.trainable())
      for (int k = 0; k < moments_per_tensor(); ++k) state_.emplace_back(t.size(), 0.0f);
}

double Optimizer::step(PolicyValueNet<float>& net) {
  const double norm = step(net.tensors());
  net.weights_changed();
  return norm;
}

double Optimizer::step(std::vector<Tensor<float>>& tensors) {
  double sq = 0;
  for (const Tensor<float>& t : tensors)
    if (!t.frozen)
      for (float g : t.grad) sq += static_cast<double>(g) * g;
  const double norm = std::sqrt(sq);
  const float scale = config_.clip_norm > 0 && norm > config_.clip_norm
                          ? static_cast<float>(config_.clip_norm / norm)
                          : 1.0f;
  const auto lr = static_cast<float>(config_.lr.at(step_) * rate_scale_);
  ++step_;
  if (config_.weight_decay > 0) {
    const auto keep = static_cast<float>(1 - lr * config_.weight_decay);
    for (Tensor<float>& t : tensors)
      if (t.trainable() && t.decay && !t.frozen)
        for (float& w : t.value) w *= keep;
  }
  std::size_t slot = 0;
  const int k = moments_per_tensor();
  if (config_.kind == OptimizerKind::kAdam) {
    const double c1 = 1 - std::pow(config_.beta1, static_cast<double>(step_));
    const double c2 = 1 - std::pow(config_.beta2, static_cast<double>(step_));
    const auto b1 = static_cast<float>(config_.beta1), b2 = static_cast<float>(config_.beta2);
    const auto step_size = static_cast<float>(lr / c1);
    const auto inv_c2 = static_cast<float>(1 / c2), eps = static_cast<float>(config_.epsilon);
    for (Tensor<float>& t : tensors) {
      if (!t.trainable()) continue;
      if (t.frozen) {
        slot += static_cast<std::size_t>(k);
        continue;
      }
      Buffer<float>& m = state_[slot];
      Buffer<float>& v = state_[slot + 1];
      for (std::size_t i = 0; i < t.size(); ++i) {
        const float g = t.grad[i] * scale;
        m[i] = b1 * m[i] + (1 - b1) * g;
        v[i] = b2 * v[i] + (1 - b2) * g * g;
        t.value[i] -= step_size * m[i] / (std::sqrt(v[i] * inv_c2) + eps);
      }
      slot += static_cast<std::size_t>(k);
    }
  } else {
    const auto mu = static_cast<float>(config_.momentum);
    for (Tensor<float>& t : tensors) {
      if (!t.trainable()) continue;
      if (t.frozen) {
        slot += static_cast<std::size_t>(k);
        continue;
      }
      Buffer<float>& vel = state_[slot];
      for (std::size_t i = 0; i < t.size(); ++i) {
        vel[i] = mu * vel[i] + t.grad[i] * scale;
        t.value[i] -= lr * vel[i];
      }
      slot += static_cast<std::size_t>(k);
    }
  }
  return norm;
}

}  // namespace arbor::nn
