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

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>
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

// What the mover knows of its own move that others may not see (Stratego:
// the rank of the piece it moves), as a small code. SO-ISMCTS with a
// sighted opponent keeps the other players' statistics per code, so that
// the opponent in its tree chooses as one who sees its own pieces.
template <class S>
concept HasPrivateDetail = requires(const S& s, Action a) {
  { s.private_detail(a) } -> std::convertible_to<int>;
};

template <Game S>
using Deal = std::function<S(Rng&)>;

// A search's budget: iterations, or with `seconds` above 0 as many as fit
// in that time (at least one).
class SearchBudget {
 public:
  SearchBudget(int iterations, double seconds)
      : iterations_(std::max(1, iterations)),
        seconds_(seconds),
        start_(std::chrono::steady_clock::now()) {}
  // Whether iteration `it` (from 0) may run; the clock is read every 16.
  bool allows(int it) const {
    if (it == 0) return true;
    if (seconds_ <= 0) return it < iterations_;
    return it % 16 != 0 ||
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() <
               seconds_;
  }

 private:
  int iterations_;
  double seconds_;
  std::chrono::steady_clock::time_point start_;
};

// PIMC: `determinizations` deals, each searched by UCT with an equal share
// of `playouts` (or, with `seconds` above 0, of that time); the move with
// the most visits over all of them.
template <Game S, class E>
Action pimc_search(const Deal<S>& deal, int determinizations, int playouts, SearchConfig config,
                   const E& evaluator, Rng& rng, double seconds = 0) {
  std::vector<double> visits;
  const int share = std::max(1, playouts / std::max(1, determinizations));
  for (int k = 0; k < determinizations; ++k) {
    const S s = deal(rng);
    config.seed = rng.next();
    Mcts<S, E> mcts(config, evaluator);
    mcts.set_root(s);
    SearchLimits limits;
    limits.playouts = seconds > 0 ? 0 : share;
    limits.seconds = seconds > 0 ? seconds / std::max(1, determinizations) : 0;
    limits.stop_when_proven = false;
    const SearchSummary summary = mcts.search(limits);
    if (visits.empty()) visits.assign(static_cast<std::size_t>(s.num_actions()), 0.0);
    for (const ChildInfo& c : summary.children)
      visits[static_cast<std::size_t>(c.action)] += c.visits + (c.proven > 0 ? share : 0);
  }
  return static_cast<Action>(std::max_element(visits.begin(), visits.end()) - visits.begin());
}

// The tree both information-set searches grow (SO-ISMCTS here, IS-PUCT in
// engine/is_puct.h): nodes in one vector, each with its action, the player
// who chose it and its children's indices.
namespace info_tree {

template <class Node>
int find_child(const std::vector<Node>& nodes, int index, Action a) {
  for (int child : nodes[static_cast<std::size_t>(index)].children)
    if (nodes[static_cast<std::size_t>(child)].action == a) return child;
  return -1;
}

template <class Node>
int add_child(std::vector<Node>& nodes, int index, Action a, int mover) {
  Node n;
  n.action = a;
  n.mover = mover;
  nodes.push_back(std::move(n));
  const int child = static_cast<int>(nodes.size()) - 1;
  nodes[static_cast<std::size_t>(index)].children.push_back(child);
  return child;
}

// The searcher's information set after `a` in this deal: the action's
// node, or when the move reveals something (a combat's ranks) a node under
// it for what was revealed, so that later choices can depend on what was
// seen (then `revealed` is set). Keyed by -outcome: never a legal action,
// and no mover of its own.
template <Game S, class Node>
int after_move(std::vector<Node>& nodes, int action_node, const S& s, Action a, bool& revealed) {
  int outcome = 0;
  if constexpr (HasPublicOutcome<S>) outcome = s.public_outcome(a);
  revealed = outcome != 0;
  if (!revealed) return action_node;
  const int node = find_child(nodes, action_node, static_cast<Action>(-outcome));
  return node >= 0 ? node : add_child(nodes, action_node, static_cast<Action>(-outcome), -1);
}

// A node's actions with their visits, in the order first tried.
template <class Node>
std::vector<std::pair<Action, int>> child_visits(const std::vector<Node>& nodes, int index) {
  std::vector<std::pair<Action, int>> out;
  if (nodes.empty()) return out;
  for (int child : nodes[static_cast<std::size_t>(index)].children) {
    const Node& c = nodes[static_cast<std::size_t>(child)];
    out.push_back({c.action, c.visits});
  }
  return out;
}

}  // namespace info_tree

// SO-ISMCTS from the searcher's point of view.
template <Game S, class Leaf>
class SoIsmcts {
 public:
  // `exploration` is UCB1's c on values mapped to [0, 1], as in the UCT
  // search (SearchConfig::c_uct). The opponents in the tree choose blind to
  // their own hidden pieces, as in the 2012 paper, or with
  // `sighted_opponent` (where the game has private details) by them.
  SoIsmcts(Leaf leaf, double exploration = 1.41421356, bool sighted_opponent = false)
      : leaf_(std::move(leaf)), c_(exploration), sighted_(sighted_opponent) {}

  // The most visited root move after `iterations` deals (with `seconds`
  // above 0: as many as fit in that time).
  Action search(const Deal<S>& deal, int iterations, Rng& rng, double seconds = 0) {
    nodes_.assign(1, Node{});
    ActionList legal;
    std::vector<Step> path;
    const SearchBudget budget(iterations, seconds);
    for (int it = 0; budget.allows(it); ++it) {
      S s = deal(rng);
      const int searcher = s.to_move();
      int index = 0;
      path.clear();
      while (!s.is_terminal()) {
        s.legal_actions(legal);
        const bool keyed = HasPrivateDetail<S> && sighted_ && s.to_move() != searcher;
        // Availability: every child this deal allows was a choice this time.
        Action untried[kMaxActions];
        int untried_count = 0;
        for (Action a : legal) {
          const int child = find_child(index, a);
          if (child < 0) {
            untried[untried_count++] = a;
            continue;
          }
          ++nodes_[static_cast<std::size_t>(child)].available;
          if (keyed) ++keyed_stats(child, detail(s, a)).available;
        }
        if (untried_count > 0) {
          const Action a = untried[rng.uniform(static_cast<std::uint32_t>(untried_count))];
          const int child = add_child(index, a, s.to_move());
          Step step{child, -1};
          if (keyed) {
            nodes_[static_cast<std::size_t>(child)].keyed.push_back({detail(s, a), 0, 1, 0});
            step.keyed = 0;
          }
          path.push_back(step);
          index = outcome_node(child, s, a, path);
          s.apply(a);
          break;
        }
        const Step step = select(index, legal, s, keyed);
        path.push_back(step);
        const Action a = nodes_[static_cast<std::size_t>(step.node)].action;
        index = outcome_node(step.node, s, a, path);
        s.apply(a);
      }
      const Returns value = s.is_terminal() ? s.returns() : leaf_.rollout(s, rng);
      ++nodes_[0].visits;
      for (const Step& step : path) {
        Node& node = nodes_[static_cast<std::size_t>(step.node)];
        ++node.visits;
        if (node.mover < 0) continue;
        const double v = value[static_cast<std::size_t>(node.mover)];
        node.value += v;
        if (step.keyed >= 0) {
          Keyed& k = node.keyed[static_cast<std::size_t>(step.keyed)];
          ++k.visits;
          k.value += v;
        }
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

  // The root's actions with their visits after the last search, in the
  // order first tried: the policy a net learns from this search.
  std::vector<std::pair<Action, int>> root_visits() const {
    return info_tree::child_visits(nodes_, 0);
  }

  // The searcher's mean return over the last search's iterations (each
  // passes through one root move, the searcher's); 0 before any.
  double root_value() const {
    if (nodes_.empty()) return 0;
    double sum = 0;
    int visits = 0;
    for (int child : nodes_[0].children) {
      sum += nodes_[static_cast<std::size_t>(child)].value;
      visits += nodes_[static_cast<std::size_t>(child)].visits;
    }
    return visits > 0 ? sum / visits : 0.0;
  }

 private:
  // An action's statistics for one private detail of its mover.
  struct Keyed {
    int key = 0;
    int visits = 0, available = 0;
    double value = 0;
  };
  struct Node {
    Action action = kNoAction;
    int mover = -1;  // who chose this node's action
    int visits = 0, available = 1;
    double value = 0;  // sum of the mover's returns
    std::vector<int> children;
    std::vector<Keyed> keyed;  // an opponent's action: per private detail
  };
  // A node on this iteration's path and the keyed statistics chosen there
  // (-1: none).
  struct Step {
    int node = 0, keyed = -1;
  };

  static int detail(const S& s, Action a) {
    if constexpr (HasPrivateDetail<S>) return s.private_detail(a);
    return 0;
  }

  int keyed_index(int node, int key) {
    auto& keyed = nodes_[static_cast<std::size_t>(node)].keyed;
    for (std::size_t i = 0; i < keyed.size(); ++i)
      if (keyed[i].key == key) return static_cast<int>(i);
    keyed.push_back({key, 0, 0, 0});
    return static_cast<int>(keyed.size()) - 1;
  }
  Keyed& keyed_stats(int node, int key) {
    const int i = keyed_index(node, key);
    return nodes_[static_cast<std::size_t>(node)].keyed[static_cast<std::size_t>(i)];
  }

  int outcome_node(int action_node, const S& s, Action a, std::vector<Step>& path) {
    bool revealed = false;
    const int node = info_tree::after_move(nodes_, action_node, s, a, revealed);
    if (revealed) path.push_back({node, -1});
    return node;
  }
  int find_child(int index, Action a) const { return info_tree::find_child(nodes_, index, a); }
  int add_child(int index, Action a, int mover) {
    return info_tree::add_child(nodes_, index, a, mover);
  }

  // UCB over the children legal in this deal, with the availability count
  // in place of the parent's visits; for an opponent's choice (`keyed`),
  // over the statistics of what it privately knows in this deal, each such
  // pair tried once before any is compared.
  Step select(int index, const ActionList& legal, const S& s, bool keyed) {
    Step best;
    best.node = -1;
    double best_score = -std::numeric_limits<double>::infinity();
    for (int child : nodes_[static_cast<std::size_t>(index)].children) {
      const Node& c = nodes_[static_cast<std::size_t>(child)];
      if (std::find(legal.begin(), legal.end(), c.action) == legal.end()) continue;
      int k = -1;
      double value = c.value, visits = c.visits, available = c.available;
      if (keyed) {
        k = keyed_index(child, detail(s, c.action));
        const Keyed& stats =
            nodes_[static_cast<std::size_t>(child)].keyed[static_cast<std::size_t>(k)];
        if (stats.visits == 0) return {child, k};
        value = stats.value, visits = stats.visits, available = stats.available;
      }
      const double mean = 0.5 * (value / visits + 1.0);
      const double score = mean + c_ * std::sqrt(std::log(available) / visits);
      if (score > best_score) best_score = score, best = {child, k};
    }
    return best;
  }

  Leaf leaf_;
  double c_;
  bool sighted_;
  std::vector<Node> nodes_;
};

}  // namespace arbor
