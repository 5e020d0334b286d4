// Mlp's definitions: nn/mlp.cpp instantiates the float net the agents use;
// a test that checks gradients in double instantiates Mlp<double> from this
// header itself, so the library is not compiled twice over.
#pragma once

#include "nn/mlp.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "nn/gemm.h"

namespace arbor::nn {
namespace mlp_detail {

template <class T>
using RowMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <class T>
using Map = Eigen::Map<RowMatrix<T>>;
template <class T>
using ConstMap = Eigen::Map<const RowMatrix<T>>;

template <class T>
void activate(Activation a, T* v, std::size_t n) {
  if (a == Activation::kRelu)
    for (std::size_t i = 0; i < n; ++i) v[i] = v[i] > T(0) ? v[i] : T(0);
  else if (a == Activation::kTanh)
    for (std::size_t i = 0; i < n; ++i) v[i] = std::tanh(v[i]);
}

// d *= f'(pre-activation), written through the output y = f(pre).
template <class T>
void activate_backward(Activation a, T* d, const T* y, std::size_t n) {
  if (a == Activation::kRelu)
    for (std::size_t i = 0; i < n; ++i) d[i] = y[i] > T(0) ? d[i] : T(0);
  else if (a == Activation::kTanh)
    for (std::size_t i = 0; i < n; ++i) d[i] *= T(1) - y[i] * y[i];
}

}  // namespace mlp_detail

template <class T>
Mlp<T>::Mlp(const MlpConfig& config) : config_(config) {
  ARBOR_CHECK(config.inputs > 0 && config.outputs > 0);
  std::vector<int> widths{config.inputs};
  widths.insert(widths.end(), config.hidden.begin(), config.hidden.end());
  widths.push_back(config.outputs);
  for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
    ARBOR_CHECK(widths[l + 1] > 0);
    Layer layer;
    layer.in = widths[l];
    layer.out = widths[l + 1];
    layer.activation = l + 2 == widths.size() ? config.output_activation : config.hidden_activation;
    const std::string prefix = "fc" + std::to_string(l);
    for (const bool is_bias : {false, true}) {
      Tensor<T> t;
      t.name = prefix + (is_bias ? ".bias" : ".weight");
      t.shape = is_bias ? std::vector<int>{layer.out} : std::vector<int>{layer.out, layer.in};
      const std::size_t size = static_cast<std::size_t>(layer.out) * (is_bias ? 1 : layer.in);
      t.value.assign(size, T(0));
      t.grad.assign(size, T(0));
      t.decay = !is_bias;
      (is_bias ? layer.bias : layer.weight) = static_cast<int>(tensors_.size());
      tensors_.push_back(std::move(t));
    }
    layers_.push_back(std::move(layer));
  }
}

template <class T>
void Mlp<T>::init(Rng& rng, double output_gain) {
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(layers_[l].in));
    const double gain = l + 1 == layers_.size() ? output_gain : 1.0;
    for (const int index : {layers_[l].weight, layers_[l].bias})
      for (T& v : tensors_[static_cast<std::size_t>(index)].value)
        v = static_cast<T>(gain * bound * (2 * rng.uniform_double() - 1));
  }
}

template <class T>
std::size_t Mlp<T>::parameter_count() const {
  std::size_t n = 0;
  for (const Tensor<T>& t : tensors_) n += t.size();
  return n;
}

template <class T>
void Mlp<T>::forward(std::span<const T> x, int n, std::span<T> y) {
  ARBOR_CHECK_EQ(x.size(), static_cast<std::size_t>(n) * config_.inputs);
  ARBOR_CHECK_EQ(y.size(), static_cast<std::size_t>(n) * config_.outputs);
  n_ = n;
  x_.assign(x.begin(), x.end());
  const Buffer<T>* in = &x_;
  for (Layer& layer : layers_) {
    layer.y.resize(static_cast<std::size_t>(n) * layer.out);
    const ConstMatrix<T> w{tensors_[static_cast<std::size_t>(layer.weight)].value.data(), layer.out,
                           layer.in};
    const Eigen::Map<const Eigen::Matrix<T, 1, Eigen::Dynamic>> b(
        tensors_[static_cast<std::size_t>(layer.bias)].value.data(), layer.out);
    set_product<T>({layer.y.data(), n, layer.out}, {in->data(), n, layer.in}, w.t());
    mlp_detail::Map<T>(layer.y.data(), n, layer.out).rowwise() += b;
    mlp_detail::activate(layer.activation, layer.y.data(), layer.y.size());
    in = &layer.y;
  }
  std::copy(in->begin(), in->end(), y.begin());
}

template <class T>
void Mlp<T>::predict(std::span<const T> x, std::span<T> y) const {
  ARBOR_CHECK_EQ(x.size(), static_cast<std::size_t>(config_.inputs));
  ARBOR_CHECK_EQ(y.size(), static_cast<std::size_t>(config_.outputs));
  // Small nets: a plain loop beats setting up matrix products for one row.
  thread_local std::vector<T> a, b;
  a.assign(x.begin(), x.end());
  for (const Layer& layer : layers_) {
    const T* w = tensors_[static_cast<std::size_t>(layer.weight)].value.data();
    const T* bias = tensors_[static_cast<std::size_t>(layer.bias)].value.data();
    b.resize(static_cast<std::size_t>(layer.out));
    for (int o = 0; o < layer.out; ++o) {
      T sum = bias[o];
      const T* row = w + static_cast<std::size_t>(o) * layer.in;
      for (int i = 0; i < layer.in; ++i) sum += row[i] * a[static_cast<std::size_t>(i)];
      b[static_cast<std::size_t>(o)] = sum;
    }
    mlp_detail::activate(layer.activation, b.data(), b.size());
    std::swap(a, b);
  }
  std::copy(a.begin(), a.end(), y.begin());
}

template <class T>
void Mlp<T>::backward(std::span<const T> dy, std::span<T> dx) {
  ARBOR_CHECK(n_ > 0);
  ARBOR_CHECK_EQ(dy.size(), static_cast<std::size_t>(n_) * config_.outputs);
  delta_.assign(dy.begin(), dy.end());
  for (std::size_t l = layers_.size(); l-- > 0;) {
    Layer& layer = layers_[l];
    mlp_detail::activate_backward(layer.activation, delta_.data(), layer.y.data(), delta_.size());
    const Buffer<T>& in = l == 0 ? x_ : layers_[l - 1].y;
    Tensor<T>& w = tensors_[static_cast<std::size_t>(layer.weight)];
    Tensor<T>& b = tensors_[static_cast<std::size_t>(layer.bias)];
    const ConstMatrix<T> d{delta_.data(), n_, layer.out};
    add_product<T>({w.grad.data(), layer.out, layer.in}, d.t(), {in.data(), n_, layer.in});
    Eigen::Map<Eigen::Matrix<T, 1, Eigen::Dynamic>>(b.grad.data(), layer.out) +=
        mlp_detail::ConstMap<T>(delta_.data(), n_, layer.out).colwise().sum();
    if (l == 0 && dx.empty()) break;
    next_delta_.resize(static_cast<std::size_t>(n_) * layer.in);
    set_product<T>({next_delta_.data(), n_, layer.in}, d, {w.value.data(), layer.out, layer.in});
    std::swap(delta_, next_delta_);
  }
  if (!dx.empty()) {
    ARBOR_CHECK_EQ(dx.size(), delta_.size());
    std::copy(delta_.begin(), delta_.end(), dx.begin());
  }
}

template <class T>
void Mlp<T>::jvp(std::span<const T> direction, std::span<T> dy) {
  ARBOR_CHECK(n_ > 0);
  ARBOR_CHECK_EQ(direction.size(), parameter_count());
  ARBOR_CHECK_EQ(dy.size(), static_cast<std::size_t>(n_) * config_.outputs);
  std::size_t offset = 0;
  std::vector<std::size_t> starts;
  for (const Tensor<T>& t : tensors_) {
    starts.push_back(offset);
    offset += t.size();
  }
  tangent_.assign(static_cast<std::size_t>(n_) * config_.inputs, T(0));
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const Layer& layer = layers_[l];
    const Buffer<T>& in = l == 0 ? x_ : layers_[l - 1].y;
    const ConstMatrix<T> w{tensors_[static_cast<std::size_t>(layer.weight)].value.data(), layer.out,
                           layer.in};
    const ConstMatrix<T> dw{direction.data() + starts[static_cast<std::size_t>(layer.weight)],
                            layer.out, layer.in};
    const Eigen::Map<const Eigen::Matrix<T, 1, Eigen::Dynamic>> db(
        direction.data() + starts[static_cast<std::size_t>(layer.bias)], layer.out);
    next_tangent_.resize(static_cast<std::size_t>(n_) * layer.out);
    const Matrix<T> dz{next_tangent_.data(), n_, layer.out};
    // z = in W^T + b, so dz = d(in) W^T + in dW^T + db.
    set_product<T>(dz, {tangent_.data(), n_, layer.in}, w.t());
    add_product<T>(dz, {in.data(), n_, layer.in}, dw.t());
    mlp_detail::Map<T>(next_tangent_.data(), n_, layer.out).rowwise() += db;
    mlp_detail::activate_backward(layer.activation, next_tangent_.data(), layer.y.data(),
                                  next_tangent_.size());
    std::swap(tangent_, next_tangent_);
  }
  std::copy(tangent_.begin(), tangent_.end(), dy.begin());
}

template <class T>
void Mlp<T>::zero_grad() {
  for (Tensor<T>& t : tensors_) std::fill(t.grad.begin(), t.grad.end(), T(0));
}

template <class T>
void Mlp<T>::copy_weights_from(const Mlp& other) {
  ARBOR_CHECK_EQ(other.tensors_.size(), tensors_.size());
  for (std::size_t i = 0; i < tensors_.size(); ++i) {
    ARBOR_CHECK(other.tensors_[i].shape == tensors_[i].shape);
    tensors_[i].value = other.tensors_[i].value;
  }
}

template <class T>
void Mlp<T>::soft_update(const Mlp& other, double tau) {
  ARBOR_CHECK_EQ(other.tensors_.size(), tensors_.size());
  const auto t = static_cast<T>(tau), keep = static_cast<T>(1 - tau);
  for (std::size_t i = 0; i < tensors_.size(); ++i) {
    Buffer<T>& mine = tensors_[i].value;
    const Buffer<T>& theirs = other.tensors_[i].value;
    ARBOR_CHECK_EQ(mine.size(), theirs.size());
    for (std::size_t k = 0; k < mine.size(); ++k) mine[k] = keep * mine[k] + t * theirs[k];
  }
}

}  // namespace arbor::nn
