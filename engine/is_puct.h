// Information-set PUCT: the tree of SO-ISMCTS (engine/ismcts.h: one node
// per information set of the searcher, a fresh deal every iteration,
// availability counts, a node per outcome a move reveals) searched the
// AlphaZero way. The node an iteration reaches first is evaluated by a
// policy-value evaluator on that iteration's deal: its value is backed up
// in place of a rollout, its priors kept for the choices below it; inner
// nodes choose by PUCT over the actions the deal allows, a child's
// availability count standing in for the parent's visits.
//
// The evaluator is handed dealt states only. A net that encodes the
// mover's observation (stratego::State::encode) so sees, at the
// searcher's own nodes, the same planes in every deal, and at the
// opponent's nodes what that opponent would see in the deal.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "engine/evaluator.h"
#include "engine/ismcts.h"

namespace arbor {

// An untried action's value below its parent's, when none is given.
inline constexpr double kIsPuctFpuReduction = 0.2;

template <Game S, class E>
requires(E::kGivesPriors) class IsPuct {
 public:
  // `c_puct` as in the tree search; an action not yet tried is valued at
  // its parent's value less `fpu_reduction` (for the player choosing).
  explicit IsPuct(E evaluator, double c_puct = 1.5, double fpu_reduction = kIsPuctFpuReduction)
      : evaluator_(std::move(evaluator)), c_puct_(c_puct), fpu_reduction_(fpu_reduction) {}

  // Self-play's exploration: Dirichlet noise mixed into the root's priors
  // by `epsilon` (0: none), with `alpha` (0: 10 over the root's moves, as
  // the tree search takes it).
  void set_root_noise(float epsilon, float alpha = 0) {
    noise_epsilon_ = epsilon;
    noise_alpha_ = alpha;
  }

  // A node where the searcher's opponent moves is evaluated on each of its
  // first `deals` visits, each on that iteration's deal, before the tree
  // grows below it: its priors are the mean of these evaluations, its
  // value their mean and then its children's. (The opponent's planes, its
  // own pieces' ranks, change with the deal; the searcher's do not, so
  // its nodes are evaluated once.) 1: every node once.
  void set_opponent_deals(int deals) { opponent_deals_ = std::max(1, deals); }

  // The most visited root move after `iterations` deals (at least one;
  // with `seconds` above 0, as many as fit in that time).
  Action search(const Deal<S>& deal, int iterations, Rng& rng, double seconds = 0) {
    nodes_.assign(1, Node{});
    ActionList legal;
    std::vector<float> priors;
    std::vector<int> path;
    const SearchBudget budget(iterations, seconds);
    int searcher = -1;
    for (int it = 0; budget.allows(it); ++it) {
      S s = deal(rng);
      if (searcher < 0) searcher = s.to_move();
      int index = 0;
      path.assign(1, 0);
      Returns value{};
      while (true) {
        if (s.is_terminal()) {
          value = s.returns();
          break;
        }
        s.legal_actions(legal);
        Node& node = nodes_[static_cast<std::size_t>(index)];
        if (node.evaluations < (s.to_move() == searcher ? 1 : opponent_deals_)) {
          priors.resize(legal.size());
          value = evaluator_.evaluate(s, legal, priors, rng);
          add_priors(node, legal, priors);
          if (index == 0) add_root_noise(node, rng);
          break;
        }
        const Action a = select(index, legal, s.to_move());
        int child = find_child(index, a);
        if (child < 0) child = add_child(index, a, s.to_move());
        path.push_back(child);
        index = outcome_node(child, s, a, path);
        s.apply(a);
      }
      for (int i : path) {
        Node& n = nodes_[static_cast<std::size_t>(i)];
        ++n.visits;
        n.sum[0] += value[0];
        n.sum[1] += value[1];
      }
    }
    const std::vector<std::pair<Action, int>> visits = root_visits();
    Action best = kNoAction;
    int most = -1;
    for (const auto& [a, n] : visits)
      if (n > most) most = n, best = a;
    return best;
  }

  // The root's actions with their visits after the last search, in the
  // order first tried: the policy a net learns from this search.
  std::vector<std::pair<Action, int>> root_visits() const {
    return info_tree::child_visits(nodes_, 0);
  }

  // The root's mean value for the searcher (the player to move at it).
  double root_value(int searcher) const {
    const Node& root = nodes_.at(0);
    return root.visits > 0 ? root.sum[static_cast<std::size_t>(searcher)] / root.visits : 0.0;
  }

  std::size_t nodes() const { return nodes_.size(); }

 private:
  struct Node {
    Action action = kNoAction;
    int mover = -1;                 // who chose this node's action (-1: the root, an outcome)
    int visits = 0, available = 1;  // availability: the choices it was legal in
    std::array<double, 2> sum{};    // both players' returns over the visits
    int evaluations = 0;
    std::vector<int> children;
    // Each action's mean prior over the evaluations whose deal allowed it.
    struct Prior {
      Action action;
      float p;
      int deals;
    };
    std::vector<Prior> priors;
  };

  static void add_priors(Node& node, const ActionList& legal, const std::vector<float>& priors) {
    if (node.evaluations++ == 0) {
      for (std::size_t i = 0; i < legal.size(); ++i)
        node.priors.push_back({legal[i], priors[i], 1});
      return;
    }
    for (std::size_t i = 0; i < legal.size(); ++i) {
      auto it = std::find_if(node.priors.begin(), node.priors.end(),
                             [&](const typename Node::Prior& q) { return q.action == legal[i]; });
      if (it == node.priors.end()) {
        node.priors.push_back({legal[i], priors[i], 1});
      } else {
        ++it->deals;
        it->p += (priors[i] - it->p) / static_cast<float>(it->deals);
      }
    }
  }

  // The root's moves are the same in every deal (the searcher's pieces are
  // its own), so its first evaluation's priors are all it will use.
  void add_root_noise(Node& root, Rng& rng) const {
    if (noise_epsilon_ <= 0 || root.priors.empty()) return;
    const float alpha =
        noise_alpha_ > 0 ? noise_alpha_ : 10.0f / static_cast<float>(root.priors.size());
    std::gamma_distribution<float> gamma(alpha, 1.0f);
    std::vector<float> noise(root.priors.size());
    float total = 0;
    for (float& x : noise) total += (x = gamma(rng));
    if (!(total > 0)) return;
    for (std::size_t i = 0; i < noise.size(); ++i)
      root.priors[i].p =
          (1 - noise_epsilon_) * root.priors[i].p + noise_epsilon_ * noise[i] / total;
  }

  float prior_of(const Node& node, Action a, std::size_t legal) const {
    for (const auto& q : node.priors)
      if (q.action == a) return q.p;
    // Legal in this deal but in none evaluated here (an opponent's piece
    // dealt another rank): a uniform share.
    return 1.0f / static_cast<float>(legal);
  }

  // PUCT over the actions this deal allows; each existing child's
  // availability counts this choice.
  Action select(int index, const ActionList& legal, int to_move) {
    const Node& node = nodes_[static_cast<std::size_t>(index)];
    const double parent_q =
        node.visits > 0 ? node.sum[static_cast<std::size_t>(to_move)] / node.visits : 0.0;
    const double fpu = parent_q - fpu_reduction_;
    Action best = legal[0];
    double best_score = -std::numeric_limits<double>::infinity();
    for (Action a : legal) {
      const int child = find_child(index, a);
      double q = fpu, n = 0, available = std::max(1, node.visits);
      if (child >= 0) {
        Node& c = nodes_[static_cast<std::size_t>(child)];
        ++c.available;
        available = c.available;
        n = c.visits;
        if (c.visits > 0) q = c.sum[static_cast<std::size_t>(to_move)] / c.visits;
      }
      const double u = c_puct_ * prior_of(node, a, legal.size()) * std::sqrt(available) / (1.0 + n);
      if (q + u > best_score) best_score = q + u, best = a;
    }
    return best;
  }

  int outcome_node(int action_node, const S& s, Action a, std::vector<int>& path) {
    bool revealed = false;
    const int node = info_tree::after_move(nodes_, action_node, s, a, revealed);
    if (revealed) path.push_back(node);
    return node;
  }
  int find_child(int index, Action a) const { return info_tree::find_child(nodes_, index, a); }
  int add_child(int index, Action a, int mover) {
    return info_tree::add_child(nodes_, index, a, mover);
  }

  E evaluator_;
  double c_puct_, fpu_reduction_;
  float noise_epsilon_ = 0, noise_alpha_ = 0;
  int opponent_deals_ = 1;
  std::vector<Node> nodes_;
};

}  // namespace arbor
