// A multilayer perceptron for the RL agents: fully connected layers with a
// hidden activation and an output activation, batched forward, backward
// into the tensors' gradients (and, for DDPG's actor, into the inputs).
// Tensors are the same Tensor<T> the residual net uses, so one Optimizer
// serves both. The scalar is a parameter so gradient checks run in double.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/rng.h"
#include "nn/buffer.h"
#include "nn/tensor.h"

namespace arbor::nn {

enum class Activation { kLinear, kRelu, kTanh };

struct MlpConfig {
  int inputs = 1;
  std::vector<int> hidden;  // widths of the hidden layers
  int outputs = 1;
  Activation hidden_activation = Activation::kTanh;
  Activation output_activation = Activation::kLinear;
};

template <class T>
class Mlp {
 public:
  explicit Mlp(const MlpConfig& config);

  // PyTorch's default for a Linear layer: weights and biases uniform in
  // +-1/sqrt(fan_in); the last layer's weights and biases are then scaled by
  // output_gain (a small gain starts a policy near uniform).
  void init(Rng& rng, double output_gain = 1.0);

  const MlpConfig& config() const { return config_; }
  std::vector<Tensor<T>>& tensors() { return tensors_; }
  const std::vector<Tensor<T>>& tensors() const { return tensors_; }
  std::size_t parameter_count() const;

  // x [n][inputs] -> y [n][outputs], keeping what backward() needs.
  void forward(std::span<const T> x, int n, std::span<T> y);
  // One input without touching the kept activations (acting in an
  // environment between a forward and its backward is safe).
  void predict(std::span<const T> x, std::span<T> y) const;
  // Accumulates the gradient of a loss with derivatives dy [n][outputs] by
  // the last forward's outputs; writes the derivatives by its inputs to dx
  // when dx is not empty.
  void backward(std::span<const T> dy, std::span<T> dx = {});
  void zero_grad();
  // The derivative of the last forward's outputs along `direction`, a step
  // in parameter space laid out as the tensors in order (forward mode: the
  // Jacobian-vector product TRPO's Fisher products need).
  void jvp(std::span<const T> direction, std::span<T> dy);

  void copy_weights_from(const Mlp& other);
  // this = tau * other + (1 - tau) * this (DDPG's target networks).
  void soft_update(const Mlp& other, double tau);

 private:
  struct Layer {
    int in = 0, out = 0, weight = -1, bias = -1;
    Activation activation = Activation::kLinear;
    Buffer<T> y;  // post-activation output of the last forward
  };

  MlpConfig config_;
  std::vector<Tensor<T>> tensors_;
  std::vector<Layer> layers_;
  int n_ = 0;
  Buffer<T> x_, delta_, next_delta_, tangent_, next_tangent_;
};

// The library holds the float net; Mlp<double> (gradient checks) is
// instantiated by its user from nn/mlp_impl.h.
extern template class Mlp<float>;

}  // namespace arbor::nn
