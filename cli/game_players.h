// The player an engine setting names, for any game that `arbor play` and
// `arbor duel` seat: Stratego gets its bots (where "uct" means ISMCTS, the
// UCT of hidden information), the others their perfect-information
// engines (uct, random, zero, alphago). Instantiated once, in
// game_players.cpp: every engine of every game is a lot of code to compile.
#pragma once

#include <memory>

#include "cli/players.h"
#include "games/go/state.h"
#include "games/gomoku/state.h"
#include "games/nim.h"
#include "games/stratego/state.h"
#include "games/tictactoe.h"

namespace arbor::cli {

// Throws ConfigError for an engine the game does not have, or a net file
// that is missing, damaged or for another game.
template <Game S>
std::unique_ptr<Player<S>> make_game_player(const EngineSettings& e, const S& example);

extern template std::unique_ptr<Player<tictactoe::State>> make_game_player(const EngineSettings&,
                                                                           const tictactoe::State&);
extern template std::unique_ptr<Player<nim::State>> make_game_player(const EngineSettings&,
                                                                     const nim::State&);
extern template std::unique_ptr<Player<go::State>> make_game_player(const EngineSettings&,
                                                                    const go::State&);
extern template std::unique_ptr<Player<gomoku::State>> make_game_player(const EngineSettings&,
                                                                        const gomoku::State&);
extern template std::unique_ptr<Player<stratego::State>> make_game_player(const EngineSettings&,
                                                                          const stratego::State&);

}  // namespace arbor::cli
