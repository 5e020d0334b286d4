#include "nn/loss.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/check.h"

namespace arbor::nn {

template <class T>
LossTerms policy_value_loss(std::span<const T> logits, std::span<const T> values,
                            std::span<const float> target_policy,
                            std::span<const float> target_value,
                            std::span<const std::uint8_t> legal, int n, int num_actions,
                            std::span<T> dlogits, std::span<T> dvalues) {
  const auto size = static_cast<std::size_t>(n) * num_actions;
  ARBOR_CHECK_EQ(logits.size(), size);
  ARBOR_CHECK_EQ(target_policy.size(), size);
  ARBOR_CHECK_EQ(dlogits.size(), size);
  ARBOR_CHECK(legal.empty() || legal.size() == size);
  ARBOR_CHECK_EQ(values.size(), static_cast<std::size_t>(n));
  ARBOR_CHECK_EQ(target_value.size(), static_cast<std::size_t>(n));
  LossTerms loss;
  std::vector<double> p(static_cast<std::size_t>(num_actions));
  for (int s = 0; s < n; ++s) {
    const std::size_t row = static_cast<std::size_t>(s) * num_actions;
    auto is_legal = [&](int a) { return legal.empty() || legal[row + a] != 0; };
    double top = -std::numeric_limits<double>::infinity();
    for (int a = 0; a < num_actions; ++a)
      if (is_legal(a)) top = std::max(top, static_cast<double>(logits[row + a]));
    ARBOR_CHECK(top > -std::numeric_limits<double>::infinity());
    double sum = 0, mass = 0;
    for (int a = 0; a < num_actions; ++a) {
      p[a] = is_legal(a) ? std::exp(logits[row + a] - top) : 0.0;
      sum += p[a];
      mass += target_policy[row + a];
    }
    const double log_sum = std::log(sum);
    for (int a = 0; a < num_actions; ++a) {
      const double pi = target_policy[row + a];
      if (!is_legal(a)) {
        ARBOR_CHECK_EQ(pi, 0.0);
        dlogits[row + a] = T(0);
        continue;
      }
      if (pi != 0) loss.policy -= pi * (logits[row + a] - top - log_sum);
      dlogits[row + a] = static_cast<T>((p[a] / sum * mass - pi) / n);
    }
    const double err = static_cast<double>(values[s]) - target_value[s];
    loss.value += err * err;
    dvalues[s] = static_cast<T>(2 * err / n);
  }
  loss.policy /= n;
  loss.value /= n;
  return loss;
}

template LossTerms policy_value_loss<float>(std::span<const float>, std::span<const float>,
                                            std::span<const float>, std::span<const float>,
                                            std::span<const std::uint8_t>, int, int,
                                            std::span<float>, std::span<float>);
template LossTerms policy_value_loss<double>(std::span<const double>, std::span<const double>,
                                             std::span<const float>, std::span<const float>,
                                             std::span<const std::uint8_t>, int, int,
                                             std::span<double>, std::span<double>);

template <class T>
void aux_loss(std::span<const T> ownership, std::span<const T> score,
              std::span<const float> target_ownership, std::span<const float> target_score,
              std::span<const float> mask, int n, int area, std::span<T> downership,
              std::span<T> dscore, LossTerms& loss) {
  const auto points = static_cast<std::size_t>(n) * area;
  ARBOR_CHECK_EQ(ownership.size(), points);
  ARBOR_CHECK_EQ(target_ownership.size(), points);
  ARBOR_CHECK_EQ(downership.size(), points);
  ARBOR_CHECK_EQ(score.size(), static_cast<std::size_t>(n));
  ARBOR_CHECK_EQ(target_score.size(), static_cast<std::size_t>(n));
  ARBOR_CHECK_EQ(dscore.size(), static_cast<std::size_t>(n));
  ARBOR_CHECK_EQ(mask.size(), static_cast<std::size_t>(n));
  loss.ownership = 0;
  loss.score = 0;
  for (int s = 0; s < n; ++s) {
    const double m = mask[s];
    double sum = 0;
    for (int q = 0; q < area; ++q) {
      const std::size_t i = static_cast<std::size_t>(s) * area + q;
      const double err = static_cast<double>(ownership[i]) - target_ownership[i];
      sum += err * err;
      downership[i] = static_cast<T>(m * 2 * err / (static_cast<double>(n) * area));
    }
    loss.ownership += m * sum / area;
    const double err = static_cast<double>(score[s]) - target_score[s];
    loss.score += m * err * err;
    dscore[s] = static_cast<T>(m * 2 * err / n);
  }
  loss.ownership /= n;
  loss.score /= n;
}

template void aux_loss<float>(std::span<const float>, std::span<const float>,
                              std::span<const float>, std::span<const float>,
                              std::span<const float>, int, int, std::span<float>, std::span<float>,
                              LossTerms&);
template void aux_loss<double>(std::span<const double>, std::span<const double>,
                               std::span<const float>, std::span<const float>,
                               std::span<const float>, int, int, std::span<double>,
                               std::span<double>, LossTerms&);

void masked_softmax(std::span<const float> logits, std::span<const int> actions,
                    std::span<float> priors) {
  ARBOR_CHECK_EQ(priors.size(), actions.size());
  if (actions.empty()) return;
  float top = -std::numeric_limits<float>::infinity();
  for (int a : actions) top = std::max(top, logits[static_cast<std::size_t>(a)]);
  float sum = 0;
  for (std::size_t i = 0; i < actions.size(); ++i) {
    priors[i] = std::exp(logits[static_cast<std::size_t>(actions[i])] - top);
    sum += priors[i];
  }
  for (float& p : priors) p /= sum;
}

}  // namespace arbor::nn
