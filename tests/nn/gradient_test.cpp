// Finite-difference checks of the whole network's gradient, tensor by tensor
// (so every layer's backward is checked through the layers above it), in
// double precision through the same code as the float network; and the
// forward against the direct-loop reference.
#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"
#include "nn/loss.h"
#include "nn/model.h"
#include "tests/support/naive_net.h"

namespace arbor::nn {
namespace {

NetConfig tiny_config() {
  NetConfig c;
  c.input_planes = 3;
  c.height = 4;
  c.width = 5;
  c.num_actions = 21;
  c.blocks = 2;
  c.channels = 3;
  c.policy_channels = 2;
  c.value_channels = 1;
  c.value_hidden = 4;
  return c;
}

struct Targets {
  std::vector<double> inputs;
  std::vector<float> pi, z;
  std::vector<std::uint8_t> legal;
};

Targets random_targets(const NetConfig& c, int n, Rng& rng) {
  Targets t;
  for (int i = 0; i < n * c.input_size(); ++i) t.inputs.push_back(rng.uniform_double() * 2 - 1);
  t.legal.assign(static_cast<std::size_t>(n) * c.num_actions, 1);
  t.pi.assign(t.legal.size(), 0.0f);
  for (int s = 0; s < n; ++s) {
    const std::size_t row = static_cast<std::size_t>(s) * c.num_actions;
    float sum = 0;
    for (int a = 0; a < c.num_actions; ++a) {
      if (rng.uniform(4) == 0) {
        t.legal[row + a] = 0;
        continue;
      }
      t.pi[row + a] = static_cast<float>(rng.uniform_double());
      sum += t.pi[row + a];
    }
    for (int a = 0; a < c.num_actions; ++a) t.pi[row + a] /= sum;
    t.z.push_back(rng.uniform(3) == 0 ? 0.0f : (rng.uniform(2) ? 1.0f : -1.0f));
  }
  return t;
}

constexpr double kL2 = 1e-3;

double loss_of(PolicyValueNet<double>& net, const Targets& t, int n, std::vector<double>* dlogits,
               std::vector<double>* dvalues) {
  const NetConfig& c = net.config();
  std::vector<double> logits(static_cast<std::size_t>(n) * c.num_actions), values(n);
  std::vector<double> dl(logits.size()), dv(values.size());
  net.forward(t.inputs, n, logits, values, true);
  const LossTerms loss =
      policy_value_loss<double>(logits, values, t.pi, t.z, t.legal, n, c.num_actions, dl, dv);
  if (dlogits) *dlogits = dl;
  if (dvalues) *dvalues = dv;
  return loss.policy + loss.value + net.l2_penalty(kL2);
}

// Compares every trainable weight's grad (from backward()) with the central
// difference of `loss`; returns how many weights were checked, stopping at
// the first mismatch.
template <class Loss>
int check_finite_differences(PolicyValueNet<double>& net, Loss&& loss) {
  int checked = 0;
  for (auto& t : net.tensors()) {
    if (!t.trainable()) continue;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double saved = t.value[i];
      const double eps = 1e-6;
      t.value[i] = saved + eps;
      net.weights_changed();
      const double up = loss();
      t.value[i] = saved - eps;
      net.weights_changed();
      const double down = loss();
      t.value[i] = saved;
      net.weights_changed();
      const double numeric = (up - down) / (2 * eps);
      if (std::abs(t.grad[i] - numeric) > 1e-6 + 1e-5 * std::abs(numeric)) {
        ADD_FAILURE() << t.name << "[" << i << "]: analytic " << t.grad[i] << ", numeric "
                      << numeric;
        return checked;
      }
      ++checked;
    }
  }
  return checked;
}

// Drawn weights with non-trivial BatchNorm affine parameters (so their
// gradients matter), then every trainable weight's gradient of the policy,
// value and L2 loss against finite differences.
void check_whole_net(const NetConfig& c, std::uint64_t seed) {
  Rng rng(seed);
  PolicyValueNet<double> net(c);
  net.init(rng);
  for (auto& t : net.tensors())
    if (t.name.ends_with(".gamma") || t.name.ends_with(".beta"))
      for (double& v : t.value) v = 0.5 + rng.uniform_double();
  net.weights_changed();
  const int n = 3;
  const Targets targets = random_targets(c, n, rng);
  std::vector<double> dl, dv;
  loss_of(net, targets, n, &dl, &dv);
  net.zero_grad();
  net.backward(dl, dv);
  net.add_l2_gradient(kL2);
  const int checked =
      check_finite_differences(net, [&] { return loss_of(net, targets, n, nullptr, nullptr); });
  EXPECT_EQ(checked, static_cast<int>(net.parameter_count()));
}

TEST(NetGradient, EveryTensorMatchesFiniteDifferences) { check_whole_net(tiny_config(), 7); }

// The aux heads' targets and weights: ownership of -1, 0 or +1 a point,
// a margin, and a mask that leaves one sample without targets.
struct AuxTargets {
  std::vector<float> ownership, score, mask;
  double ownership_weight = 1.5, score_weight = 0.5;
};

AuxTargets random_aux_targets(const NetConfig& c, int n, Rng& rng) {
  AuxTargets t;
  for (int i = 0; i < n * c.area(); ++i)
    t.ownership.push_back(static_cast<float>(static_cast<int>(rng.uniform(3)) - 1));
  for (int s = 0; s < n; ++s) {
    t.score.push_back(static_cast<float>(rng.uniform_double() * 2 - 1));
    t.mask.push_back(s == 1 ? 0.0f : 1.0f);
  }
  return t;
}

// The whole loss of a net with aux heads, and its gradients by every output.
double aux_loss_of(PolicyValueNet<double>& net, const Targets& t, const AuxTargets& a, int n,
                   std::vector<double>* grads) {
  const NetConfig& c = net.config();
  std::vector<double> logits(static_cast<std::size_t>(n) * c.num_actions), values(n);
  std::vector<double> own(static_cast<std::size_t>(n) * c.area()), score(n);
  std::vector<double> dl(logits.size()), dv(values.size()), dow(own.size()), ds(score.size());
  net.forward(t.inputs, n, logits, values, true, {own, score});
  LossTerms loss =
      policy_value_loss<double>(logits, values, t.pi, t.z, t.legal, n, c.num_actions, dl, dv);
  aux_loss<double>(own, score, a.ownership, a.score, a.mask, n, c.area(), dow, ds, loss);
  if (grads) {
    for (double& d : dow) d *= a.ownership_weight;
    for (double& d : ds) d *= a.score_weight;
    grads[0] = dl;
    grads[1] = dv;
    grads[2] = dow;
    grads[3] = ds;
  }
  return loss.policy + loss.value + a.ownership_weight * loss.ownership +
         a.score_weight * loss.score + net.l2_penalty(kL2);
}

TEST(NetGradient, AuxHeadsMatchFiniteDifferences) {
  NetConfig c = tiny_config();
  c.aux_heads = 1;
  Rng rng(11);
  PolicyValueNet<double> net(c);
  net.init(rng);
  for (auto& t : net.tensors())
    if (t.name.ends_with(".gamma") || t.name.ends_with(".beta"))
      for (double& v : t.value) v = 0.5 + rng.uniform_double();
  net.weights_changed();
  const int n = 3;
  const Targets targets = random_targets(c, n, rng);
  const AuxTargets aux = random_aux_targets(c, n, rng);
  std::vector<double> g[4];
  aux_loss_of(net, targets, aux, n, g);
  net.zero_grad();
  net.backward(g[0], g[1], {g[2], g[3]});
  net.add_l2_gradient(kL2);
  int aux_tensors = 0;
  for (const auto& t : net.tensors())
    aux_tensors +=
        t.trainable() && (t.name.starts_with("ownership.") || t.name.starts_with("score."));
  EXPECT_EQ(aux_tensors, 4);
  const int checked =
      check_finite_differences(net, [&] { return aux_loss_of(net, targets, aux, n, nullptr); });
  EXPECT_EQ(checked, static_cast<int>(net.parameter_count()));
}

TEST(NetGradient, AuxLossIsTheMaskedMeanSquaredError) {
  // Two samples of two points; the second has no targets (a resigned game).
  const std::vector<double> own{0.5, -0.5, 0.9, 0.9}, score{0.25, -1.0};
  const std::vector<float> t_own{1.0f, 0.0f, -1.0f, -1.0f}, t_score{-0.25f, 1.0f}, mask{1, 0};
  std::vector<double> dow(4), ds(2);
  LossTerms loss;
  aux_loss<double>(own, score, t_own, t_score, mask, 2, 2, dow, ds, loss);
  // Sample 0: points (0.5 - 1)^2 = 0.25 and (-0.5 - 0)^2 = 0.25, mean 0.25;
  // score (0.25 + 0.25)^2 = 0.25. Batch means over both samples: halves.
  EXPECT_NEAR(loss.ownership, 0.125, 1e-12);
  EXPECT_NEAR(loss.score, 0.125, 1e-12);
  // d/do of (1/2) (1/2) sum (o - t)^2 = (o - t) / 2; d/ds of (1/2) (s - t)^2 = s - t.
  EXPECT_NEAR(dow[0], -0.25, 1e-12);
  EXPECT_NEAR(dow[1], -0.25, 1e-12);
  EXPECT_EQ(dow[2], 0.0);
  EXPECT_EQ(dow[3], 0.0);
  EXPECT_NEAR(ds[0], 0.5, 1e-12);
  EXPECT_EQ(ds[1], 0.0);
}

TEST(NetGradient, AddingAuxHeadsKeepsPolicyAndValue) {
  NetConfig c = tiny_config();
  Rng rng(5);
  PolicyValueNet<double> net(c);
  net.init(rng);
  const auto grafted = with_aux_heads(net, rng);
  EXPECT_EQ(grafted->config().aux_heads, 1);
  EXPECT_EQ(grafted->tensors().size(), net.tensors().size() + 4);
  const int n = 2;
  const Targets t = random_targets(c, n, rng);
  std::vector<double> l1(static_cast<std::size_t>(n) * c.num_actions), v1(n), l2(l1.size()), v2(n),
      own(static_cast<std::size_t>(n) * c.area()), score(n);
  net.forward(t.inputs, n, l1, v1, false);
  grafted->forward(t.inputs, n, l2, v2, false, {own, score});
  EXPECT_EQ(l1, l2);
  EXPECT_EQ(v1, v2);
  for (double o : own) EXPECT_LT(std::abs(o), 1.0);
  // The new heads are drawn, not zero: they answer the position.
  EXPECT_NE(own[0], own[c.area()]);
}

TEST(NetGradient, GlobalPoolingMatchesFiniteDifferences) {
  NetConfig c = tiny_config();
  c.global_pool_every = 1;  // both blocks pool: the gradient crosses one pooling into the next
  PolicyValueNet<double> net(c);
  int maps = 0;
  for (const auto& t : net.tensors()) maps += t.name.ends_with(".gpool.weight");
  EXPECT_EQ(maps, 2);
  check_whole_net(c, 11);
}

TEST(NetGradient, AddingGlobalPoolingKeepsTheOutputsAndTrainingMovesTheMaps) {
  NetConfig c = tiny_config();
  c.blocks = 3;
  c.aux_heads = 1;
  Rng rng(6);
  PolicyValueNet<double> net(c);
  net.init(rng);
  const auto pooled = with_global_pooling(net, 2);
  EXPECT_EQ(pooled->config().global_pool_every, 2);
  // Block 1 of 0..2 pools; its map is the last tensor, zero.
  ASSERT_EQ(pooled->tensors().size(), net.tensors().size() + 1);
  EXPECT_EQ(pooled->tensors().back().name, "block1.gpool.weight");
  for (double v : pooled->tensors().back().value) EXPECT_EQ(v, 0.0);
  const int n = 2;
  const Targets t = random_targets(c, n, rng);
  std::vector<double> l1(static_cast<std::size_t>(n) * c.num_actions), v1(n), l2(l1.size()), v2(n);
  net.forward(t.inputs, n, l1, v1, false);
  pooled->forward(t.inputs, n, l2, v2, false);
  EXPECT_EQ(l1, l2);
  EXPECT_EQ(v1, v2);
  // A zero map still gets a gradient: the pooled facts reach it.
  std::vector<double> dl(l1.size()), dv(n);
  pooled->forward(t.inputs, n, l2, v2, true);
  policy_value_loss<double>(l2, v2, t.pi, t.z, t.legal, n, c.num_actions, dl, dv);
  pooled->zero_grad();
  pooled->backward(dl, dv);
  double norm = 0;
  for (double g : pooled->tensor("block1.gpool.weight").grad) norm += g * g;
  EXPECT_GT(norm, 1e-12);
}

TEST(NetGradient, AWiderInputKeepsTheOutputsWhateverTheNewPlanesHold) {
  const NetConfig c = tiny_config();
  Rng rng(12);
  PolicyValueNet<double> net(c);
  net.init(rng);
  const auto wide = with_input_planes(net, c.input_planes + 2);
  EXPECT_EQ(wide->config().input_planes, c.input_planes + 2);
  const int n = 2, area = c.area();
  const Targets t = random_targets(c, n, rng);
  // The same first planes of each sample, anything on the two new ones.
  std::vector<double> inputs;
  for (int s = 0; s < n; ++s) {
    const auto from = t.inputs.begin() + static_cast<std::ptrdiff_t>(s) * c.input_size();
    inputs.insert(inputs.end(), from, from + c.input_size());
    for (int i = 0; i < 2 * area; ++i) inputs.push_back(rng.uniform_double() * 4 - 2);
  }
  std::vector<double> l1(static_cast<std::size_t>(n) * c.num_actions), v1(n), l2(l1.size()), v2(n);
  net.forward(t.inputs, n, l1, v1, false);
  wide->forward(inputs, n, l2, v2, false);
  for (std::size_t i = 0; i < l1.size(); ++i) EXPECT_NEAR(l1[i], l2[i], 1e-12) << i;
  for (int s = 0; s < n; ++s) EXPECT_NEAR(v1[s], v2[s], 1e-12);
  // And the new planes' weights learn: their gradient is not zero.
  std::vector<double> dl(l2.size()), dv(n);
  wide->forward(inputs, n, l2, v2, true);
  policy_value_loss<double>(l2, v2, t.pi, t.z, t.legal, n, c.num_actions, dl, dv);
  wide->zero_grad();
  wide->backward(dl, dv);
  const auto& stem = wide->tensor("stem.conv.weight");
  double new_planes = 0;
  for (int o = 0; o < c.channels; ++o)
    for (int k = c.input_planes * 9; k < (c.input_planes + 2) * 9; ++k)
      new_planes += std::abs(stem.grad[static_cast<std::size_t>(o * (c.input_planes + 2) * 9 + k)]);
  EXPECT_GT(new_planes, 1e-9);
}

TEST(NetGradient, LossGradientByLogitsIsSoftmaxMinusTarget) {
  // One position, three actions, the middle one illegal: p = softmax over {0, 2}.
  const std::vector<double> logits{1.0, 5.0, 2.0}, values{0.5};
  const std::vector<float> pi{0.25f, 0.0f, 0.75f}, z{-1.0f};
  const std::vector<std::uint8_t> legal{1, 0, 1};
  std::vector<double> dl(3), dv(1);
  const LossTerms loss = policy_value_loss<double>(logits, values, pi, z, legal, 1, 3, dl, dv);
  const double p0 = std::exp(1.0) / (std::exp(1.0) + std::exp(2.0)), p2 = 1 - p0;
  EXPECT_NEAR(loss.policy, -(0.25 * std::log(p0) + 0.75 * std::log(p2)), 1e-12);
  EXPECT_NEAR(loss.value, 2.25, 1e-12);
  EXPECT_NEAR(dl[0], p0 - 0.25, 1e-12);
  EXPECT_EQ(dl[1], 0.0);
  EXPECT_NEAR(dl[2], p2 - 0.75, 1e-12);
  EXPECT_NEAR(dv[0], 3.0, 1e-12);
}

void randomise_running_statistics(PolicyValueNet<float>& net, Rng& rng) {
  for (auto& t : net.tensors()) {
    if (t.name.ends_with(".mean"))
      for (float& v : t.value) v = static_cast<float>(rng.uniform_double() - 0.5);
    if (t.name.ends_with(".var"))
      for (float& v : t.value) v = static_cast<float>(0.5 + rng.uniform_double());
    if (t.name.ends_with(".gamma") || t.name.ends_with(".beta"))
      for (float& v : t.value) v = static_cast<float>(0.5 + rng.uniform_double());
  }
  net.weights_changed();
}

TEST(NetForward, MatchesDirectLoopsOnRandomWeights) {
  for (const int size : {9, 7, 5}) {
    NetConfig c;
    c.global_pool_every = size == 5 ? 2 : 0;  // the pooling block, checked by its direct loops
    c.input_planes = 5;
    c.height = size;
    c.width = size;
    c.num_actions = size * size + 1;
    c.blocks = 3;
    c.channels = 16;
    Rng rng(static_cast<std::uint64_t>(size));
    PolicyValueNet<float> net(c);
    net.init(rng);
    randomise_running_statistics(net, rng);
    const int n = 3;
    std::vector<double> inputs(static_cast<std::size_t>(n) * c.input_size());
    for (double& v : inputs) v = rng.uniform(2);
    const std::vector<float> fin(inputs.begin(), inputs.end());
    std::vector<float> logits(static_cast<std::size_t>(n) * c.num_actions), values(n);
    net.forward(fin, n, logits, values, false);
    const auto [ref_logits, ref_values] = testing::naive_forward(net, inputs, n);
    for (std::size_t i = 0; i < logits.size(); ++i)
      ASSERT_NEAR(logits[i], ref_logits[i], 1e-4) << i;
    for (int s = 0; s < n; ++s) ASSERT_NEAR(values[s], ref_values[s], 1e-4);
  }
}

}  // namespace
}  // namespace arbor::nn
