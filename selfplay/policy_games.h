// Games between raw policy nets (no search), as AlphaGo's RL policy and
// value-net data need them: each move sampled from the net's softmax over
// the legal moves (never into the mover's own eye, where the game can
// tell), and the REINFORCE batch of one side's moves.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "core/rng.h"
#include "games/game.h"
#include "nn/inference.h"
#include "nn/training.h"

namespace arbor::selfplay {

// The legal moves a raw policy may choose: all, less own-eye fillings; a
// pass-only position keeps its pass.
template <Game S>
void policy_candidates(const S& s, ActionList& out) {
  s.legal_actions(out);
  if constexpr (requires(Action a) { s.fills_own_eye(a); }) {
    ActionList kept;
    for (Action a : out)
      if (!s.fills_own_eye(a)) kept.push_back(a);
    if (!kept.empty()) out = kept;
  }
}

// A move drawn from the net's policy at temperature 1 (0: the most probable).
template <Game S>
Action sample_policy_move(const S& s, nn::InferenceNet& net, Rng& rng, float temperature = 1.0f) {
  thread_local std::vector<float> planes, logits;
  const int count = net.config().input_planes;  // the net's feature set
  planes.resize(static_cast<std::size_t>(net.input_size()));
  logits.resize(static_cast<std::size_t>(s.num_actions()));
  encode_for(s, count, planes);
  float value = 0;
  net.evaluate(planes.data(), 1, logits.data(), &value);
  ActionList moves;
  policy_candidates(s, moves);
  float top = -INFINITY;
  for (Action a : moves) top = std::max(top, logits[static_cast<std::size_t>(a)]);
  if (temperature <= 0.0f) {
    for (Action a : moves)
      if (logits[static_cast<std::size_t>(a)] == top) return a;
  }
  double total = 0;
  std::array<double, kMaxActions> w;  // on the stack: raw-policy games draw a move per ply
  for (std::size_t i = 0; i < moves.size(); ++i)
    total += (w[i] = std::exp((logits[static_cast<std::size_t>(moves[i])] - top) / temperature));
  double x = rng.uniform_double() * total;
  for (std::size_t i = 0; i + 1 < moves.size(); ++i)
    if ((x -= w[i]) < 0) return moves[i];
  return moves.back();
}

struct PolicyGame {
  std::vector<Action> moves;
  Returns returns{};
};

// nets[0] moves for the first player, nets[1] for the second; a game that
// reaches max_plies unfinished counts as a draw.
template <Game S>
PolicyGame play_policy_game(const S& start, nn::InferenceNet* const nets[2], Rng& rng,
                            int max_plies) {
  PolicyGame g;
  S s = start;
  while (!s.is_terminal() && static_cast<int>(g.moves.size()) < max_plies) {
    const Action a = sample_policy_move(s, *nets[s.to_move()], rng);
    s.apply(a);
    g.moves.push_back(a);
  }
  g.returns = s.is_terminal() ? s.returns() : kDraw;
  return g;
}

// REINFORCE on `player`'s moves of the games: the policy target of each
// position is its move weighted by the game's outcome z for that player
// (minus `baseline`), so the loss's gradient is (z - b) grad(-log p(a)); the
// value loss is off. Appends to `batch` rows [0, n).
template <Game S>
void reinforce_batch(const S& start, const std::vector<PolicyGame>& games,
                     const std::vector<int>& player, float baseline, const nn::NetConfig& net,
                     nn::TrainingBatch& batch) {
  int n = 0;
  for (std::size_t g = 0; g < games.size(); ++g) {
    S s = start;
    for (Action a : games[g].moves) {
      if (s.to_move() == player[g]) ++n;
      s.apply(a);
    }
  }
  batch.resize(net, n, true);
  batch.value_weight = 0.0f;
  std::vector<float> planes(static_cast<std::size_t>(net.input_size()));
  int row = 0;
  for (std::size_t g = 0; g < games.size(); ++g) {
    S s = start;
    const float z = games[g].returns[static_cast<std::size_t>(player[g])] - baseline;
    for (Action a : games[g].moves) {
      if (s.to_move() == player[g]) {
        encode_for(s, net.input_planes, planes);
        std::copy(planes.begin(), planes.end(),
                  batch.inputs.begin() + static_cast<std::ptrdiff_t>(row) * net.input_size());
        const auto base = static_cast<std::size_t>(row) * static_cast<std::size_t>(net.num_actions);
        std::fill_n(batch.legal.begin() + static_cast<std::ptrdiff_t>(base), net.num_actions, 0);
        ActionList legal;
        s.legal_actions(legal);
        for (Action l : legal) batch.legal[base + static_cast<std::size_t>(l)] = 1;
        batch.policy[base + static_cast<std::size_t>(a)] = z;
        ++row;
      }
      s.apply(a);
    }
  }
}

}  // namespace arbor::selfplay
