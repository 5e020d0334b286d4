#include "nn/model.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "nn/gemm.h"

namespace arbor::nn {
namespace {

template <class T>
using RowMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <class T>
using Map = Eigen::Map<RowMatrix<T>>;
template <class T>
using ConstMap = Eigen::Map<const RowMatrix<T>>;
template <class T>
using RowVector = Eigen::Map<Eigen::Matrix<T, 1, Eigen::Dynamic>>;

template <class T>
void relu_in_place(Buffer<T>& x) {
  for (T& v : x) v = v > T(0) ? v : T(0);
}
// dx *= (y > 0), where y is the ReLU's output.
template <class T>
void relu_backward(Buffer<T>& dx, const Buffer<T>& y) {
  for (std::size_t i = 0; i < dx.size(); ++i)
    if (!(y[i] > T(0))) dx[i] = T(0);
}

double normal(Rng& rng) {
  // Box-Muller; 1 - u keeps the logarithm finite.
  const double u = 1.0 - rng.uniform_double(), v = rng.uniform_double();
  return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
}

}  // namespace

template <class T>
int PolicyValueNet<T>::add(const std::string& name, std::vector<int> shape, bool trainable,
                           bool decay) {
  Tensor<T> t;
  t.name = name;
  std::size_t size = 1;
  for (int d : shape) size *= static_cast<std::size_t>(d);
  t.shape = std::move(shape);
  t.value.assign(size, T(0));
  if (trainable) t.grad.assign(size, T(0));
  t.decay = decay;
  tensors_.push_back(std::move(t));
  return static_cast<int>(tensors_.size()) - 1;
}

template <class T>
typename PolicyValueNet<T>::Norm PolicyValueNet<T>::add_norm(const std::string& prefix,
                                                             int channels) {
  Norm bn;
  bn.gamma = add(prefix + ".gamma", {channels}, true, false);
  bn.beta = add(prefix + ".beta", {channels}, true, false);
  bn.mean = add(prefix + ".mean", {channels}, false, false);
  bn.var = add(prefix + ".var", {channels}, false, false);
  reset_norm(bn);
  return bn;
}

template <class T>
void PolicyValueNet<T>::reset_norm(const Norm& bn) {
  for (int id : {bn.gamma, bn.beta, bn.mean, bn.var}) {
    const T neutral = id == bn.gamma || id == bn.var ? T(1) : T(0);  // the identity
    std::fill(tensors_[id].value.begin(), tensors_[id].value.end(), neutral);
  }
}

template <class T>
typename PolicyValueNet<T>::Conv PolicyValueNet<T>::add_conv3(const std::string& name, int cin,
                                                              int cout) {
  Conv c;
  c.weight = add(name, {cout, cin, 3, 3}, true, true);
  c.forward = Conv3x3<T>(cin, cout, config_.height, config_.width);
  c.transposed = Conv3x3<T>(cout, cin, config_.height, config_.width);
  return c;
}

template <class T>
PolicyValueNet<T>::PolicyValueNet(const NetConfig& config) : config_(config) {
  validate(config_);
  const int c = config_.channels, area = config_.area();
  stem_ = add_conv3("stem.conv.weight", config_.input_planes, c);
  stem_bn_ = add_norm("stem.bn", c);
  for (int b = 0; b < config_.blocks; ++b) {
    const std::string p = "block" + std::to_string(b);
    Block block;
    block.conv1 = add_conv3(p + ".conv1.weight", c, c);
    block.bn1 = add_norm(p + ".bn1", c);
    block.conv2 = add_conv3(p + ".conv2.weight", c, c);
    block.bn2 = add_norm(p + ".bn2", c);
    blocks_.push_back(std::move(block));
  }
  const int pc = config_.policy_channels, vc = config_.value_channels;
  policy_conv_ = add("policy.conv.weight", {pc, c, 1, 1}, true, true);
  policy_bn_ = add_norm("policy.bn", pc);
  policy_fc_w_ = add("policy.fc.weight", {config_.num_actions, pc * area}, true, true);
  policy_fc_b_ = add("policy.fc.bias", {config_.num_actions}, true, false);
  value_conv_ = add("value.conv.weight", {vc, c, 1, 1}, true, true);
  value_bn_ = add_norm("value.bn", vc);
  value_fc1_w_ = add("value.fc1.weight", {config_.value_hidden, vc * area}, true, true);
  value_fc1_b_ = add("value.fc1.bias", {config_.value_hidden}, true, false);
  value_fc2_w_ = add("value.fc2.weight", {1, config_.value_hidden}, true, true);
  value_fc2_b_ = add("value.fc2.bias", {1}, true, false);
  // After every other tensor, so that a net without them keeps its file layout.
  if (config_.aux_heads) {
    ownership_w_ = add("ownership.conv.weight", {1, c, 1, 1}, true, true);
    ownership_b_ = add("ownership.bias", {1}, true, false);
    score_w_ = add("score.fc.weight", {1, config_.value_hidden}, true, true);
    score_b_ = add("score.fc.bias", {1}, true, false);
  }
  for (int b = 0; b < config_.blocks; ++b)
    if (config_.global_pool_block(b))
      blocks_[b].gpool = add("block" + std::to_string(b) + ".gpool.weight", {c, 2 * c}, true, true);
  weights_changed();
}

template <class T>
void PolicyValueNet<T>::init_tensor(Tensor<T>& t, Rng& rng) {
  std::size_t fan_in = 1;
  for (std::size_t d = 1; d < t.shape.size(); ++d) fan_in *= static_cast<std::size_t>(t.shape[d]);
  // tanh or linear after value.fc2, the aux heads and the pooling maps (added
  // to activations already through their ReLU): unit gain; ReLU elsewhere:
  // He's factor 2.
  const bool relu_after = t.name != "value.fc2.weight" && !t.name.starts_with("ownership.") &&
                          !t.name.starts_with("score.") && !t.name.ends_with(".gpool.weight");
  const double gain = relu_after ? 2.0 : 1.0;
  const double std = std::sqrt(gain / static_cast<double>(fan_in));
  for (T& v : t.value) v = static_cast<T>(std * normal(rng));
}

template <class T>
void PolicyValueNet<T>::init(Rng& rng) {
  for (Tensor<T>& t : tensors_)
    if (t.decay) init_tensor(t, rng);  // biases and BatchNorm keep their neutral values
  weights_changed();
}

template <class T>
void PolicyValueNet<T>::freeze_prefix(const std::string& prefix, bool frozen) {
  for (Tensor<T>& t : tensors_)
    if (t.name.starts_with(prefix)) t.frozen = frozen;
}

template <class T>
bool PolicyValueNet<T>::value_head_collapsed() const {
  // Healthy weights are of order 1 / sqrt(fan-in), 0.01 and more here.
  for (int id : {value_conv_, value_fc1_w_, value_fc2_w_}) {
    bool all_tiny = true;
    for (T v : tensors_[id].value) all_tiny = all_tiny && std::abs(static_cast<double>(v)) < 1e-6;
    if (all_tiny) return true;
  }
  return false;
}

template <class T>
void PolicyValueNet<T>::reinit_value_head(Rng& rng) {
  for (int id : {value_conv_, value_fc1_w_, value_fc2_w_}) init_tensor(tensors_[id], rng);
  for (int id : {value_fc1_b_, value_fc2_b_})
    std::fill(tensors_[id].value.begin(), tensors_[id].value.end(), T(0));
  reset_norm(value_bn_);
  weights_changed();
}

template <class T>
Tensor<T>& PolicyValueNet<T>::tensor(const std::string& name) {
  for (Tensor<T>& t : tensors_)
    if (t.name == name) return t;
  throw NnError("the network has no tensor '" + name + "'");
}

template <class T>
const Tensor<T>& PolicyValueNet<T>::tensor(const std::string& name) const {
  return const_cast<PolicyValueNet*>(this)->tensor(name);
}

template <class T>
std::size_t PolicyValueNet<T>::parameter_count() const {
  std::size_t n = 0;
  for (const Tensor<T>& t : tensors_)
    if (t.trainable()) n += t.size();
  return n;
}

template <class T>
void PolicyValueNet<T>::weights_changed() {
  auto refresh = [&](Conv& conv) {
    const Buffer<T>& w = tensors_[conv.weight].value;
    conv.forward.set_weights(w);
    conv.transposed.set_weights(
        Conv3x3<T>::transposed_weights(w, conv.forward.cin(), conv.forward.cout()));
  };
  refresh(stem_);
  for (Block& b : blocks_) {
    refresh(b.conv1);
    refresh(b.conv2);
  }
}

template <class T>
void PolicyValueNet<T>::zero_grad() {
  for (Tensor<T>& t : tensors_) std::fill(t.grad.begin(), t.grad.end(), T(0));
}

template <class T>
double PolicyValueNet<T>::l2_penalty(double c) const {
  double sum = 0;
  for (const Tensor<T>& t : tensors_)
    if (t.decay && !t.frozen)
      for (T v : t.value) sum += static_cast<double>(v) * static_cast<double>(v);
  return c * sum;
}

template <class T>
void PolicyValueNet<T>::add_l2_gradient(double c) {
  for (Tensor<T>& t : tensors_)
    if (t.decay && !t.frozen)
      for (std::size_t i = 0; i < t.size(); ++i) t.grad[i] += static_cast<T>(2 * c) * t.value[i];
}

template <class T>
void PolicyValueNet<T>::norm_forward(Norm& bn, const Buffer<T>& x, int rows, int channels,
                                     Buffer<T>& y, bool training) {
  const T* gamma = tensors_[bn.gamma].value.data();
  const T* beta = tensors_[bn.beta].value.data();
  T* run_mean = tensors_[bn.mean].value.data();
  T* run_var = tensors_[bn.var].value.data();
  y.resize(x.size());
  Buffer<T> mean(static_cast<std::size_t>(channels)), inv(static_cast<std::size_t>(channels));
  if (training) {
    // Two passes in double: the variance of a large batch loses bits in T.
    std::vector<double> sum(static_cast<std::size_t>(channels), 0.0), sq(sum);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < channels; ++c) sum[c] += x[static_cast<std::size_t>(r) * channels + c];
    for (int c = 0; c < channels; ++c) sum[c] /= rows;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < channels; ++c) {
        const double d = x[static_cast<std::size_t>(r) * channels + c] - sum[c];
        sq[c] += d * d;
      }
    for (int c = 0; c < channels; ++c) {
      const double var = sq[c] / rows;
      mean[c] = static_cast<T>(sum[c]);
      inv[c] = static_cast<T>(1.0 / std::sqrt(var + kBatchNormEpsilon));
      const double unbiased = rows > 1 ? sq[c] / (rows - 1) : var;
      if (tensors_[bn.mean].frozen) continue;
      run_mean[c] =
          static_cast<T>((1 - kBatchNormMomentum) * run_mean[c] + kBatchNormMomentum * sum[c]);
      run_var[c] =
          static_cast<T>((1 - kBatchNormMomentum) * run_var[c] + kBatchNormMomentum * unbiased);
    }
    bn.xhat.resize(x.size());
    bn.inv_std = inv;
  } else {
    for (int c = 0; c < channels; ++c) {
      mean[c] = run_mean[c];
      inv[c] = static_cast<T>(1.0 / std::sqrt(static_cast<double>(run_var[c]) + kBatchNormEpsilon));
    }
  }
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < channels; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * channels + c;
      const T xh = (x[i] - mean[c]) * inv[c];
      if (training) bn.xhat[i] = xh;
      y[i] = gamma[c] * xh + beta[c];
    }
}

// dy (the gradient by the BatchNorm's output) becomes the gradient by its input.
template <class T>
void PolicyValueNet<T>::norm_backward(Norm& bn, Buffer<T>& dy, int rows, int channels) {
  const T* gamma = tensors_[bn.gamma].value.data();
  T* dgamma = tensors_[bn.gamma].grad.data();
  T* dbeta = tensors_[bn.beta].grad.data();
  std::vector<double> sum_dy(static_cast<std::size_t>(channels), 0.0), sum_dy_xhat(sum_dy);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < channels; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * channels + c;
      sum_dy[c] += dy[i];
      sum_dy_xhat[c] += dy[i] * bn.xhat[i];
    }
  for (int c = 0; c < channels; ++c) {
    dgamma[c] += static_cast<T>(sum_dy_xhat[c]);
    dbeta[c] += static_cast<T>(sum_dy[c]);
  }
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < channels; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * channels + c;
      const double k = static_cast<double>(gamma[c]) * bn.inv_std[c] / rows;
      dy[i] = static_cast<T>(
          k * (rows * static_cast<double>(dy[i]) - sum_dy[c] - bn.xhat[i] * sum_dy_xhat[c]));
    }
}

template <class T>
void PolicyValueNet<T>::pool_forward(Block& b, int n) {
  const int area = config_.area(), c = config_.channels;
  b.pooled.resize(static_cast<std::size_t>(n) * 2 * c);
  b.argmax.resize(static_cast<std::size_t>(n) * c);
  for (int s = 0; s < n; ++s) {
    const T* r = b.r1.data() + static_cast<std::size_t>(s) * area * c;
    T* mean = b.pooled.data() + static_cast<std::size_t>(s) * 2 * c;
    T* max = mean + c;
    int* at = b.argmax.data() + static_cast<std::size_t>(s) * c;
    for (int ch = 0; ch < c; ++ch) {
      mean[ch] = T(0);
      max[ch] = r[ch];
      at[ch] = 0;
    }
    for (int q = 0; q < area; ++q)
      for (int ch = 0; ch < c; ++ch) {
        const T v = r[static_cast<std::size_t>(q) * c + ch];
        mean[ch] += v;
        if (v > max[ch]) {
          max[ch] = v;
          at[ch] = q;
        }
      }
    for (int ch = 0; ch < c; ++ch) mean[ch] /= static_cast<T>(area);
  }
  // bias [n][c] = pooled [n][2c] * W^T, added to every point of its sample.
  dbias_.resize(static_cast<std::size_t>(n) * c);
  set_product<T>({dbias_.data(), n, c}, {b.pooled.data(), n, 2 * c},
                 ConstMatrix<T>{tensors_[b.gpool].value.data(), c, 2 * c}.t());
  b.pooled_in.resize(b.r1.size());
  for (int s = 0; s < n; ++s)
    for (int q = 0; q < area; ++q)
      for (int ch = 0; ch < c; ++ch) {
        const std::size_t i = (static_cast<std::size_t>(s) * area + q) * c + ch;
        b.pooled_in[i] = b.r1[i] + dbias_[static_cast<std::size_t>(s) * c + ch];
      }
}

template <class T>
void PolicyValueNet<T>::pool_backward(Block& b, Buffer<T>& d, int n) {
  const int area = config_.area(), c = config_.channels;
  dbias_.assign(static_cast<std::size_t>(n) * c, T(0));
  for (int s = 0; s < n; ++s)
    for (int q = 0; q < area; ++q)
      for (int ch = 0; ch < c; ++ch)
        dbias_[static_cast<std::size_t>(s) * c + ch] +=
            d[(static_cast<std::size_t>(s) * area + q) * c + ch];
  const ConstMatrix<T> dbias{dbias_.data(), n, c};
  add_product<T>({tensors_[b.gpool].grad.data(), c, 2 * c}, dbias.t(), {b.pooled.data(), n, 2 * c});
  dpooled_.resize(static_cast<std::size_t>(n) * 2 * c);
  set_product<T>({dpooled_.data(), n, 2 * c}, dbias, {tensors_[b.gpool].value.data(), c, 2 * c});
  for (int s = 0; s < n; ++s) {
    const T* dmean = dpooled_.data() + static_cast<std::size_t>(s) * 2 * c;
    const T* dmax = dmean + c;
    T* ds = d.data() + static_cast<std::size_t>(s) * area * c;
    for (int q = 0; q < area; ++q)
      for (int ch = 0; ch < c; ++ch)
        ds[static_cast<std::size_t>(q) * c + ch] += dmean[ch] / static_cast<T>(area);
    for (int ch = 0; ch < c; ++ch)
      ds[static_cast<std::size_t>(b.argmax[static_cast<std::size_t>(s) * c + ch]) * c + ch] +=
          dmax[ch];
  }
}

template <class T>
void PolicyValueNet<T>::forward(std::span<const T> inputs, int n, std::span<T> logits,
                                std::span<T> values, bool training, AuxSpans<T> aux) {
  const int area = config_.area(), planes = config_.input_planes, c = config_.channels;
  const int rows = n * area;
  ARBOR_CHECK_EQ(inputs.size(), static_cast<std::size_t>(n) * config_.input_size());
  ARBOR_CHECK_EQ(logits.size(), static_cast<std::size_t>(n) * config_.num_actions);
  ARBOR_CHECK_EQ(values.size(), static_cast<std::size_t>(n));
  aux_ran_ = !aux.empty();
  if (aux_ran_) {
    ARBOR_CHECK(config_.aux_heads != 0);
    ARBOR_CHECK_EQ(aux.ownership.size(), static_cast<std::size_t>(n) * area);
    ARBOR_CHECK_EQ(aux.score.size(), static_cast<std::size_t>(n));
  }
  n_ = n;
  // [n][planes][area] -> [n * area][planes]
  x0_.resize(static_cast<std::size_t>(rows) * planes);
  for (int s = 0; s < n; ++s)
    for (int p = 0; p < planes; ++p)
      for (int q = 0; q < area; ++q)
        x0_[(static_cast<std::size_t>(s) * area + q) * planes + p] =
            inputs[(static_cast<std::size_t>(s) * planes + p) * area + q];
  c0_.resize(static_cast<std::size_t>(rows) * c);
  stem_.forward.forward(x0_.data(), n, c0_.data());
  norm_forward(stem_bn_, c0_, rows, c, a0_, training);
  relu_in_place(a0_);

  const Buffer<T>* x = &a0_;
  for (Block& b : blocks_) {
    b.in = x;
    b.c1.resize(x->size());
    b.conv1.forward.forward(x->data(), n, b.c1.data());
    norm_forward(b.bn1, b.c1, rows, c, b.r1, training);
    relu_in_place(b.r1);
    if (b.gpool >= 0) pool_forward(b, n);
    b.c2.resize(x->size());
    b.conv2.forward.forward(b.conv2_in().data(), n, b.c2.data());
    norm_forward(b.bn2, b.c2, rows, c, b.out, training);
    for (std::size_t i = 0; i < b.out.size(); ++i) b.out[i] += (*x)[i];
    relu_in_place(b.out);
    x = &b.out;
  }
  const ConstMatrix<T> trunk{x->data(), rows, c};

  const int pc = config_.policy_channels, vc = config_.value_channels, na = config_.num_actions;
  pc_.resize(static_cast<std::size_t>(rows) * pc);
  set_product<T>({pc_.data(), rows, pc}, trunk,
                 ConstMatrix<T>{tensors_[policy_conv_].value.data(), pc, c}.t());
  norm_forward(policy_bn_, pc_, rows, pc, pr_, training);
  relu_in_place(pr_);
  set_product<T>({logits.data(), n, na}, {pr_.data(), n, pc * area},
                 ConstMatrix<T>{tensors_[policy_fc_w_].value.data(), na, pc * area}.t());
  Map<T>(logits.data(), n, na).rowwise() += RowVector<T>(tensors_[policy_fc_b_].value.data(), na);

  const int hidden = config_.value_hidden;
  vc_.resize(static_cast<std::size_t>(rows) * vc);
  set_product<T>({vc_.data(), rows, vc}, trunk,
                 ConstMatrix<T>{tensors_[value_conv_].value.data(), vc, c}.t());
  norm_forward(value_bn_, vc_, rows, vc, vr_, training);
  relu_in_place(vr_);
  vh_.resize(static_cast<std::size_t>(n) * hidden);
  set_product<T>({vh_.data(), n, hidden}, {vr_.data(), n, vc * area},
                 ConstMatrix<T>{tensors_[value_fc1_w_].value.data(), hidden, vc * area}.t());
  Map<T>(vh_.data(), n, hidden).rowwise() +=
      RowVector<T>(tensors_[value_fc1_b_].value.data(), hidden);
  relu_in_place(vh_);
  v_.resize(static_cast<std::size_t>(n));
  const T* w2 = tensors_[value_fc2_w_].value.data();
  for (int s = 0; s < n; ++s) {
    T sum = tensors_[value_fc2_b_].value[0];
    for (int k = 0; k < hidden; ++k) sum += w2[k] * vh_[static_cast<std::size_t>(s) * hidden + k];
    v_[s] = std::tanh(sum);
    values[s] = v_[s];
  }
  if (!aux_ran_) return;
  own_.resize(static_cast<std::size_t>(rows));
  set_product<T>({own_.data(), rows, 1}, trunk,
                 ConstMatrix<T>{tensors_[ownership_w_].value.data(), 1, c}.t());
  const T own_bias = tensors_[ownership_b_].value[0];
  for (int r = 0; r < rows; ++r) {
    own_[r] = std::tanh(own_[r] + own_bias);
    aux.ownership[r] = own_[r];
  }
  const T* ws = tensors_[score_w_].value.data();
  for (int s = 0; s < n; ++s) {
    T sum = tensors_[score_b_].value[0];
    for (int k = 0; k < hidden; ++k) sum += ws[k] * vh_[static_cast<std::size_t>(s) * hidden + k];
    aux.score[s] = sum;
  }
}

template <class T>
void PolicyValueNet<T>::backward(std::span<const T> dlogits, std::span<const T> dvalues,
                                 AuxSpans<const T> daux) {
  const int n = n_, area = config_.area(), c = config_.channels, rows = n * area;
  const int pc = config_.policy_channels, vc = config_.value_channels, na = config_.num_actions;
  const int hidden = config_.value_hidden;
  ARBOR_CHECK_EQ(dlogits.size(), static_cast<std::size_t>(n) * na);
  ARBOR_CHECK_EQ(dvalues.size(), static_cast<std::size_t>(n));
  const bool aux = !daux.empty();
  if (aux) {
    ARBOR_CHECK(aux_ran_);
    ARBOR_CHECK_EQ(daux.ownership.size(), static_cast<std::size_t>(rows));
    ARBOR_CHECK_EQ(daux.score.size(), static_cast<std::size_t>(n));
  }
  const Buffer<T>& trunk_out = blocks_.empty() ? a0_ : blocks_.back().out;
  const ConstMatrix<T> trunk{trunk_out.data(), rows, c};
  Buffer<T>& dtrunk = dtrunk_;
  dtrunk.resize(static_cast<std::size_t>(rows) * c);
  const Matrix<T> dtrunk_m{dtrunk.data(), rows, c};

  // Value head.
  {
    Buffer<T>& dpre = dpre_;
    dpre.resize(static_cast<std::size_t>(n));
    for (int s = 0; s < n; ++s) dpre[s] = dvalues[s] * (T(1) - v_[s] * v_[s]);
    T* dw2 = tensors_[value_fc2_w_].grad.data();
    const T* w2 = tensors_[value_fc2_w_].value.data();
    Buffer<T>& dh = dh_;
    dh.resize(static_cast<std::size_t>(n) * hidden);
    for (int s = 0; s < n; ++s) {
      tensors_[value_fc2_b_].grad[0] += dpre[s];
      for (int k = 0; k < hidden; ++k) {
        dw2[k] += dpre[s] * vh_[static_cast<std::size_t>(s) * hidden + k];
        dh[static_cast<std::size_t>(s) * hidden + k] = dpre[s] * w2[k];
      }
    }
    if (aux) {
      // The score head reads the same hidden layer.
      T* dws = tensors_[score_w_].grad.data();
      const T* ws = tensors_[score_w_].value.data();
      for (int s = 0; s < n; ++s) {
        tensors_[score_b_].grad[0] += daux.score[s];
        for (int k = 0; k < hidden; ++k) {
          const auto i = static_cast<std::size_t>(s) * hidden + k;
          dws[k] += daux.score[s] * vh_[i];
          dh[i] += daux.score[s] * ws[k];
        }
      }
    }
    relu_backward(dh, vh_);
    const ConstMatrix<T> dh_m{dh.data(), n, hidden};
    add_product<T>({tensors_[value_fc1_w_].grad.data(), hidden, vc * area}, dh_m.t(),
                   {vr_.data(), n, vc * area});
    RowVector<T>(tensors_[value_fc1_b_].grad.data(), hidden) +=
        ConstMap<T>(dh.data(), n, hidden).colwise().sum();
    Buffer<T>& dvr = dvr_;
    dvr.resize(vr_.size());
    set_product<T>({dvr.data(), n, vc * area}, dh_m,
                   {tensors_[value_fc1_w_].value.data(), hidden, vc * area});
    relu_backward(dvr, vr_);
    norm_backward(value_bn_, dvr, rows, vc);
    const ConstMatrix<T> dvc{dvr.data(), rows, vc};
    add_product<T>({tensors_[value_conv_].grad.data(), vc, c}, dvc.t(), trunk);
    set_product<T>(dtrunk_m, dvc, {tensors_[value_conv_].value.data(), vc, c});
  }
  // Policy head.
  {
    const ConstMatrix<T> dl{dlogits.data(), n, na};
    add_product<T>({tensors_[policy_fc_w_].grad.data(), na, pc * area}, dl.t(),
                   {pr_.data(), n, pc * area});
    RowVector<T>(tensors_[policy_fc_b_].grad.data(), na) +=
        ConstMap<T>(dlogits.data(), n, na).colwise().sum();
    Buffer<T>& dpr = dpr_;
    dpr.resize(pr_.size());
    set_product<T>({dpr.data(), n, pc * area}, dl,
                   {tensors_[policy_fc_w_].value.data(), na, pc * area});
    relu_backward(dpr, pr_);
    norm_backward(policy_bn_, dpr, rows, pc);
    const ConstMatrix<T> dpc{dpr.data(), rows, pc};
    add_product<T>({tensors_[policy_conv_].grad.data(), pc, c}, dpc.t(), trunk);
    add_product<T>(dtrunk_m, dpc, {tensors_[policy_conv_].value.data(), pc, c});
  }
  if (aux) {
    Buffer<T>& down = down_;
    down.resize(static_cast<std::size_t>(rows));
    for (int r = 0; r < rows; ++r) {
      down[r] = daux.ownership[r] * (T(1) - own_[r] * own_[r]);
      tensors_[ownership_b_].grad[0] += down[r];
    }
    const ConstMatrix<T> dom{down.data(), rows, 1};
    add_product<T>({tensors_[ownership_w_].grad.data(), 1, c}, dom.t(), trunk);
    add_product<T>(dtrunk_m, dom, {tensors_[ownership_w_].value.data(), 1, c});
  }
  // Residual tower, last block first. dtrunk holds the gradient by the
  // current block's output.
  Buffer<T>&d2 = d2_, &d1 = d1_;
  d2.resize(dtrunk.size());
  d1.resize(dtrunk.size());
  for (auto it = blocks_.rbegin(); it != blocks_.rend(); ++it) {
    Block& b = *it;
    relu_backward(dtrunk, b.out);  // now the gradient by bn2 + skip
    d2 = dtrunk;
    norm_backward(b.bn2, d2, rows, c);
    b.conv2.forward.backward_weights(b.conv2_in().data(), d2.data(), n,
                                     tensors_[b.conv2.weight].grad.data());
    b.conv2.transposed.forward(d2.data(), n, d1.data());
    if (b.gpool >= 0) pool_backward(b, d1, n);
    relu_backward(d1, b.r1);
    norm_backward(b.bn1, d1, rows, c);
    b.conv1.forward.backward_weights(b.in->data(), d1.data(), n,
                                     tensors_[b.conv1.weight].grad.data());
    b.conv1.transposed.forward(d1.data(), n, d2.data());
    for (std::size_t i = 0; i < dtrunk.size(); ++i) dtrunk[i] += d2[i];
  }
  relu_backward(dtrunk, a0_);
  norm_backward(stem_bn_, dtrunk, rows, c);
  stem_.forward.backward_weights(x0_.data(), dtrunk.data(), n, tensors_[stem_.weight].grad.data());
}

template <class T>
std::unique_ptr<PolicyValueNet<T>> with_aux_heads(const PolicyValueNet<T>& net, Rng& rng) {
  NetConfig config = net.config();
  config.aux_heads = 1;
  auto out = std::make_unique<PolicyValueNet<T>>(config);
  out->init(rng);
  for (const Tensor<T>& t : net.tensors()) out->tensor(t.name).value = t.value;
  out->weights_changed();
  return out;
}

template <class T>
std::unique_ptr<PolicyValueNet<T>> with_global_pooling(const PolicyValueNet<T>& net, int every) {
  NetConfig config = net.config();
  config.global_pool_every = every;
  auto out = std::make_unique<PolicyValueNet<T>>(config);  // its pooling maps are zero
  for (const Tensor<T>& t : net.tensors()) out->tensor(t.name).value = t.value;
  out->weights_changed();
  return out;
}

template <class T>
std::unique_ptr<PolicyValueNet<T>> with_input_planes(const PolicyValueNet<T>& net, int planes) {
  NetConfig config = net.config();
  const int old_planes = config.input_planes;
  ARBOR_CHECK_GT(planes, old_planes);
  config.input_planes = planes;
  auto out = std::make_unique<PolicyValueNet<T>>(config);
  for (const Tensor<T>& t : net.tensors()) {
    Tensor<T>& to = out->tensor(t.name);
    // The stem's [out][in][3][3] keeps its kernels on the old planes.
    ARBOR_CHECK(embed_rows(t.value, t.shape, to.value, to.shape));
  }
  out->weights_changed();
  return out;
}

template class PolicyValueNet<float>;
template class PolicyValueNet<double>;
template std::unique_ptr<PolicyValueNet<float>> with_input_planes(const PolicyValueNet<float>&,
                                                                  int);
template std::unique_ptr<PolicyValueNet<double>> with_input_planes(const PolicyValueNet<double>&,
                                                                   int);
template std::unique_ptr<PolicyValueNet<float>> with_global_pooling(const PolicyValueNet<float>&,
                                                                    int);
template std::unique_ptr<PolicyValueNet<double>> with_global_pooling(const PolicyValueNet<double>&,
                                                                     int);
template std::unique_ptr<PolicyValueNet<float>> with_aux_heads(const PolicyValueNet<float>&, Rng&);
template std::unique_ptr<PolicyValueNet<double>> with_aux_heads(const PolicyValueNet<double>&,
                                                                Rng&);

}  // namespace arbor::nn
