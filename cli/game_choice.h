// The games Arbor plays, registered once: the --game / --size / --rule
// flags shared by the commands that play any game, and the dispatch from a
// game's name to its State type.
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

// The registry: one entry a game, its name and how the flags make its
// starting state and the rules text a run's store records. Adding a game
// is one entry here and its place in AllGames.
template <class S>
struct GameEntry;

template <>
struct GameEntry<tictactoe::State> {
  static constexpr const char* kName = "tictactoe";
  static tictactoe::State start(const GameChoice&) { return {}; }
  static std::string rules(const GameChoice&) { return ""; }
};

template <>
struct GameEntry<nim::State> {
  static constexpr const char* kName = "nim";
  static nim::State start(const GameChoice&) { return {}; }
  static std::string rules(const GameChoice&) { return ""; }
};

template <>
struct GameEntry<go::State> {
  static constexpr const char* kName = "go";
  static int size(const GameChoice& g) { return g.size == 0 ? 9 : g.size; }
  static go::State start(const GameChoice& g) {
    const int n = size(g);
    if (n < go::kMinSize || n > go::kMaxSize)
      throw ConfigError("size: Go boards are " + std::to_string(go::kMinSize) + ".." +
                        std::to_string(go::kMaxSize) + ", not " + std::to_string(n));
    return go::State{n};
  }
  static std::string rules(const GameChoice& g) { return "size=" + std::to_string(size(g)); }
};

template <>
struct GameEntry<gomoku::State> {
  static constexpr const char* kName = "gomoku";
  static gomoku::Rules of(const GameChoice& g) {
    gomoku::Rules r;
    r.width = r.height = g.size == 0 ? 15 : g.size;
    r.exact_five = g.rule == "exact";
    return r;
  }
  static gomoku::State start(const GameChoice& g) {
    const gomoku::Rules r = of(g);
    if (const std::string problem = r.validate(); !problem.empty())
      throw ConfigError("size: " + problem);
    return gomoku::State{r};
  }
  static std::string rules(const GameChoice& g) {
    return "size=" + std::to_string(g.size == 0 ? 15 : g.size) + " rule=" + g.rule;
  }
};

template <>
struct GameEntry<stratego::State> {
  static constexpr const char* kName = "stratego";
  static stratego::State start(const GameChoice&) { return {}; }
  // A run's games are on guarded setups, dealt from each game's seed.
  static std::string rules(const GameChoice&) { return "setups=guarded"; }
};

// A set of games a command plays; with_game instantiates its work for
// these alone.
template <class... S>
struct Games {};
using AllGames = Games<tictactoe::State, nim::State, go::State, gomoku::State, stratego::State>;

template <class First, class... S>
First first_game(Games<First, S...>);

template <class... S>
std::vector<std::string> game_names(Games<S...>) {
  return {GameEntry<S>::kName...};
}

// --game (one of `Set`'s names), --size and --rule.
template <class Set>
void add_game_options(Options& o, GameChoice& g, Set set) {
  o.add("game", &g.game, "Game", game_names(set));
  o.add("size", &g.size,
        "Board size: Go " + std::to_string(go::kMinSize) + ".." + std::to_string(go::kMaxSize) +
            " (default 9), gomoku " + std::to_string(gomoku::kMinSize) + ".." +
            std::to_string(gomoku::kMaxSize) + " (default 15)",
        0, gomoku::kMaxSize);
  o.add("rule", &g.rule, "Gomoku: five or more wins, or exactly five", {"freestyle", "exact"});
}

inline gomoku::Rules gomoku_rules(const GameChoice& g) { return GameEntry<gomoku::State>::of(g); }

// The rules as a run's store records them ("size=9"; "size=15 rule=exact").
inline std::string rules_text(const GameChoice& g) {
  std::string text;
  [&]<class... S>(Games<S...>) {
    (void)((g.game == GameEntry<S>::kName ? (text = GameEntry<S>::rules(g), true) : false) || ...);
  }(AllGames{});
  return text;
}

// The inverse of rules_text; nullopt for text it did not write.
inline std::optional<GameChoice> parse_rules(const std::string& game, const std::string& rules) {
  GameChoice g{game};
  char rule[16] = {};
  const int n = std::sscanf(rules.c_str(), "size=%d rule=%15s", &g.size, rule);
  if (game == "gomoku" && n == 2) g.rule = rule;
  if (g.game != "go" && g.game != "gomoku") g.size = 0;
  // What rules_text writes for the choice read back must be the text itself.
  if (rules_text(g) != rules || (game == "gomoku" && g.rule != "freestyle" && g.rule != "exact"))
    return std::nullopt;
  bool known = false;
  [&]<class... S>(Games<S...>) { known = ((game == GameEntry<S>::kName) || ...); }(AllGames{});
  return known ? std::optional<GameChoice>(g) : std::nullopt;
}

// Calls f(start state) for the chosen game, one of `Set`. Throws
// ConfigError on a size the game does not have or a game not in the set.
template <class Set = AllGames, class F>
auto with_game(const GameChoice& g, F&& f) {
  // Every game's work returns the same type; only the set's are compiled.
  using Result = decltype(f(std::declval<const decltype(first_game(Set{}))&>()));
  std::optional<Result> result;
  [&]<class... S>(Games<S...>) {
    (void)((g.game == GameEntry<S>::kName ? (result.emplace(f(GameEntry<S>::start(g))), true)
                                          : false) ||
           ...);
  }(Set{});
  if (!result) throw ConfigError("game: this command does not play " + g.game);
  return std::move(*result);
}

}  // namespace arbor::cli
