// The --game / --size / --rule flags shared by the commands that play any
// game, and the dispatch from a game's name to its State type.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "cli/options.h"
#include "games/go/state.h"
#include "games/gomoku/state.h"
#include "games/nim.h"
#include "games/stratego/state.h"
#include "games/tictactoe.h"

namespace arbor::cli {

struct GameChoice {
  std::string game;
  int size = 0;                    // 0: the game's usual size (Go 9, gomoku 15)
  std::string rule = "freestyle";  // gomoku: freestyle | exact
};

inline void add_game_options(Options& o, GameChoice& g, const std::vector<std::string>& games) {
  o.add("game", &g.game, "Game", games);
  o.add("size", &g.size,
        "Board size: Go " + std::to_string(go::kMinSize) + ".." + std::to_string(go::kMaxSize) +
            " (default 9), gomoku " + std::to_string(gomoku::kMinSize) + ".." +
            std::to_string(gomoku::kMaxSize) + " (default 15)",
        0, gomoku::kMaxSize);
  o.add("rule", &g.rule, "Gomoku: five or more wins, or exactly five", {"freestyle", "exact"});
}

inline gomoku::Rules gomoku_rules(const GameChoice& g) {
  gomoku::Rules r;
  r.width = r.height = g.size == 0 ? 15 : g.size;
  r.exact_five = g.rule == "exact";
  return r;
}

// The rules as a run's store records them ("size=9"; "size=15 rule=exact").
inline std::string rules_text(const GameChoice& g) {
  if (g.game == "go") return "size=" + std::to_string(g.size == 0 ? 9 : g.size);
  if (g.game == "gomoku")
    return "size=" + std::to_string(g.size == 0 ? 15 : g.size) + " rule=" + g.rule;
  return "";
}

// The inverse of rules_text; nullopt for text it did not write.
inline std::optional<GameChoice> parse_rules(const std::string& game, const std::string& rules) {
  GameChoice g{game};
  if (game == "tictactoe" || game == "nim") {
    if (!rules.empty()) return std::nullopt;
    return g;
  }
  char rule[16] = {};
  const int n = std::sscanf(rules.c_str(), "size=%d rule=%15s", &g.size, rule);
  if (game == "go" && n == 1) return g;
  if (game == "gomoku" && n == 2 &&
      (std::string(rule) == "freestyle" || std::string(rule) == "exact")) {
    g.rule = rule;
    return g;
  }
  return std::nullopt;
}

// A set of games a command plays; with_game instantiates its work for
// these alone.
template <class... S>
struct Games {};
using AllGames = Games<tictactoe::State, nim::State, go::State, gomoku::State, stratego::State>;

template <class T, class... S>
constexpr bool has_game(Games<S...>) {
  return (std::is_same_v<T, S> || ...);
}
template <class First, class... S>
First first_game(Games<First, S...>);

// Calls f(start state) for the chosen game, one of `Set`. Throws
// ConfigError on a size the game does not have or a game not in the set.
template <class Set = AllGames, class F>
auto with_game(const GameChoice& g, F&& f) {
  // Every game's work returns the same type; only the set's are compiled.
  using Result = decltype(f(std::declval<const decltype(first_game(Set{}))&>()));
  const auto start = [&]<class T>(T state) -> Result {
    if constexpr (has_game<T>(Set{})) {
      return f(state);
    } else {
      throw ConfigError("game: this command does not play " + g.game);
    }
  };
  if (g.game == "go") {
    const int size = g.size == 0 ? 9 : g.size;
    if (size < go::kMinSize || size > go::kMaxSize)
      throw ConfigError("size: Go boards are " + std::to_string(go::kMinSize) + ".." +
                        std::to_string(go::kMaxSize) + ", not " + std::to_string(size));
    return start(go::State{size});
  }
  if (g.game == "gomoku") {
    const gomoku::Rules rules = gomoku_rules(g);
    if (const std::string problem = rules.validate(); !problem.empty())
      throw ConfigError("size: " + problem);
    return start(gomoku::State{rules});
  }
  if (g.game == "nim") return start(nim::State{});
  if (g.game == "stratego") return start(stratego::State{});
  return start(tictactoe::State{});
}

}  // namespace arbor::cli
