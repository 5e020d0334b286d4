#include "rl/game_tree.h"

#include <cmath>
#include <functional>
#include <numeric>
#include <stdexcept>

namespace arbor::rl {

int GameTree::add_terminal(double utility) {
  GameNode n;
  n.utility = utility;
  nodes_.push_back(std::move(n));
  return static_cast<int>(nodes_.size()) - 1;
}

int GameTree::add_chance(std::vector<int> children, std::vector<double> probabilities) {
  if (children.empty() || children.size() != probabilities.size())
    throw std::invalid_argument("GameTree: a chance node needs one probability per outcome");
  const double total = std::accumulate(probabilities.begin(), probabilities.end(), 0.0);
  if (std::abs(total - 1.0) > 1e-12)
    throw std::invalid_argument("GameTree: chance probabilities sum to " + std::to_string(total));
  GameNode n;
  n.kind = GameNode::Kind::kChance;
  n.children = std::move(children);
  n.chance = std::move(probabilities);
  nodes_.push_back(std::move(n));
  return static_cast<int>(nodes_.size()) - 1;
}

int GameTree::add_decision(const std::string& infoset, int player, std::vector<int> children) {
  if (player != 0 && player != 1) throw std::invalid_argument("GameTree: players are 0 and 1");
  if (children.empty()) throw std::invalid_argument("GameTree: a decision needs an action");
  int id = find_infoset(infoset);
  const int actions = static_cast<int>(children.size());
  if (id < 0) {
    infosets_.push_back({infoset, player, actions, {}});
    id = static_cast<int>(infosets_.size()) - 1;
  } else if (infosets_[id].player != player || infosets_[id].num_actions != actions) {
    throw std::invalid_argument("GameTree: information set " + infoset +
                                " seen with another player or action count");
  }
  GameNode n;
  n.kind = GameNode::Kind::kDecision;
  n.player = player;
  n.infoset = id;
  n.children = std::move(children);
  nodes_.push_back(std::move(n));
  const int index = static_cast<int>(nodes_.size()) - 1;
  infosets_[id].nodes.push_back(index);
  return index;
}

void GameTree::finish() {
  if (nodes_.empty()) throw std::invalid_argument("GameTree: no nodes");
  root_ = static_cast<int>(nodes_.size()) - 1;
}

int GameTree::find_infoset(const std::string& name) const {
  for (std::size_t i = 0; i < infosets_.size(); ++i)
    if (infosets_[i].name == name) return static_cast<int>(i);
  return -1;
}

Strategy GameTree::uniform() const {
  Strategy s;
  for (const InfoSet& set : infosets_)
    s.emplace_back(static_cast<std::size_t>(set.num_actions), 1.0 / set.num_actions);
  return s;
}

void GameTree::check(const Strategy& s) const {
  if (s.size() != infosets_.size())
    throw std::invalid_argument("strategy has " + std::to_string(s.size()) +
                                " information sets, the game " + std::to_string(infosets_.size()));
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto& d = s[i];
    double total = 0;
    for (double p : d) {
      if (!(p >= 0)) throw std::invalid_argument("strategy at " + infosets_[i].name + ": p < 0");
      total += p;
    }
    if (static_cast<int>(d.size()) != infosets_[i].num_actions || std::abs(total - 1) > 1e-9)
      throw std::invalid_argument("strategy at " + infosets_[i].name + " is not a distribution");
  }
}

double GameTree::value(const Strategy& s) const {
  check(s);
  const std::function<double(int)> walk = [&](int index) {
    const GameNode& n = nodes_[static_cast<std::size_t>(index)];
    if (n.kind == GameNode::Kind::kTerminal) return n.utility;
    double v = 0;
    for (std::size_t k = 0; k < n.children.size(); ++k) {
      const double p = n.kind == GameNode::Kind::kChance
                           ? n.chance[k]
                           : s[static_cast<std::size_t>(n.infoset)][k];
      if (p > 0) v += p * walk(n.children[k]);
    }
    return v;
  };
  return walk(root_);
}

double GameTree::best_response_value(const Strategy& s, int player, Strategy* best) const {
  check(s);
  const double sign = player == 0 ? 1.0 : -1.0;
  // Each node's chance of being reached by chance and the other player
  // alone: what weighs the histories of one of `player`'s sets.
  std::vector<double> others(nodes_.size(), 0.0);
  const std::function<void(int, double)> reach = [&](int index, double p) {
    const GameNode& n = nodes_[static_cast<std::size_t>(index)];
    others[static_cast<std::size_t>(index)] = p;
    for (std::size_t k = 0; k < n.children.size(); ++k) {
      double q = p;
      if (n.kind == GameNode::Kind::kChance) q *= n.chance[k];
      if (n.kind == GameNode::Kind::kDecision && n.player != player)
        q *= s[static_cast<std::size_t>(n.infoset)][k];
      reach(n.children[k], q);
    }
  };
  reach(root_, 1.0);
  // A set's action is chosen when first needed, from the values below it,
  // which perfect recall puts deeper: the choice never waits on itself.
  std::vector<int> choice(infosets_.size(), -1);
  std::vector<double> memo(nodes_.size(), std::nan(""));
  std::function<double(int)> node_value;
  const auto choose = [&](int set) {
    if (choice[static_cast<std::size_t>(set)] >= 0) return choice[static_cast<std::size_t>(set)];
    if (choice[static_cast<std::size_t>(set)] == -2)
      throw std::logic_error("GameTree: information set " + infosets_[set].name +
                             " lies below itself (imperfect recall)");
    choice[static_cast<std::size_t>(set)] = -2;
    const InfoSet& info = infosets_[static_cast<std::size_t>(set)];
    int pick = 0;
    double pick_value = -1e300;
    for (int a = 0; a < info.num_actions; ++a) {
      double q = 0;
      for (int h : info.nodes)
        q += others[static_cast<std::size_t>(h)] *
             node_value(nodes_[static_cast<std::size_t>(h)].children[static_cast<std::size_t>(a)]);
      if (q > pick_value + 1e-15) {
        pick = a;
        pick_value = q;
      }
    }
    choice[static_cast<std::size_t>(set)] = pick;
    return pick;
  };
  node_value = [&](int index) {
    double& m = memo[static_cast<std::size_t>(index)];
    if (!std::isnan(m)) return m;
    const GameNode& n = nodes_[static_cast<std::size_t>(index)];
    double v = 0;
    if (n.kind == GameNode::Kind::kTerminal) {
      v = sign * n.utility;
    } else if (n.kind == GameNode::Kind::kDecision && n.player == player) {
      v = node_value(n.children[static_cast<std::size_t>(choose(n.infoset))]);
    } else {
      for (std::size_t k = 0; k < n.children.size(); ++k) {
        const double p = n.kind == GameNode::Kind::kChance
                             ? n.chance[k]
                             : s[static_cast<std::size_t>(n.infoset)][k];
        if (p > 0) v += p * node_value(n.children[k]);
      }
    }
    m = v;
    return v;
  };
  const double result = node_value(root_);
  if (best != nullptr) {
    *best = s;
    for (std::size_t i = 0; i < infosets_.size(); ++i) {
      if (infosets_[i].player != player) continue;
      const int a = choose(static_cast<int>(i));
      std::fill((*best)[i].begin(), (*best)[i].end(), 0.0);
      (*best)[i][static_cast<std::size_t>(a)] = 1.0;
    }
  }
  return result;
}

double GameTree::nash_conv(const Strategy& s) const {
  // The two players' values under s sum to zero, so the gains sum to this.
  return best_response_value(s, 0) + best_response_value(s, 1);
}

}  // namespace arbor::rl
