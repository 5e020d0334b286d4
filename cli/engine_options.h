// Flags for one built-in engine, shared by `arbor play` and `arbor duel`.
#pragma once

#include <iterator>
#include <string>
#include <string_view>

#include "cli/options.h"
#include "cli/players.h"

namespace arbor::cli {

// The engines, registered once: --engine's choices, its help, the listing
// in `arbor --help` and which games an engine plays come from here. The
// searches among them are built by their entries in cli/search_engines.h
// (checked against this table at compile time), the Stratego bots in
// cli/stratego_players.h.
struct EngineEntry {
  const char* name;
  const char* summary;
  const char* games;  // the games it plays: their kNames, separated by spaces
  bool uses_nets;     // plays only the board its nets were trained for
};
inline constexpr EngineEntry kEngines[] = {
    {"uct", "UCT with random rollouts (Stratego: information-set MCTS)",
     "go gomoku tictactoe nim stratego", false},
    {"pure-mcts",
     "pure MCTS, a yardstick: UCT over every legal move with uniform random playouts, none "
     "of the game's tactics",
     "gomoku tictactoe nim", false},
    {"threats",
     "gomoku: PUCT with priors from the threat patterns (fours, open threes, room to grow) "
     "and threat-aware rollouts",
     "gomoku", false},
    {"random", "uniform random moves", "go gomoku tictactoe nim stratego", false},
    {"zero", "Arbor-Zero: PUCT with a policy-value net (--model; 9x9 Go: the shipped net)",
     "go gomoku tictactoe nim", true},
    {"alphago",
     "AlphaGo-style: PUCT with the SL policy (--model), the value net (--value-model) and "
     "rollouts (--rollout-model) mixed by --lambda (9x9 Go: the shipped nets)",
     "go", true},
    {"greedy", "Stratego: takes known weaker pieces, keeps clear of known stronger ones",
     "stratego", false},
    {"pimc", "Stratego: UCT on dealt states of the hidden ranks (PIMC)", "stratego", false},
    {"ismcts", "Stratego: single-observer information-set MCTS", "stratego", false},
    {"isnet", "Stratego: IS-PUCT, the information-set tree on a policy-value net (--model)",
     "stratego", true},
    {"net", "Stratego: a policy-value net's policy alone (--model)", "stratego", true},
};

// The index in kEngines of the engine called `name`, or -1.
constexpr int engine_index(std::string_view name) {
  for (int i = 0; i < static_cast<int>(std::size(kEngines)); ++i)
    if (name == kEngines[i].name) return i;
  return -1;
}

// For static checks: with ASan, GCC does not fold a global's address
// compared with nullptr, so this asks for the index.
constexpr bool is_engine(std::string_view name) { return engine_index(name) >= 0; }

// The entry named `name`, or nullptr.
constexpr const EngineEntry* find_engine(std::string_view name) {
  const int i = engine_index(name);
  return i < 0 ? nullptr : &kEngines[i];
}

// Whether `entry` plays the game called `game` (a kName).
constexpr bool plays(const EngineEntry& entry, std::string_view game) {
  std::string_view games = entry.games;
  while (!games.empty()) {
    const std::size_t space = games.find(' ');
    if (games.substr(0, space) == game) return true;
    games = space == std::string_view::npos ? std::string_view() : games.substr(space + 1);
  }
  return false;
}

// The entry of `e`'s engine; throws ConfigError for a name not registered
// (--engine's choices keep the command line from giving one).
const EngineEntry& engine_entry(const EngineSettings& e);

// Throws ConfigError, naming the games it does play, unless `e`'s engine
// plays the game called `game` (a kName).
void check_plays(const EngineSettings& e, std::string_view game);

// "name: summary" a line, for help texts.
std::string engine_listing();

// Registers --{prefix}engine, --{prefix}playouts, ... for `e`.
void add_engine_options(Options& options, EngineSettings& e, const std::string& prefix);

// Checks what the ranges alone cannot (throws ConfigError), and notes
// which settings the user gave. Call after options.resolve().
void check_engine_settings(const Options& options, EngineSettings& e, const std::string& prefix);
// Notes only which settings the user gave (engines keep their own
// defaults for the rest); for front ends whose clock comes from outside.
void note_given_options(const Options& options, EngineSettings& e, const std::string& prefix);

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
