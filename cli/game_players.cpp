#include "cli/game_players.h"

#include "cli/search_engines.h"
#include "cli/stratego_players.h"

namespace arbor::cli {

template <Game S>
std::unique_ptr<Player<S>> make_game_player(const EngineSettings& e, const S& example) {
  check_plays(e, S::kName);
  if constexpr (std::is_same_v<S, stratego::State>) {
    StrategoBotSettings s;
    s.kind = e.engine;
    s.playouts = e.playouts > 0 ? e.playouts : 1000;
    s.seed = static_cast<std::uint64_t>(e.seed);
    s.model = e.model;
    if (e.c_uct_given) {
      // 0 would read as "the bot's own", which is not what was asked for.
      if (!(e.c_uct > 0) && (e.engine == "pimc" || e.engine == "ismcts"))
        throw ConfigError("pimc and ismcts need --c-uct above 0");
      s.c_uct = e.c_uct;
    }
    return std::make_unique<StrategoPlayer>(s);
  } else {
    if (e.engine == "random")
      return std::make_unique<RandomPlayer<S>>(static_cast<std::uint64_t>(e.seed));
    if constexpr (std::is_same_v<S, go::State>) {
      if (example.size() == 9) {
        EngineSettings shipped = e;
        use_shipped_go9_nets(shipped);
        return make_search_bot(shipped, example);
      }
    }
    return make_search_bot(e, example);
  }
}

template std::unique_ptr<Player<tictactoe::State>> make_game_player(const EngineSettings&,
                                                                    const tictactoe::State&);
template std::unique_ptr<Player<nim::State>> make_game_player(const EngineSettings&,
                                                              const nim::State&);
template std::unique_ptr<Player<go::State>> make_game_player(const EngineSettings&,
                                                             const go::State&);
template std::unique_ptr<Player<gomoku::State>> make_game_player(const EngineSettings&,
                                                                 const gomoku::State&);
template std::unique_ptr<Player<stratego::State>> make_game_player(const EngineSettings&,
                                                                   const stratego::State&);

}  // namespace arbor::cli
