// Learning an equilibrium of a two-player game by self-play, with the
// exact measure of how far from one a strategy is (NashConv, computed by
// a best response over the whole game):
//   normal form: fictitious play (Brown 1951; each player best-responds to
//     the other's empirical mix) and regret-matching self-play (Hart and
//     Mas-Colell 2000), whose average strategies converge in zero-sum games;
//   extensive form: counterfactual regret minimisation (Zinkevich et al.
//     2007) and full-width extensive-form fictitious play (XFP, Heinrich,
//     Lanctot and Silver 2015).
// Every method here is deterministic: ties go to the lowest action, and
// the normal-form learners play each player's first action in round one.
#pragma once

#include <vector>

#include "rl/envs/matrix_games.h"
#include "rl/game_tree.h"

namespace arbor::rl {

// NashConv of the average strategy, every `record_every` iterations.
struct EquilibriumCurve {
  std::vector<int> iterations;
  std::vector<double> nash_conv;
  void add(int iteration, double value) {
    iterations.push_back(iteration);
    nash_conv.push_back(value);
  }
};

struct MatrixSolution {
  std::vector<double> row, col;  // the average (empirical) strategies
  EquilibriumCurve curve;
};

MatrixSolution fictitious_play(const MatrixGame& game, int iterations, int record_every);
MatrixSolution regret_matching(const MatrixGame& game, int iterations, int record_every);

struct TreeSolution {
  Strategy average;
  EquilibriumCurve curve;
};

// Vanilla CFR; the average strategy is the one that converges. Alternating
// updates (player 0's regrets, then player 1's against player 0's new
// strategy, each iteration) converge faster in practice than simultaneous
// ones, which update both from the same walk.
TreeSolution cfr(const GameTree& tree, int iterations, int record_every, bool alternating = true);
// XFP from the uniform strategy: each iteration mixes every player's best
// response into its strategy with weight 1/(t+1), set by set in proportion
// to how often each strategy reaches the set (the realisation weights).
TreeSolution extensive_fictitious_play(const GameTree& tree, int iterations, int record_every);

// `player`'s probability of its own actions leading to each information
// set of its own under `s` (its realisation weight; 0 for the other's).
std::vector<double> realization_weights(const GameTree& tree, const Strategy& s, int player);

}  // namespace arbor::rl
