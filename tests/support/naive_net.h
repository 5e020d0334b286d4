// Reference implementations for the nn tests: direct loops in double, no
// transforms, no GEMM, written for obviousness rather than speed.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "nn/model.h"

namespace arbor::testing {

// x: [n*h*w][cin], w: [cout][cin][3][3]; zero padding 1.
inline std::vector<double> naive_conv3x3(const std::vector<double>& x, const std::vector<double>& w,
                                         int n, int h, int wd, int cin, int cout) {
  std::vector<double> y(static_cast<std::size_t>(n) * h * wd * cout, 0.0);
  for (int s = 0; s < n; ++s)
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < wd; ++c)
        for (int o = 0; o < cout; ++o) {
          double sum = 0;
          for (int i = 0; i < cin; ++i)
            for (int ky = 0; ky < 3; ++ky)
              for (int kx = 0; kx < 3; ++kx) {
                const int rr = r + ky - 1, cc = c + kx - 1;
                if (rr < 0 || rr >= h || cc < 0 || cc >= wd) continue;
                sum += w[((o * cin + i) * 3 + ky) * 3 + kx] *
                       x[((static_cast<std::size_t>(s) * h + rr) * wd + cc) * cin + i];
              }
          y[((static_cast<std::size_t>(s) * h + r) * wd + c) * cout + o] = sum;
        }
  return y;
}

// The network's forward with running BatchNorm statistics, from its tensors
// alone: inputs [n][planes][h][w]; returns logits [n][A] then values [n].
template <class T>
std::pair<std::vector<double>, std::vector<double>> naive_forward(const nn::PolicyValueNet<T>& net,
                                                                  const std::vector<double>& inputs,
                                                                  int n) {
  const nn::NetConfig& c = net.config();
  const int h = c.height, w = c.width, area = h * w;
  auto values = [&](const std::string& name) {
    const auto& t = net.tensor(name).value;
    return std::vector<double>(t.begin(), t.end());
  };
  auto bn = [&](std::vector<double>& x, int channels, const std::string& p) {
    const auto g = values(p + ".gamma"), b = values(p + ".beta"), m = values(p + ".mean"),
               v = values(p + ".var");
    for (std::size_t i = 0; i < x.size(); ++i) {
      const auto ch = static_cast<std::size_t>(static_cast<int>(i % channels));
      x[i] = g[ch] * (x[i] - m[ch]) / std::sqrt(v[ch] + nn::kBatchNormEpsilon) + b[ch];
    }
  };
  auto relu = [](std::vector<double>& x) {
    for (double& v : x) v = v > 0 ? v : 0;
  };
  std::vector<double> x(static_cast<std::size_t>(n) * area * c.input_planes);
  for (int s = 0; s < n; ++s)
    for (int p = 0; p < c.input_planes; ++p)
      for (int q = 0; q < area; ++q)
        x[(static_cast<std::size_t>(s) * area + q) * c.input_planes + p] =
            inputs[(static_cast<std::size_t>(s) * c.input_planes + p) * area + q];
  std::vector<double> a =
      naive_conv3x3(x, values("stem.conv.weight"), n, h, w, c.input_planes, c.channels);
  bn(a, c.channels, "stem.bn");
  relu(a);
  for (int b = 0; b < c.blocks; ++b) {
    const std::string p = "block" + std::to_string(b);
    auto t = naive_conv3x3(a, values(p + ".conv1.weight"), n, h, w, c.channels, c.channels);
    bn(t, c.channels, p + ".bn1");
    relu(t);
    if (c.global_pool_block(b)) {
      // Each sample's channel means and maxima, mapped to one bias a channel.
      const auto map = values(p + ".gpool.weight");
      const int ch = c.channels;
      for (int s = 0; s < n; ++s) {
        std::vector<double> pooled(2 * static_cast<std::size_t>(ch), 0.0);
        for (int k = 0; k < ch; ++k) {
          double sum = 0, max = -1e300;
          for (int q = 0; q < area; ++q) {
            const double v = t[(static_cast<std::size_t>(s) * area + q) * ch + k];
            sum += v;
            max = std::max(max, v);
          }
          pooled[k] = sum / area;
          pooled[ch + k] = max;
        }
        for (int k = 0; k < ch; ++k) {
          double bias = 0;
          for (int j = 0; j < 2 * ch; ++j)
            bias += map[static_cast<std::size_t>(k) * 2 * ch + j] * pooled[j];
          for (int q = 0; q < area; ++q)
            t[(static_cast<std::size_t>(s) * area + q) * ch + k] += bias;
        }
      }
    }
    t = naive_conv3x3(t, values(p + ".conv2.weight"), n, h, w, c.channels, c.channels);
    bn(t, c.channels, p + ".bn2");
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = std::max(0.0, a[i] + t[i]);
  }
  auto conv1x1 = [&](const std::vector<double>& wt, int cout) {
    std::vector<double> y(static_cast<std::size_t>(n) * area * cout, 0.0);
    for (std::size_t r = 0; r < static_cast<std::size_t>(n) * area; ++r)
      for (int o = 0; o < cout; ++o)
        for (int i = 0; i < c.channels; ++i)
          y[r * cout + o] +=
              wt[static_cast<std::size_t>(o) * c.channels + i] * a[r * c.channels + i];
    return y;
  };
  auto fc = [](const std::vector<double>& in, std::size_t offset, int fan_in,
               const std::vector<double>& wt, const std::vector<double>& bias, int out, int row) {
    double sum = bias[static_cast<std::size_t>(row)];
    for (int k = 0; k < fan_in; ++k)
      sum += wt[static_cast<std::size_t>(row) * fan_in + k] * in[offset + k];
    (void)out;
    return sum;
  };
  auto pol = conv1x1(values("policy.conv.weight"), c.policy_channels);
  bn(pol, c.policy_channels, "policy.bn");
  relu(pol);
  auto val = conv1x1(values("value.conv.weight"), c.value_channels);
  bn(val, c.value_channels, "value.bn");
  relu(val);
  const auto pw = values("policy.fc.weight"), pb = values("policy.fc.bias");
  const auto w1 = values("value.fc1.weight"), b1 = values("value.fc1.bias");
  const auto w2 = values("value.fc2.weight"), b2 = values("value.fc2.bias");
  std::vector<double> logits, vals;
  const int pf = c.policy_channels * area, vf = c.value_channels * area;
  for (int s = 0; s < n; ++s) {
    for (int k = 0; k < c.num_actions; ++k)
      logits.push_back(fc(pol, static_cast<std::size_t>(s) * pf, pf, pw, pb, c.num_actions, k));
    std::vector<double> hidden;
    for (int k = 0; k < c.value_hidden; ++k)
      hidden.push_back(
          std::max(0.0, fc(val, static_cast<std::size_t>(s) * vf, vf, w1, b1, c.value_hidden, k)));
    vals.push_back(std::tanh(fc(hidden, 0, c.value_hidden, w2, b2, 1, 0)));
  }
  return {logits, vals};
}

}  // namespace arbor::testing
