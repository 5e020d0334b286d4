// `arbor duel`: two built-in engines play N games, colours alternating.
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli/command.h"
#include "cli/engine_options.h"
#include "cli/game_choice.h"
#include "cli/game_players.h"
#include "cli/match_stats.h"

namespace arbor::cli {

namespace {

struct DuelConfig {
  GameChoice game{"go"};
  int games = 20;
  EngineSettings a, b;
  DuelConfig() { b.engine = "random"; }
};

template <Game S>
int duel(const S& start, const DuelConfig& cfg) {
  double a_points = 0;
  int a_black_wins = 0, a_white_wins = 0, draws = 0;
  for (int g = 0; g < cfg.games; ++g) {
    EngineSettings ea = cfg.a, eb = cfg.b;
    ea.seed = cfg.a.seed + g;
    eb.seed = cfg.b.seed + 1000003 + g;
    auto a = make_game_player<S>(ea, start);
    auto b = make_game_player<S>(eb, start);
    const bool a_first = g % 2 == 0;
    Player<S>* seat[2] = {a_first ? a.get() : b.get(), a_first ? b.get() : a.get()};
    S state = start;
    if constexpr (std::is_same_v<S, stratego::State>) {
      // Seat-swapped pairs on identical setups: games 2k and 2k + 1 share
      // the armies, the bots trading sides.
      Rng setup(static_cast<std::uint64_t>(cfg.a.seed) * 1'000'003 +
                static_cast<std::uint64_t>(g / 2));
      state = S::random(setup);
    }
    int moves = 0;
    while (!state.is_terminal()) {
      const Action action = seat[state.to_move()]->choose(state);
      ARBOR_CHECK(state.is_legal(action));
      seat[0]->observe(state, action);
      seat[1]->observe(state, action);
      state.apply(action);
      ++moves;
    }
    const Returns r = state.returns();
    const int a_seat = a_first ? 0 : 1;
    if (r[0] == r[1]) {
      ++draws;
      a_points += 0.5;
    } else if (r[a_seat] > 0) {
      a_points += 1;
      (a_first ? a_black_wins : a_white_wins) += 1;
    }
    std::printf("game %d: %s first, %s in %d moves (a %s)\n", g + 1, a_first ? "a" : "b",
                result_text(state).c_str(), moves,
                r[0] == r[1]    ? "draws"
                : r[a_seat] > 0 ? "wins"
                                : "loses");
    std::fflush(stdout);
  }
  const auto [lo, hi] = wilson(a_points, cfg.games);
  std::printf(
      "a (%s) against b (%s): %.1f of %d (first %d, second %d, draws %d), win rate %.1f%% [%.1f%%, "
      "%.1f%%]\n",
      cfg.a.engine.c_str(), cfg.b.engine.c_str(), a_points, cfg.games, a_black_wins, a_white_wins,
      draws, 100.0 * a_points / cfg.games, 100.0 * lo, 100.0 * hi);
  return 0;
}

}  // namespace

// The games a duel seats.
using DuelGames = Games<go::State, tictactoe::State, gomoku::State, stratego::State>;

Command add_duel_command(CLI::App& parent) {
  CLI::App* app = add_subcommand(
      parent, "duel", "Two built-in engines play a series of games, colours alternating");
  auto cfg = std::make_shared<DuelConfig>();
  auto options = std::make_shared<Options>(*app);
  add_game_options(*options, cfg->game, DuelGames{});
  options->add("games", &cfg->games, "Number of games", 1, 1'000'000);
  add_engine_options(*options, cfg->a, "a-");
  add_engine_options(*options, cfg->b, "b-");
  return {app, [cfg, options] {
            options->resolve();
            check_engine_settings(*options, cfg->a, "a-");
            check_engine_settings(*options, cfg->b, "b-");
            if (options->print_config_if_requested()) return 0;
            return with_game<DuelGames>(cfg->game,
                                        [&](const auto& start) { return duel(start, *cfg); });
          }};
}

}  // namespace arbor::cli
