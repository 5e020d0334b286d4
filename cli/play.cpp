// `arbor play`: a game in the terminal, a human against the engine (or the
// engine against itself with --human none).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "cli/command.h"
#include "cli/options.h"
#include "engine/mcts.h"
#include "games/go/state.h"
#include "games/nim.h"
#include "games/tictactoe.h"

namespace arbor::cli {

namespace {

struct PlayConfig {
  std::string game = "tictactoe";
  int size = 9;
  std::string human = "first";
  int playouts = 20000;
  std::int64_t seed = 1;
  double c_uct = 1.4142135623730951;
  int max_memory_mb = 512;
};

template <Game S>
std::string player_name(const S& state, int player) {
  if constexpr (requires { state.player_name(player); }) {
    return state.player_name(player);
  } else {
    return player == 0 ? "first player" : "second player";
  }
}

template <Game S>
int play_loop(S state, const PlayConfig& cfg, std::istream& in, std::ostream& out) {
  SearchConfig search;
  search.rule = SelectionRule::kUcb1;
  search.c_uct = static_cast<float>(cfg.c_uct);
  search.max_memory = static_cast<std::size_t>(cfg.max_memory_mb) << 20;
  search.seed = static_cast<std::uint64_t>(cfg.seed);
  Mcts<S, RolloutEvaluator> mcts(search, RolloutEvaluator{});
  const int human = cfg.human == "first" ? 0 : cfg.human == "second" ? 1 : -1;

  while (!state.is_terminal()) {
    out << "\n" << state.to_string();
    Action action = kNoAction;
    if (state.to_move() == human) {
      out << player_name(state, human) << " to move (or 'quit'): " << std::flush;
      std::string line;
      if (!std::getline(in, line) || line == "quit") {
        out << "\nbye\n";
        return 0;
      }
      while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
      const auto parsed = state.parse_action(line);
      if (!parsed || !state.is_legal(*parsed)) {
        out << "not a legal move: '" << line << "'\n";
        continue;
      }
      action = *parsed;
    } else {
      mcts.set_root(state);
      const SearchSummary summary = mcts.search(cfg.playouts);
      action = summary.best_action();
      const ChildInfo& best = summary.children.front();
      out << "arbor (" << player_name(state, state.to_move()) << ") plays "
          << state.action_to_string(action) << "   [" << best.visits << " of " << cfg.playouts
          << " playouts, win rate " << static_cast<int>(50.0f * (best.q + 1.0f)) << "%]\n";
    }
    state.apply(action);
  }
  out << "\n" << state.to_string();
  const Returns r = state.returns();
  if (r[0] == r[1]) {
    out << "draw\n";
  } else {
    const int winner = r[0] > r[1] ? 0 : 1;
    if (human >= 0)
      out << (winner == human ? "you win\n" : "arbor wins\n");
    else
      out << player_name(state, winner) << " wins\n";
  }
  return 0;
}

}  // namespace

Command add_play_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand("play", "Play a game in the terminal against the engine");
  auto cfg = std::make_shared<PlayConfig>();
  auto options = std::make_shared<Options>(*app);
  options->add("game", &cfg->game, "Game to play", {"tictactoe", "nim", "go"});
  options->add("size", &cfg->size, "Board size (Go)", go::kMinSize, go::kMaxSize);
  options->add("human", &cfg->human, "Which side the human takes", {"first", "second", "none"});
  options->add("playouts", &cfg->playouts, "Engine playouts per move", 1, 100'000'000);
  options->add("seed", &cfg->seed, "Seed of the engine's random choices", 0,
               std::numeric_limits<std::int64_t>::max());
  options->add("c-uct", &cfg->c_uct, "UCB1 exploration constant", 0.0, 100.0);
  options->add("max-memory-mb", &cfg->max_memory_mb, "Cap on the search tree, MiB", 1, 1 << 20);
  return {app, [cfg, options] {
            options->resolve();
            if (options->print_config_requested()) {
              std::cout << options->to_toml();
              return 0;
            }
            if (cfg->game == "nim") return play_loop(nim::State{}, *cfg, std::cin, std::cout);
            if (cfg->game == "go")
              return play_loop(go::State{cfg->size}, *cfg, std::cin, std::cout);
            return play_loop(tictactoe::State{}, *cfg, std::cin, std::cout);
          }};
}

}  // namespace arbor::cli
