#include "nn/inference.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "nn/gemm.h"

namespace arbor::nn {
namespace {

// Per output channel: the scale gamma / sqrt(var + eps) and shift
// beta - mean * scale that fold an inference-mode BatchNorm into the layer
// before it.
void fold(const PolicyValueNet<float>& net, const std::string& bn, Buffer<float>& scale,
          Buffer<float>& shift) {
  const auto& g = net.tensor(bn + ".gamma").value;
  const auto& b = net.tensor(bn + ".beta").value;
  const auto& m = net.tensor(bn + ".mean").value;
  const auto& v = net.tensor(bn + ".var").value;
  scale.resize(g.size());
  shift.resize(g.size());
  for (std::size_t c = 0; c < g.size(); ++c) {
    const double s = g[c] / std::sqrt(static_cast<double>(v[c]) + kBatchNormEpsilon);
    scale[c] = static_cast<float>(s);
    shift[c] = static_cast<float>(b[c] - m[c] * s);
  }
}

Buffer<float> scaled_rows(const Buffer<float>& w, const Buffer<float>& scale) {
  Buffer<float> out(w);
  const std::size_t per_row = w.size() / scale.size();
  for (std::size_t r = 0; r < scale.size(); ++r)
    for (std::size_t k = 0; k < per_row; ++k) out[r * per_row + k] *= scale[r];
  return out;
}

}  // namespace

InferenceNet::InferenceNet(const PolicyValueNet<float>& net, int max_batch)
    : config_(net.config()), max_batch_(max_batch) {
  ARBOR_CHECK_GE(max_batch, 1);
  const int h = config_.height, w = config_.width, c = config_.channels;
  Buffer<float> scale, shift;
  auto make_conv = [&](const std::string& weight, const std::string& bn, int cin) {
    fold(net, bn, scale, shift);
    Conv conv{Conv3x3<float>(cin, c, h, w), shift};
    conv.conv.set_weights(scaled_rows(net.tensor(weight).value, scale));
    return conv;
  };
  stem_ = make_conv("stem.conv.weight", "stem.bn", config_.input_planes);
  for (int b = 0; b < config_.blocks; ++b) {
    const std::string p = "block" + std::to_string(b);
    convs_.push_back(make_conv(p + ".conv1.weight", p + ".bn1", c));
    convs_.push_back(make_conv(p + ".conv2.weight", p + ".bn2", c));
    gpool_.push_back(config_.global_pool_block(b) ? net.tensor(p + ".gpool.weight").value
                                                  : Buffer<float>());
  }
  fold(net, "policy.bn", scale, shift);
  policy_conv_ = {scaled_rows(net.tensor("policy.conv.weight").value, scale), shift};
  fold(net, "value.bn", scale, shift);
  value_conv_ = {scaled_rows(net.tensor("value.conv.weight").value, scale), shift};
  policy_fc_w_ = net.tensor("policy.fc.weight").value;
  policy_fc_b_ = net.tensor("policy.fc.bias").value;
  value_fc1_w_ = net.tensor("value.fc1.weight").value;
  value_fc1_b_ = net.tensor("value.fc1.bias").value;
  value_fc2_w_ = net.tensor("value.fc2.weight").value;
  value_fc2_b_ = net.tensor("value.fc2.bias").value[0];

  const auto rows = static_cast<std::size_t>(max_batch) * config_.area();
  x0_.resize(rows * config_.input_planes);
  a_.resize(rows * c);
  b_.resize(rows * c);
  pr_.resize(rows * config_.policy_channels);
  vr_.resize(rows * config_.value_channels);
  vh_.resize(static_cast<std::size_t>(max_batch) * config_.value_hidden);
  pooled_.resize(static_cast<std::size_t>(max_batch) * 2 * c);
  pool_bias_.resize(static_cast<std::size_t>(max_batch) * c);
  // One warm-up pass sizes the convolutions' scratch for max_batch.
  Buffer<float> in(static_cast<std::size_t>(max_batch) * config_.input_size(), 0.0f);
  Buffer<float> logits(static_cast<std::size_t>(max_batch) * config_.num_actions),
      values(max_batch);
  run(in.data(), max_batch, logits.data(), values.data());
}

void InferenceNet::evaluate(const float* inputs, int batch, float* logits, float* values) {
  for (int start = 0; start < batch; start += max_batch_) {
    const int n = std::min(max_batch_, batch - start);
    run(inputs + static_cast<std::size_t>(start) * config_.input_size(), n,
        logits + static_cast<std::size_t>(start) * config_.num_actions, values + start);
  }
}

// b_ [n * area][c] gets, at every point, the block's pooling map of its
// sample's channel means and maxima.
void InferenceNet::add_pooled(const Buffer<float>& map, int n) {
  const int area = config_.area(), c = config_.channels;
  for (int s = 0; s < n; ++s) {
    const float* x = b_.data() + static_cast<std::size_t>(s) * area * c;
    float* mean = pooled_.data() + static_cast<std::size_t>(s) * 2 * c;
    float* max = mean + c;
    for (int ch = 0; ch < c; ++ch) {
      mean[ch] = 0;
      max[ch] = x[ch];
    }
    for (int q = 0; q < area; ++q)
      for (int ch = 0; ch < c; ++ch) {
        const float v = x[static_cast<std::size_t>(q) * c + ch];
        mean[ch] += v;
        max[ch] = std::max(max[ch], v);
      }
    for (int ch = 0; ch < c; ++ch) mean[ch] /= static_cast<float>(area);
  }
  set_product<float>({pool_bias_.data(), n, c}, {pooled_.data(), n, 2 * c},
                     ConstMatrix<float>{map.data(), c, 2 * c}.t());
  for (int s = 0; s < n; ++s) {
    const float* bias = pool_bias_.data() + static_cast<std::size_t>(s) * c;
    float* x = b_.data() + static_cast<std::size_t>(s) * area * c;
    for (int q = 0; q < area; ++q)
      for (int ch = 0; ch < c; ++ch) x[static_cast<std::size_t>(q) * c + ch] += bias[ch];
  }
}

void InferenceNet::run(const float* inputs, int n, float* logits, float* values) {
  const int area = config_.area(), planes = config_.input_planes, c = config_.channels;
  const int rows = n * area;
  for (int s = 0; s < n; ++s)
    for (int p = 0; p < planes; ++p) {
      const float* src = inputs + (static_cast<std::size_t>(s) * planes + p) * area;
      float* dst = x0_.data() + static_cast<std::size_t>(s) * area * planes + p;
      for (int q = 0; q < area; ++q) dst[static_cast<std::size_t>(q) * planes] = src[q];
    }
  stem_.conv.forward(x0_.data(), n, a_.data(), {stem_.bias.data(), nullptr, true});
  for (std::size_t k = 0; k < convs_.size(); k += 2) {
    convs_[k].conv.forward(a_.data(), n, b_.data(), {convs_[k].bias.data(), nullptr, true});
    if (!gpool_[k / 2].empty()) add_pooled(gpool_[k / 2], n);
    // The residual is read and the output written at the same element only.
    convs_[k + 1].conv.forward(b_.data(), n, a_.data(),
                               {convs_[k + 1].bias.data(), a_.data(), true});
  }
  const ConstMatrix<float> trunk{a_.data(), rows, c};
  auto head = [&](const Head& hd, int out, Buffer<float>& dst) {
    set_product<float>({dst.data(), rows, out}, trunk,
                       ConstMatrix<float>{hd.weight.data(), out, c}.t());
    for (int r = 0; r < rows; ++r)
      for (int k = 0; k < out; ++k) {
        float& v = dst[static_cast<std::size_t>(r) * out + k];
        v = std::max(0.0f, v + hd.bias[static_cast<std::size_t>(k)]);
      }
  };
  const int pc = config_.policy_channels, vc = config_.value_channels;
  const int na = config_.num_actions, hidden = config_.value_hidden;
  head(policy_conv_, pc, pr_);
  set_product<float>({logits, n, na}, {pr_.data(), n, pc * area},
                     ConstMatrix<float>{policy_fc_w_.data(), na, pc * area}.t());
  for (int s = 0; s < n; ++s)
    for (int a = 0; a < na; ++a) logits[static_cast<std::size_t>(s) * na + a] += policy_fc_b_[a];
  head(value_conv_, vc, vr_);
  set_product<float>({vh_.data(), n, hidden}, {vr_.data(), n, vc * area},
                     ConstMatrix<float>{value_fc1_w_.data(), hidden, vc * area}.t());
  for (int s = 0; s < n; ++s) {
    float sum = value_fc2_b_;
    for (int k = 0; k < hidden; ++k) {
      const float hk =
          std::max(0.0f, vh_[static_cast<std::size_t>(s) * hidden + k] + value_fc1_b_[k]);
      sum += value_fc2_w_[k] * hk;
    }
    values[s] = std::tanh(sum);
  }
}

}  // namespace arbor::nn
