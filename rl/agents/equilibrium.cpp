#include "rl/agents/equilibrium.h"

#include <algorithm>
#include <array>
#include <functional>
#include <stdexcept>

namespace arbor::rl {
namespace {

void check_iterations(int iterations, int record_every) {
  if (iterations < 1 || record_every < 1)
    throw std::invalid_argument("equilibrium: iterations and record_every must be at least 1");
}

std::vector<double> normalized(const std::vector<double>& w) {
  double total = 0;
  for (double v : w) total += v;
  std::vector<double> p(w.size(), 1.0 / static_cast<double>(w.size()));
  if (total > 0)
    for (std::size_t i = 0; i < w.size(); ++i) p[i] = w[i] / total;
  return p;
}

// Regret matching: play in proportion to the positive regrets (uniformly
// when none is positive).
std::vector<double> regret_matched(const std::vector<double>& regret) {
  std::vector<double> positive(regret.size());
  for (std::size_t i = 0; i < regret.size(); ++i) positive[i] = std::max(regret[i], 0.0);
  return normalized(positive);
}

// Payoffs of each row against the column mix y, and of each column
// against the row mix x.
std::vector<double> row_values(const MatrixGame& g, const std::vector<double>& y) {
  std::vector<double> v(static_cast<std::size_t>(g.rows), 0.0);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) v[r] += y[c] * g.row(r, c);
  return v;
}
std::vector<double> col_values(const MatrixGame& g, const std::vector<double>& x) {
  std::vector<double> v(static_cast<std::size_t>(g.cols), 0.0);
  for (int c = 0; c < g.cols; ++c)
    for (int r = 0; r < g.rows; ++r) v[c] += x[r] * g.col(r, c);
  return v;
}

// Whether the curve records iteration t.
bool due(int t, int iterations, int record_every) {
  return t % record_every == 0 || t == iterations;
}

int argmax(const std::vector<double>& v) {
  return static_cast<int>(std::max_element(v.begin(), v.end()) - v.begin());
}

}  // namespace

MatrixSolution fictitious_play(const MatrixGame& g, int iterations, int record_every) {
  check_iterations(iterations, record_every);
  std::vector<double> row_counts(static_cast<std::size_t>(g.rows), 0.0),
      col_counts(static_cast<std::size_t>(g.cols), 0.0);
  row_counts[0] = col_counts[0] = 1;  // the first round: each plays its first action
  MatrixSolution out;
  for (int t = 1; t <= iterations; ++t) {
    if (t > 1) {
      // Simultaneous: both answer the mixes as they stood before this round.
      const int r = argmax(row_values(g, normalized(col_counts)));
      const int c = argmax(col_values(g, normalized(row_counts)));
      row_counts[static_cast<std::size_t>(r)] += 1;
      col_counts[static_cast<std::size_t>(c)] += 1;
    }
    if (due(t, iterations, record_every))
      out.curve.add(t, nash_conv(g, normalized(row_counts), normalized(col_counts)));
  }
  out.row = normalized(row_counts);
  out.col = normalized(col_counts);
  return out;
}

MatrixSolution regret_matching(const MatrixGame& g, int iterations, int record_every) {
  check_iterations(iterations, record_every);
  std::vector<double> row_regret(static_cast<std::size_t>(g.rows), 0.0),
      col_regret(static_cast<std::size_t>(g.cols), 0.0);
  std::vector<double> row_sum(row_regret.size(), 0.0), col_sum(col_regret.size(), 0.0);
  MatrixSolution out;
  // Round one is pure, each player's first action, as in fictitious play:
  // from no regrets at all both would play uniformly, which in a symmetric
  // zero-sum game is already the equilibrium and proves nothing.
  const auto first_action = [](std::size_t n) {
    std::vector<double> p(n, 0.0);
    p[0] = 1;
    return p;
  };
  for (int t = 1; t <= iterations; ++t) {
    const std::vector<double> x =
        t == 1 ? first_action(row_regret.size()) : regret_matched(row_regret);
    const std::vector<double> y =
        t == 1 ? first_action(col_regret.size()) : regret_matched(col_regret);
    const std::vector<double> rv = row_values(g, y), cv = col_values(g, x);
    double row_value = 0, col_value = 0;
    for (std::size_t i = 0; i < x.size(); ++i) row_value += x[i] * rv[i];
    for (std::size_t j = 0; j < y.size(); ++j) col_value += y[j] * cv[j];
    for (std::size_t i = 0; i < x.size(); ++i) {
      row_regret[i] += rv[i] - row_value;
      row_sum[i] += x[i];
    }
    for (std::size_t j = 0; j < y.size(); ++j) {
      col_regret[j] += cv[j] - col_value;
      col_sum[j] += y[j];
    }
    if (due(t, iterations, record_every))
      out.curve.add(t, nash_conv(g, normalized(row_sum), normalized(col_sum)));
  }
  out.row = normalized(row_sum);
  out.col = normalized(col_sum);
  return out;
}

TreeSolution cfr(const GameTree& tree, int iterations, int record_every, bool alternating) {
  check_iterations(iterations, record_every);
  const auto& nodes = tree.nodes();
  const auto& sets = tree.infosets();
  Strategy regret, strategy_sum, current = tree.uniform();
  for (const InfoSet& s : sets) {
    regret.emplace_back(static_cast<std::size_t>(s.num_actions), 0.0);
    strategy_sum.emplace_back(static_cast<std::size_t>(s.num_actions), 0.0);
  }
  // Player 0's value below `index`; reach[i] is player i's own probability
  // of getting there, reach[2] chance's. Only `learner`'s sets are updated
  // (-1: both).
  int learner = -1;
  const std::function<double(int, std::array<double, 3>)> walk = [&](int index,
                                                                     std::array<double, 3> reach) {
    const GameNode& n = nodes[static_cast<std::size_t>(index)];
    if (n.kind == GameNode::Kind::kTerminal) return n.utility;
    if (n.kind == GameNode::Kind::kChance) {
      double v = 0;
      for (std::size_t k = 0; k < n.children.size(); ++k) {
        auto r = reach;
        r[2] *= n.chance[k];
        v += n.chance[k] * walk(n.children[k], r);
      }
      return v;
    }
    const std::size_t set = static_cast<std::size_t>(n.infoset);
    const int i = n.player;
    const std::vector<double>& sigma = current[set];
    std::vector<double> values(n.children.size());
    double v = 0;
    for (std::size_t a = 0; a < n.children.size(); ++a) {
      auto r = reach;
      r[static_cast<std::size_t>(i)] *= sigma[a];
      values[a] = walk(n.children[a], r);
      v += sigma[a] * values[a];
    }
    if (learner >= 0 && i != learner) return v;
    const double sign = i == 0 ? 1.0 : -1.0;
    const double counterfactual = reach[static_cast<std::size_t>(1 - i)] * reach[2];
    for (std::size_t a = 0; a < n.children.size(); ++a) {
      regret[set][a] += counterfactual * sign * (values[a] - v);
      strategy_sum[set][a] += reach[static_cast<std::size_t>(i)] * sigma[a];
    }
    return v;
  };
  const auto average = [&] {
    Strategy s;
    for (const auto& w : strategy_sum) s.push_back(normalized(w));
    return s;
  };
  TreeSolution out;
  // The strategies of a walk, fixed before it starts (a set met at several
  // nodes must not change between them).
  const auto match_regrets = [&] {
    for (std::size_t s = 0; s < sets.size(); ++s) current[s] = regret_matched(regret[s]);
  };
  for (int t = 1; t <= iterations; ++t) {
    if (alternating) {
      for (learner = 0; learner < 2; ++learner) {
        match_regrets();
        walk(tree.root(), {1.0, 1.0, 1.0});
      }
    } else {
      learner = -1;
      match_regrets();
      walk(tree.root(), {1.0, 1.0, 1.0});
    }
    if (due(t, iterations, record_every)) out.curve.add(t, tree.nash_conv(average()));
  }
  out.average = average();
  return out;
}

std::vector<double> realization_weights(const GameTree& tree, const Strategy& s, int player) {
  std::vector<double> weights(tree.infosets().size(), 0.0);
  const auto& nodes = tree.nodes();
  const std::function<void(int, double)> walk = [&](int index, double own) {
    const GameNode& n = nodes[static_cast<std::size_t>(index)];
    if (n.kind == GameNode::Kind::kDecision && n.player == player)
      weights[static_cast<std::size_t>(n.infoset)] = own;  // the same at every node of the set
    for (std::size_t k = 0; k < n.children.size(); ++k) {
      const bool mine = n.kind == GameNode::Kind::kDecision && n.player == player;
      walk(n.children[k], mine ? own * s[static_cast<std::size_t>(n.infoset)][k] : own);
    }
  };
  walk(tree.root(), 1.0);
  return weights;
}

TreeSolution extensive_fictitious_play(const GameTree& tree, int iterations, int record_every) {
  check_iterations(iterations, record_every);
  const auto& sets = tree.infosets();
  Strategy sigma = tree.uniform();
  TreeSolution out;
  for (int t = 1; t <= iterations; ++t) {
    if (t > 1) {
      // Both players answer sigma as it stood; alpha = 1/t makes sigma the
      // average of the t strategies so far (the first, uniform, included).
      const double alpha = 1.0 / t;
      Strategy next = sigma;
      for (int player = 0; player < 2; ++player) {
        Strategy best;
        tree.best_response_value(sigma, player, &best);
        const std::vector<double> xs = realization_weights(tree, sigma, player);
        const std::vector<double> xb = realization_weights(tree, best, player);
        for (std::size_t s = 0; s < sets.size(); ++s) {
          if (sets[s].player != player) continue;
          const double denominator = (1 - alpha) * xs[s] + alpha * xb[s];
          if (denominator <= 0) continue;
          const double weight = alpha * xb[s] / denominator;
          for (std::size_t a = 0; a < next[s].size(); ++a)
            next[s][a] = sigma[s][a] + weight * (best[s][a] - sigma[s][a]);
        }
      }
      sigma = std::move(next);
    }
    if (due(t, iterations, record_every)) out.curve.add(t, tree.nash_conv(sigma));
  }
  out.average = sigma;
  return out;
}

}  // namespace arbor::rl
