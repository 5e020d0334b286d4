// Two-player zero-sum games in extensive form, small enough to write out
// whole (Kuhn poker has 55 nodes): chance, decision and terminal nodes;
// information sets grouping the decision nodes a player cannot tell
// apart. A behavioural strategy gives each information set a distribution
// over its actions. The exact tools the solvers are checked with live
// here: a profile's expected value, a best response found by walking the
// whole tree, and NashConv (each player's gain from best-responding,
// summed: 0 exactly at an equilibrium; exploitability is half of it).
#pragma once

#include <string>
#include <vector>

namespace arbor::rl {

struct GameNode {
  enum class Kind { kChance, kDecision, kTerminal };
  Kind kind = Kind::kTerminal;
  int player = -1;             // decision: who acts, 0 or 1
  int infoset = -1;            // decision: its information set
  std::vector<int> children;   // one per action or chance outcome
  std::vector<double> chance;  // chance: each outcome's probability
  double utility = 0;          // terminal: player 0's payoff (player 1 gets minus it)
};

struct InfoSet {
  std::string name;
  int player = 0;
  int num_actions = 0;
  std::vector<int> nodes;  // its decision nodes
};

// Per information set, a distribution over its actions.
using Strategy = std::vector<std::vector<double>>;

class GameTree {
 public:
  // Builders add nodes and return their index, children before parents.
  // An information set is created by the first decision node naming it,
  // and every later one must agree on its player and action count.
  int add_terminal(double utility);
  int add_chance(std::vector<int> children, std::vector<double> probabilities);
  int add_decision(const std::string& infoset, int player, std::vector<int> children);
  // The root is the last node added (trees are built bottom up); call once.
  void finish();

  const std::vector<GameNode>& nodes() const { return nodes_; }
  const std::vector<InfoSet>& infosets() const { return infosets_; }
  int root() const { return root_; }
  int find_infoset(const std::string& name) const;  // -1 when there is none

  Strategy uniform() const;
  // Throws std::invalid_argument unless `s` has a distribution for each set.
  void check(const Strategy& s) const;
  // Player 0's expected payoff when both play `s`.
  double value(const Strategy& s) const;
  // `player`'s best payoff against the other's part of `s`; with `best`,
  // also the best response (a pure strategy) written into its sets.
  double best_response_value(const Strategy& s, int player, Strategy* best = nullptr) const;
  double nash_conv(const Strategy& s) const;
  double exploitability(const Strategy& s) const { return nash_conv(s) / 2; }

 private:
  std::vector<GameNode> nodes_;
  std::vector<InfoSet> infosets_;
  int root_ = -1;
};

}  // namespace arbor::rl
