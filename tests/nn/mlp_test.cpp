// The MLP the RL agents use: a forward worked out by hand, every gradient
// (parameters and inputs) against central differences in double, and Adam
// through the generic tensor list recovering a linear map.
#include <gtest/gtest.h>

#include <cmath>

#include "nn/mlp.h"
#include "nn/mlp_impl.h"
#include "nn/optimizer.h"

namespace arbor::nn {

template class Mlp<double>;

namespace {

TEST(Mlp, ForwardMatchesAHandComputedNet) {
  Mlp<double> net({2, {2}, 1, Activation::kTanh, Activation::kLinear});
  auto& t = net.tensors();  // fc0.weight [2][2], fc0.bias, fc1.weight [1][2], fc1.bias
  t[0].value = {1, 2, 3, 4};
  t[1].value = {0.5, 0};
  t[2].value = {2, -1};
  t[3].value = {0.1};
  const std::vector<double> x{1, -1};
  std::vector<double> y(1);
  net.forward(x, 1, y);
  // h = tanh(1 - 2 + 0.5), tanh(3 - 4 + 0); y = 2 h0 - h1 + 0.1
  EXPECT_NEAR(y[0], 2 * std::tanh(-0.5) - std::tanh(-1.0) + 0.1, 1e-15);
  std::vector<double> p(1);
  net.predict(x, p);
  EXPECT_NEAR(p[0], y[0], 1e-15);
}

struct Case {
  Activation hidden, output;
};

class MlpGradient : public ::testing::TestWithParam<Case> {};

TEST_P(MlpGradient, MatchesCentralDifferences) {
  const MlpConfig config{3, {5, 4}, 2, GetParam().hidden, GetParam().output};
  Mlp<double> net(config);
  Rng rng(11);
  net.init(rng);
  const int n = 4;
  std::vector<double> x(static_cast<std::size_t>(n) * 3), w(static_cast<std::size_t>(n) * 2);
  for (double& v : x) v = 2 * rng.uniform_double() - 1;
  for (double& v : w) v = 2 * rng.uniform_double() - 1;
  // L = sum w . y, so dL/dy = w.
  auto loss = [&](Mlp<double>& m, const std::vector<double>& in) {
    std::vector<double> y(w.size());
    m.forward(in, n, y);
    double l = 0;
    for (std::size_t i = 0; i < y.size(); ++i) l += w[i] * y[i];
    return l;
  };
  loss(net, x);
  net.zero_grad();
  std::vector<double> dx(x.size());
  net.backward(w, dx);
  const double h = 1e-6;
  for (auto& t : net.tensors())
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double keep = t.value[i];
      t.value[i] = keep + h;
      const double up = loss(net, x);
      t.value[i] = keep - h;
      const double down = loss(net, x);
      t.value[i] = keep;
      EXPECT_NEAR(t.grad[i], (up - down) / (2 * h), 1e-7) << t.name << "[" << i << "]";
    }
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::vector<double> xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    EXPECT_NEAR(dx[i], (loss(net, xp) - loss(net, xm)) / (2 * h), 1e-7) << "input " << i;
  }
}

TEST_P(MlpGradient, JacobianVectorProductMatchesCentralDifferences) {
  Mlp<double> net({3, {5, 4}, 2, GetParam().hidden, GetParam().output});
  Rng rng(12);
  net.init(rng);
  const int n = 3;
  std::vector<double> x(static_cast<std::size_t>(n) * 3), v(net.parameter_count());
  for (double& e : x) e = 2 * rng.uniform_double() - 1;
  for (double& e : v) e = 2 * rng.uniform_double() - 1;
  auto outputs_at = [&](double s) {
    Mlp<double> moved = net;
    std::size_t i = 0;
    for (auto& t : moved.tensors())
      for (double& w : t.value) w += s * v[i++];
    std::vector<double> y(static_cast<std::size_t>(n) * 2);
    moved.forward(x, n, y);
    return y;
  };
  std::vector<double> y(static_cast<std::size_t>(n) * 2), jv(y.size());
  net.forward(x, n, y);
  net.jvp(v, jv);
  const double h = 1e-6;
  const auto up = outputs_at(h), down = outputs_at(-h);
  for (std::size_t i = 0; i < jv.size(); ++i)
    EXPECT_NEAR(jv[i], (up[i] - down[i]) / (2 * h), 1e-7) << "output " << i;
}

INSTANTIATE_TEST_SUITE_P(Activations, MlpGradient,
                         ::testing::Values(Case{Activation::kTanh, Activation::kLinear},
                                           Case{Activation::kRelu, Activation::kLinear},
                                           Case{Activation::kRelu, Activation::kTanh}));

TEST(Mlp, AdamOverItsTensorsRecoversALinearMap) {
  Mlp<float> net({3, {}, 2, Activation::kTanh, Activation::kLinear});
  Rng rng(5);
  net.init(rng);
  const float a[2][3] = {{0.5f, -1.0f, 2.0f}, {1.5f, 0.25f, -0.75f}}, b[2] = {0.3f, -0.2f};
  OptimizerConfig oc;
  oc.kind = OptimizerKind::kAdam;
  oc.lr.base = 0.01;
  Optimizer opt(oc, net.tensors());
  const int n = 32;
  std::vector<float> x(n * 3), y(n * 2), dy(n * 2);
  double mse = 0;
  for (int step = 0; step < 3000; ++step) {
    for (float& v : x) v = static_cast<float>(2 * rng.uniform_double() - 1);
    net.forward(x, n, y);
    mse = 0;
    for (int k = 0; k < n; ++k)
      for (int o = 0; o < 2; ++o) {
        float target = b[o];
        for (int i = 0; i < 3; ++i) target += a[o][i] * x[k * 3 + i];
        const float e = y[k * 2 + o] - target;
        dy[k * 2 + o] = 2 * e / n;
        mse += e * e / n;
      }
    net.zero_grad();
    net.backward(dy);
    opt.step(net.tensors());
  }
  EXPECT_LT(mse, 1e-6);
  EXPECT_NEAR(net.tensors()[0].value[2], 2.0f, 1e-3);
  EXPECT_NEAR(net.tensors()[1].value[1], -0.2f, 1e-3);
}

TEST(Mlp, SoftUpdateMovesByTau) {
  Mlp<float> a({2, {3}, 1}), b({2, {3}, 1});
  Rng rng(2);
  a.init(rng);
  b.init(rng);
  const float before = a.tensors()[0].value[0], target = b.tensors()[0].value[0];
  a.soft_update(b, 0.25);
  EXPECT_NEAR(a.tensors()[0].value[0], 0.75f * before + 0.25f * target, 1e-7);
  a.copy_weights_from(b);
  EXPECT_EQ(a.tensors()[2].value, b.tensors()[2].value);
}

TEST(LrSchedule, LinearFallsToItsFloor) {
  LrSchedule s;
  s.kind = LrSchedule::Kind::kLinear;
  s.base = 1.0;
  s.min_lr = 0.0;
  s.total_steps = 100;
  EXPECT_DOUBLE_EQ(s.at(0), 1.0);
  EXPECT_DOUBLE_EQ(s.at(25), 0.75);
  EXPECT_DOUBLE_EQ(s.at(100), 0.0);
  EXPECT_DOUBLE_EQ(s.at(500), 0.0);
  EXPECT_EQ(schedule_kind("linear"), LrSchedule::Kind::kLinear);
}

}  // namespace
}  // namespace arbor::nn
