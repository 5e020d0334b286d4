// Games between two searchers (gating, reports): each side searches with its
// own evaluator and configuration and no exploration noise; the first
// `opening_plies` moves are sampled by visit count so that the games differ.
#pragma once

#include "engine/search_player.h"

namespace arbor::selfplay {

// The result for side A (+1 win, 0 draw, -1 loss); A moves first if a_first.
template <Game S, class EvalA, class EvalB>
float arena_game(const S& start, const EvalA& a, SearchConfig config_a, int visits_a,
                 const EvalB& b, SearchConfig config_b, int visits_b, int opening_plies,
                 bool a_first, std::uint64_t seed, int max_plies = 1000) {
  Rng rng(seed);
  config_a.seed = config_b.seed = rng.next();
  SearchPlayer<S, EvalA> pa(config_a, a);
  SearchPlayer<S, EvalB> pb(config_b, b);
  S state = start;
  pa.restart(state);
  pb.restart(state);
  const int a_player = a_first ? start.to_move() : 1 - start.to_move();
  for (int ply = 0; !state.is_terminal() && ply < max_plies; ++ply) {
    const float tau = ply < opening_plies ? 1.0f : 0.0f;
    Action move;
    if (state.to_move() == a_player) {
      pa.sync(state);
      pa.search(visits_a);
      move = pa.choose(tau, rng);
    } else {
      pb.sync(state);
      pb.search(visits_b);
      move = pb.choose(tau, rng);
    }
    pa.observe(state, move);
    pb.observe(state, move);
    state.apply(move);
  }
  return state.is_terminal() ? state.returns()[a_player] : 0.0f;
}

// PUCT, one thread, a 256 MiB tree: how nets meet in gating.
inline SearchConfig arena_puct_config() {
  SearchConfig sc;
  sc.rule = SelectionRule::kPuct;
  sc.threads = 1;
  sc.max_memory = std::size_t{256} << 20;
  return sc;
}

// Two nets at the same visit count.
template <Game S, class EvalA, class EvalB>
float arena_game(const S& start, const EvalA& a, const EvalB& b, int visits, int opening_plies,
                 bool a_first, std::uint64_t seed, int max_plies = 1000) {
  return arena_game(start, a, arena_puct_config(), visits, b, arena_puct_config(), visits,
                    opening_plies, a_first, seed, max_plies);
}

}  // namespace arbor::selfplay
