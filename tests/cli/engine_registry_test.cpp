// The engine registry decides who sits at which board: every engine of
// kEngines is seated, or refused with a message naming why, exactly as its
// entry says, for a perfect-information game and for Stratego; and the
// shipped 9x9 nets are filled in for the engines that need them only.
#include <gtest/gtest.h>

#include <string>

#include "cli/game_players.h"
#include "cli/search_engines.h"

namespace arbor::cli {
namespace {

// The message a ConfigError carries, or "" when `f` throws none.
template <class F>
std::string config_error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& err) {
    return err.what();
  }
  return {};
}

// Seats `e` at `start` and has it move: "" when it played a legal move,
// else the ConfigError's message.
template <Game S>
std::string seat(const EngineSettings& e, const S& start) {
  return config_error_of([&] {
    auto player = make_game_player(e, start);
    EXPECT_TRUE(start.is_legal(player->choose(start)));
  });
}

TEST(EngineRegistry, EveryEngineIsSeatedAtTheGamesItsEntryNames) {
  for (const EngineEntry& entry : kEngines) {
    SCOPED_TRACE(entry.name);
    EngineSettings e;
    e.engine = entry.name;
    e.playouts = 20;
    const auto expect = [&](std::string_view game, const std::string& error) {
      SCOPED_TRACE(std::string(game));
      if (!plays(entry, game))
        EXPECT_NE(error.find("does not play " + std::string(game)), std::string::npos) << error;
      else if (entry.uses_nets)  // seated only with its weight file
        EXPECT_NE(error.find("model"), std::string::npos) << error;
      else
        EXPECT_EQ(error, "");
    };
    expect("tictactoe", seat(e, tictactoe::State()));
    expect("gomoku", seat(e, gomoku::State(gomoku::Rules{7, 7})));
    expect("stratego", seat(e, stratego::State()));
    // 9x9 Go seats the net engines with the shipped nets.
    const std::string go9 = seat(e, go::State(9));
    if (plays(entry, "go"))
      EXPECT_EQ(go9, "");
    else
      EXPECT_NE(go9.find("does not play go"), std::string::npos) << go9;
  }
}

TEST(EngineRegistry, TheShippedNetsFillOnlyWhatTheEngineNeedsAndWasNotGiven) {
  EngineSettings uct;
  use_shipped_go9_nets(uct);
  EXPECT_EQ(uct.model, "");

  EngineSettings zero;
  zero.engine = "zero";
  use_shipped_go9_nets(zero);
  EXPECT_EQ(zero.model, shipped_model("go9-zero.arbnn"));
  EXPECT_NE(zero.model, "");
  EXPECT_EQ(zero.value_model, "");

  EngineSettings alphago;
  alphago.engine = "alphago";
  use_shipped_go9_nets(alphago);
  EXPECT_EQ(alphago.model, shipped_model("go9-alphago-sl-policy.arbnn"));
  EXPECT_EQ(alphago.value_model, shipped_model("go9-alphago-value.arbnn"));
  EXPECT_EQ(alphago.rollout_model, shipped_model("go9-alphago-rollout.arblin"));

  // A policy given by hand keeps the other two as given: the three belong together.
  EngineSettings own = alphago;
  own.model = "mine.arbnn";
  own.value_model = "";
  own.rollout_model = "";
  use_shipped_go9_nets(own);
  EXPECT_EQ(own.value_model, "");
  EXPECT_EQ(own.rollout_model, "");
}

TEST(EngineRegistry, AnUnregisteredNameIsAClearError) {
  EngineSettings e;
  e.engine = "stockfish";
  EXPECT_NE(config_error_of([&] { engine_entry(e); }).find("no engine is called 'stockfish'"),
            std::string::npos);
}

}  // namespace
}  // namespace arbor::cli
