// Games between two nets (gating): each side searches with its own net and
// no exploration noise; the first `opening_plies` moves are sampled by visit
// count so that the games differ.
#pragma once

#include "engine/mcts.h"

namespace arbor::selfplay {

// The result for side A (+1 win, 0 draw, -1 loss); A moves first if a_first.
template <Game S, class EvalA, class EvalB>
float arena_game(const S& start, const EvalA& a, const EvalB& b, int visits, int opening_plies,
                 bool a_first, std::uint64_t seed, int max_plies = 1000) {
  Rng rng(seed);
  SearchConfig sc;
  sc.rule = SelectionRule::kPuct;
  sc.threads = 1;
  sc.seed = rng.next();
  sc.max_memory = std::size_t{256} << 20;
  Mcts<S, EvalA> ma(sc, a);
  Mcts<S, EvalB> mb(sc, b);
  S state = start;
  ma.set_root(state);
  mb.set_root(state);
  const int a_player = a_first ? start.to_move() : 1 - start.to_move();
  for (int ply = 0; !state.is_terminal() && ply < max_plies; ++ply) {
    const float tau = ply < opening_plies ? 1.0f : 0.0f;
    Action move;
    if (state.to_move() == a_player) {
      ma.search(visits);
      move = ma.choose_action(tau, rng);
    } else {
      mb.search(visits);
      move = mb.choose_action(tau, rng);
    }
    state.apply(move);
    ma.advance(move);
    mb.advance(move);
  }
  return state.is_terminal() ? state.returns()[a_player] : 0.0f;
}

}  // namespace arbor::selfplay
