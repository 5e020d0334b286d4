// Flags for one built-in engine, shared by `arbor play` and `arbor duel`.
#pragma once

#include <string>

#include "cli/options.h"
#include "cli/players.h"

namespace arbor::cli {

// The engines, registered once: --engine's choices, its help and the
// listing in `arbor --help` come from here; make_search_engine
// (cli/search_engines.h) and the Stratego bots build them.
struct EngineEntry {
  const char* name;
  const char* summary;
};
inline constexpr EngineEntry kEngines[] = {
    {"uct", "UCT with random rollouts (Stratego: information-set MCTS)"},
    {"random", "uniform random moves"},
    {"zero", "Arbor-Zero: PUCT with a policy-value net (--model; 9x9 Go: the shipped net)"},
    {"alphago",
     "AlphaGo-style: PUCT with the SL policy (--model), the value net (--value-model) and "
     "rollouts (--rollout-model) mixed by --lambda (9x9 Go: the shipped nets)"},
    {"greedy", "Stratego: takes known weaker pieces, keeps clear of known stronger ones"},
    {"pimc", "Stratego: UCT on dealt states of the hidden ranks (PIMC)"},
    {"ismcts", "Stratego: single-observer information-set MCTS"},
};

// "name: summary" a line, for help texts.
std::string engine_listing();

// Registers --{prefix}engine, --{prefix}playouts, ... for `e`.
void add_engine_options(Options& options, EngineSettings& e, const std::string& prefix);

// Checks what the ranges alone cannot (throws ConfigError), and notes
// which settings the user gave. Call after options.resolve().
void check_engine_settings(const Options& options, EngineSettings& e, const std::string& prefix);

// The game's result as a line of text ("B+12", "X wins", "draw").
template <Game S>
std::string result_text(const S& state) {
  const Returns r = state.returns();
  if constexpr (requires {
                  state.score();
                  state.resigned();
                }) {
    if (state.resigned() != 0) return state.resigned() == 1 ? "W+R" : "B+R";
    const float score = state.score();
    if (score == 0) return "draw (jigo)";
    std::string margin = std::to_string(std::abs(score));
    margin.erase(margin.find_last_not_of('0') + 1);
    if (margin.back() == '.') margin.pop_back();
    return (score > 0 ? "B+" : "W+") + margin;
  }
  if (r[0] == r[1]) return "draw";
  const int winner = r[0] > r[1] ? 0 : 1;
  if constexpr (requires { S::player_name(winner); }) return S::player_name(winner) + " wins";
  return (winner == 0 ? std::string("first player") : std::string("second player")) + " wins";
}

}  // namespace arbor::cli
