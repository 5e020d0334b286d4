// `arbor play`: a game in the terminal, a human against the engine (or the
// engine against itself with --human none).
#include <iostream>
#include <memory>
#include <string>

#include "cli/command.h"
#include "cli/engine_options.h"
#include "cli/game_choice.h"
#include "cli/game_players.h"

namespace arbor::cli {

namespace {

struct PlayConfig {
  GameChoice game{"tictactoe"};
  std::string human = "first";
  EngineSettings engine;
  PlayConfig() { engine.playouts = 20000; }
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
  auto engine = make_game_player<S>(cfg.engine, state);
  const int human = cfg.human == "first" ? 0 : cfg.human == "second" ? 1 : -1;
  if constexpr (std::is_same_v<S, stratego::State>) {
    Rng rng(static_cast<std::uint64_t>(cfg.engine.seed));
    state = S::random(rng);  // both armies set up by the seed
  }
  // With hidden information the human sees only what their side may.
  const auto view = [&](const S& s) {
    if constexpr (requires { s.to_string(human); }) {
      return s.to_string(s.is_terminal() ? -1 : human);
    } else {
      return s.to_string();
    }
  };
  while (!state.is_terminal()) {
    out << "\n" << view(state);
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
      action = engine->choose(state);
      out << "arbor (" << player_name(state, state.to_move()) << ") plays "
          << state.action_to_string(action);
      const std::string info = engine->describe_last();
      if (!info.empty()) out << "   [" << info << "]";
      out << "\n";
    }
    engine->observe(state, action);
    state.apply(action);
  }
  out << "\n" << view(state);
  const Returns r = state.returns();
  if (human >= 0 && r[0] != r[1]) out << (r[human] > 0 ? "you win" : "arbor wins") << ": ";
  out << result_text(state) << "\n";
  return 0;
}

}  // namespace

Command add_play_command(CLI::App& parent) {
  CLI::App* app = add_subcommand(parent, "play", "Play a game in the terminal against the engine");
  auto cfg = std::make_shared<PlayConfig>();
  auto options = std::make_shared<Options>(*app);
  add_game_options(*options, cfg->game, AllGames{});
  options->add("human", &cfg->human, "Which side the human takes", {"first", "second", "none"});
  add_engine_options(*options, cfg->engine, "");
  return {app, [cfg, options] {
            options->resolve();
            check_engine_settings(*options, cfg->engine, "");
            if (options->print_config_if_requested()) return 0;
            return with_game(cfg->game, [&](const auto& start) {
              return play_loop(start, *cfg, std::cin, std::cout);
            });
          }};
}

}  // namespace arbor::cli
