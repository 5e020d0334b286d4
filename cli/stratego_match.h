// `arbor match --game stratego`: two built-in bots in seat-swapped pairs of
// games on identical setups, the score with a Wilson interval.
#pragma once

#include <cstdint>
#include <string>

namespace arbor::cli {

struct StrategoMatchConfig {
  // "random", "greedy", "pimc", "ismcts", "isnet", "net" or "oracle" (UCT
  // that sees the true state: the bound), optionally ":PLAYOUTS" or
  // ":key=value,..." (playouts, ms, deals, depth, rollout=captures|random,
  // c, opponent=sighted|blind, stillness, model, lambda, fpu, odeals,
  // belief, explore, noise)
  std::string a, b;
  int games = 200;
  int playouts = 2000;
  std::uint64_t seed = 1;
  bool guarded_setups = false;  // the Flag on the back row behind a piece
  // A sample store (SQLite file or postgresql:// URI): every game is added
  // with source "stratego", a sample for each move a searching bot chose
  // (its root visits; the game's outcome for the mover), for `arbor train
  // --game stratego`. Needs guarded setups, which the trainer deals again
  // from each game's seed.
  std::string store;
  std::string worker = "match";  // the stored games' worker name
};

// Prints one line per game and a summary; returns a's score in [0, 1].
// Throws ConfigError for an unknown bot.
double run_stratego_match(const StrategoMatchConfig& cfg);

}  // namespace arbor::cli
