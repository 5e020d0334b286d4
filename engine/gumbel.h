// The arithmetic of the Gumbel AlphaZero root (Danihelka, Guez, Schrittwieser
// & Silver, "Policy improvement by planning with Gumbel", ICLR 2022): the
// sequential-halving schedule, sigma, the completed Q values and the improved
// policy. Plain functions on per-action arrays, so the search (engine/mcts.h)
// and the tests share one definition.
//
// Values are for the player to move at the root, in [-1, 1].
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "core/rng.h"

namespace arbor::gumbel {

// log(prior), finite for a prior of 0 so that sums stay ordered.
inline float logit_of(float prior) { return std::log(std::max(prior, 1e-30f)); }

// One draw of the standard Gumbel distribution, -log(-log U).
inline float sample(Rng& rng) {
  const double u = std::max(rng.uniform_double(), 1e-300);
  return static_cast<float>(-std::log(-std::log(u)));
}

// Sequential halving of `budget` playouts over `considered` actions, as the
// visit count each playout goes to: playout k goes to the best-scoring
// action, among those still in the running, that has exactly schedule[k]
// visits of this search. Each of the ceil(log2 m) phases gives each of the
// actions left floor(budget / (phases * left)) visits (at least one); then
// the better half goes on (never fewer than two). The last phase takes what
// is left of the budget.
inline std::vector<int> halving_schedule(int budget, int considered) {
  std::vector<int> schedule;
  if (budget <= 0 || considered <= 0) return schedule;
  schedule.reserve(static_cast<std::size_t>(budget));
  if (considered == 1) {
    for (int k = 0; k < budget; ++k) schedule.push_back(k);
    return schedule;
  }
  const int phases = static_cast<int>(std::ceil(std::log2(static_cast<double>(considered))));
  int left = considered;
  int visits = 0;  // of each action still in the running, so far
  while (static_cast<int>(schedule.size()) < budget) {
    const int each = std::max(1, budget / (phases * left));
    for (int round = 0; round < each; ++round, ++visits)
      for (int a = 0; a < left; ++a) schedule.push_back(visits);
    left = std::max(2, left / 2);
  }
  schedule.resize(static_cast<std::size_t>(budget));
  return schedule;
}

// sigma of the paper: (c_visit + max_b N(b)) * c_scale * q, for a q already
// rescaled to [0, 1] (see rescale()).
inline float sigma(float q01, int max_visits, float c_visit, float c_scale) {
  return (c_visit + static_cast<float>(max_visits)) * c_scale * q01;
}

// Values rescaled by their minimum and maximum to [0, 1] (all 0 when they
// are equal), as the paper's reference implementation does before sigma:
// the spread of Q at one root, often a few hundredths in Go, then weighs
// as much against the prior as a win against a loss would.
inline void rescale(std::span<float> values) {
  if (values.empty()) return;
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  const float low = *lo, range = *hi - *lo;
  for (float& v : values) v = range > 1e-8f ? (v - low) / range : 0.0f;
}

// The value estimate that stands in for the Q of an unvisited action
// (the paper's v_mix, appendix D): the net's value of the root mixed with
// the prior-weighted mean Q of the visited actions, by visit count.
inline float mixed_value(float net_value, std::span<const float> prior, std::span<const int> visits,
                         std::span<const float> q) {
  double total_visits = 0, visited_prior = 0, weighted_q = 0;
  for (std::size_t a = 0; a < visits.size(); ++a) {
    if (visits[a] <= 0) continue;
    total_visits += visits[a];
    visited_prior += prior[a];
    weighted_q += static_cast<double>(prior[a]) * q[a];
  }
  if (total_visits == 0) return net_value;
  // All visited priors 0 (a prior rounded away): the plain mean of their Q.
  double mean_q = 0;
  if (visited_prior > 0) {
    mean_q = weighted_q / visited_prior;
  } else {
    for (std::size_t a = 0; a < visits.size(); ++a)
      if (visits[a] > 0) mean_q += q[a] * visits[a] / total_visits;
  }
  return static_cast<float>((net_value + total_visits * mean_q) / (1.0 + total_visits));
}

// Q where an action was visited, the mixed value where it was not.
inline void completed_q(float net_value, std::span<const float> prior, std::span<const int> visits,
                        std::span<const float> q, std::span<float> out) {
  const float v_mix = mixed_value(net_value, prior, visits, q);
  for (std::size_t a = 0; a < visits.size(); ++a) out[a] = visits[a] > 0 ? q[a] : v_mix;
}

// sigma(rescaled completed Q) of each action.
inline void transformed_q(float net_value, std::span<const float> prior,
                          std::span<const int> visits, std::span<const float> q, float c_visit,
                          float c_scale, std::span<float> out) {
  completed_q(net_value, prior, visits, q, out);
  rescale(out);
  const int max_visits = visits.empty() ? 0 : *std::max_element(visits.begin(), visits.end());
  for (float& x : out) x = sigma(x, max_visits, c_visit, c_scale);
}

// The improved policy softmax(logit + sigma(completed Q)) over the actions
// given (it sums to 1).
inline void improved_policy(float net_value, std::span<const float> prior,
                            std::span<const int> visits, std::span<const float> q, float c_visit,
                            float c_scale, std::span<float> out) {
  transformed_q(net_value, prior, visits, q, c_visit, c_scale, out);
  float top = -std::numeric_limits<float>::infinity();
  for (std::size_t a = 0; a < out.size(); ++a) {
    out[a] += logit_of(prior[a]);
    top = std::max(top, out[a]);
  }
  double total = 0;
  for (float& x : out) total += (x = std::exp(x - top));
  for (float& x : out) x = static_cast<float>(x / total);
}

}  // namespace arbor::gumbel
