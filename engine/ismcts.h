// Search under hidden information, from the searcher's observation alone:
//   - determinized UCT (PIMC): deal K full states consistent with what the
//     searcher sees, search each with UCT, add up the root visits;
//   - single-observer information-set MCTS (SO-ISMCTS; Cowling, Powley &
//     Whitehouse 2012): one tree over the searcher's information sets, a
//     fresh deal every iteration, and UCB over the children that deal
//     allows, counting for each child how often it was available. A move
//     that reveals something (a combat) leads to one node per outcome.
// Both take the deal as a function, so they cannot look at the true state.
// Leaves are valued by a cut-off rollout: playout moves for a few plies,
// then the game's own heuristic.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "engine/mcts.h"

namespace arbor {

template <class S>
concept HasHeuristic = requires(const S& s, int player) {
  { s.material(player) } -> std::convertible_to<double>;
};

// A game's own playout move, for a dealt (fully known) state.
template <class S>
concept HasPlayoutPolicy = requires(const S& s, const ActionList& moves, Rng& rng) {
  { s.playout_action(moves, rng) } -> std::convertible_to<Action>;
};

// At most `depth` plies of playout moves (the game's own policy where it
// has one and `informed` is set, uniform random ones otherwise), then the
// heuristic (in [-1, 1]) for each player when the game has not ended.
template <Game S>
requires HasHeuristic<S>
struct CutoffRolloutEvaluator {
  static constexpr bool kGivesPriors = false;
  int depth = 20;
  bool informed = true;
  Returns evaluate(const S& state, const ActionList& /*actions*/, std::span<float> /*priors*/,
                   Rng& rng) const {
    return rollout(state, rng);
  }
  Returns rollout(S s, Rng& rng) const {
    ActionList moves;
    for (int ply = 0; ply < depth && !s.is_terminal(); ++ply) {
      s.legal_actions(moves);
      if constexpr (HasPlayoutPolicy<S>) {
        if (informed) {
          s.apply(s.playout_action(moves, rng));
          continue;
        }
      }
      s.apply(moves[rng.uniform(static_cast<std::uint32_t>(moves.size()))]);
    }
    if (s.is_terminal()) return s.returns();
    const auto m = static_cast<float>(s.material(0));
    return {m, -m};
  }
};

// What every player learns when `a` is played in this state beyond the
// action itself (Stratego: the ranks a combat reveals), as a code above 1;
// 0 when nothing.
template <class S>
concept HasPublicOutcome = requires(const S& s, Action a) {
  { s.public_outcome(a) } -> std::convertible_to<int>;
};

template <Game S>
using Deal = std::function<S(Rng&)>;

// PIMC: `determinizations` deals, each searched by UCT with an equal share
// of `playouts`; the move with the most visits over all of them.
template <Game S, class E>
Action pimc_search(const Deal<S>& deal, int determinizations, int playouts, SearchConfig config,
                   const E& evaluator, Rng& rng) {
  std::vector<double> visits;
  const int share = std::max(1, playouts / std::max(1, determinizations));
  for (int k = 0; k < determinizations; ++k) {
    const S s = deal(rng);
    config.seed = rng.next();
    Mcts<S, E> mcts(config, evaluator);
    mcts.set_root(s);
    const SearchSummary summary = mcts.search(share);
    if (visits.empty()) visits.assign(static_cast<std::size_t>(s.num_actions()), 0.0);
    for (const ChildInfo& c : summary.children)
      visits[static_cast<std::size_t>(c.action)] += c.visits + (c.proven > 0 ? share : 0);
  }
  return static_cast<Action>(std::max_element(visits.begin(), visits.end()) - visits.begin());
}

// SO-ISMCTS from the searcher's point of view.
template <Game S, class Leaf>
class SoIsmcts {
 public:
  // `exploration` is UCB1's c on values mapped to [0, 1], as in the UCT
  // search (SearchConfig::c_uct).
  SoIsmcts(Leaf leaf, double exploration = 1.41421356) : leaf_(std::move(leaf)), c_(exploration) {}

  // The most visited root move after `iterations` deals.
  Action search(const Deal<S>& deal, int iterations, Rng& rng) {
    nodes_.assign(1, Node{});
    ActionList legal;
    for (int it = 0; it < iterations; ++it) {
      S s = deal(rng);
      int index = 0;
      while (!s.is_terminal()) {
        s.legal_actions(legal);
        // Availability: every child this deal allows was a choice this time.
        Action untried[kMaxActions];
        int untried_count = 0;
        for (Action a : legal) {
          const int child = find_child(index, a);
          if (child < 0) {
            untried[untried_count++] = a;
          } else {
            ++nodes_[static_cast<std::size_t>(child)].available;
          }
        }
        if (untried_count > 0) {
          const Action a = untried[rng.uniform(static_cast<std::uint32_t>(untried_count))];
          index = outcome_node(add_child(index, a, s.to_move()), s, a);
          s.apply(a);
          break;
        }
        const int child = select(index, legal);
        const Action a = nodes_[static_cast<std::size_t>(child)].action;
        index = outcome_node(child, s, a);
        s.apply(a);
      }
      const Returns value = s.is_terminal() ? s.returns() : leaf_.rollout(s, rng);
      for (int n = index; n >= 0; n = nodes_[static_cast<std::size_t>(n)].parent) {
        Node& node = nodes_[static_cast<std::size_t>(n)];
        ++node.visits;
        if (node.mover >= 0) node.value += value[static_cast<std::size_t>(node.mover)];
      }
    }
    int best = -1;
    for (int child : nodes_[0].children)
      if (best < 0 || nodes_[static_cast<std::size_t>(child)].visits >
                          nodes_[static_cast<std::size_t>(best)].visits)
        best = child;
    return best < 0 ? kNoAction : nodes_[static_cast<std::size_t>(best)].action;
  }

  std::size_t nodes() const { return nodes_.size(); }

 private:
  struct Node {
    Action action = kNoAction;
    int parent = -1;
    int mover = -1;  // who chose this node's action
    int visits = 0, available = 1;
    double value = 0;  // sum of the mover's returns
    std::vector<int> children;
  };

  // The searcher's information set after `a` in this deal: the action's
  // node, or when the move reveals something (a combat's ranks) a node
  // under it for what was revealed, so that later choices can depend on
  // what was seen. Selection reads only action nodes' statistics.
  int outcome_node(int action_node, const S& s, Action a) {
    int outcome = 0;
    if constexpr (HasPublicOutcome<S>) outcome = s.public_outcome(a);
    if (outcome == 0) return action_node;
    // Keyed by -outcome: never a legal action, and no mover of its own.
    const int existing = find_child(action_node, static_cast<Action>(-outcome));
    return existing >= 0 ? existing : add_child(action_node, static_cast<Action>(-outcome), -1);
  }

  int find_child(int index, Action a) const {
    for (int child : nodes_[static_cast<std::size_t>(index)].children)
      if (nodes_[static_cast<std::size_t>(child)].action == a) return child;
    return -1;
  }

  int add_child(int index, Action a, int mover) {
    Node n;
    n.action = a;
    n.parent = index;
    n.mover = mover;
    nodes_.push_back(std::move(n));
    const int child = static_cast<int>(nodes_.size()) - 1;
    nodes_[static_cast<std::size_t>(index)].children.push_back(child);
    return child;
  }

  // UCB over the children legal in this deal, with the availability count
  // in place of the parent's visits.
  int select(int index, const ActionList& legal) const {
    int best = -1;
    double best_score = -std::numeric_limits<double>::infinity();
    for (int child : nodes_[static_cast<std::size_t>(index)].children) {
      const Node& c = nodes_[static_cast<std::size_t>(child)];
      if (std::find(legal.begin(), legal.end(), c.action) == legal.end()) continue;
      const double mean = 0.5 * (c.value / c.visits + 1.0);
      const double score =
          mean + c_ * std::sqrt(std::log(static_cast<double>(c.available)) / c.visits);
      if (score > best_score) best_score = score, best = child;
    }
    return best;
  }

  Leaf leaf_;
  double c_;
  std::vector<Node> nodes_;
};

}  // namespace arbor
