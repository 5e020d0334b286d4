// The Stratego-lite bots: no decision depends on what the bot may not see
// (the same observation with the hidden ranks dealt differently gives the
// same move), the searches take a flag that every consistent deal puts in
// reach, also when only the setups' rule says where it is, and the ladder's
// first step holds at a reduced size.
#include <gtest/gtest.h>

#include <fstream>

#include "cli/stratego_match.h"
#include "cli/stratego_players.h"
#include "tests/support/process.h"

namespace arbor::cli {
namespace {

using stratego::State;

std::vector<State> positions(State::Setups setups) {
  std::vector<State> out;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Rng rng(seed);
    State s = State::random(rng, setups);
    ActionList moves;
    for (int ply = 0; ply < static_cast<int>(4 * seed) && !s.is_terminal(); ++ply) {
      s.legal_actions(moves);
      s.apply(moves[rng.uniform(static_cast<std::uint32_t>(moves.size()))]);
    }
    if (!s.is_terminal()) out.push_back(s);
  }
  return out;
}

TEST(StrategoBots, DecisionsDependOnlyOnTheObservation) {
  for (const auto setups : {State::Setups::kUniform, State::Setups::kGuarded}) {
    for (const char* kind : {"random", "greedy", "pimc", "ismcts", "pimc+", "ismcts+"}) {
      for (const State& s : positions(setups)) {
        const int me = s.to_move();
        Rng rng(99);
        // The enemy's hidden ranks dealt anew, as the setups could have put them.
        const State other = State::deal(s.observation(me), rng, setups);
        ASSERT_EQ(other.observation(me), s.observation(me));
        StrategoBotSettings cfg;
        cfg.kind = kind;
        // "+": with the belief that reads the enemy's last move.
        if (cfg.kind.back() == '+') cfg.kind.pop_back(), cfg.stillness = 1;
        cfg.playouts = 300;
        cfg.seed = 5;
        cfg.setups = setups;
        auto a = make_stratego_bot(cfg), b = make_stratego_bot(cfg);
        EXPECT_EQ(a->choose(s.observation(me)), b->choose(other.observation(me))) << kind;
      }
    }
  }
}

TEST(StrategoBots, SearchesTakeAFlagEveryDealPutsInReach) {
  // Blue's only unmoved piece left is on d4, so every deal makes it the
  // Flag (Blue's Bomb is gone); Red's Scout on d2 can reach it.
  State s = State::from_board(
      "b3 . . . . . "
      ". . . . . . "
      ". ~ . bF ~ . "
      ". ~ . . ~ . "
      ". . . r2 . . "
      "rM . . . . rF");
  // Make Blue's Miner a moved piece: Blue shuttles it once while Red waits.
  s.apply(*s.parse_action("a1-b1"));
  s.apply(*s.parse_action("a6-b6"));
  for (const char* kind : {"greedy", "pimc", "ismcts"}) {
    StrategoBotSettings cfg;
    cfg.kind = kind;
    cfg.playouts = 400;
    auto bot = make_stratego_bot(cfg);
    EXPECT_EQ(s.action_to_string(bot->choose(s.observation(0))), "d2-d4") << kind;
  }
}

TEST(StrategoBots, SearchesKnowWhereAGuardedSetupHidesTheFlag) {
  // Blue's unmoved pieces are on c6, which had the Miner in front of it at
  // the start, and a5, on the front row: each holds the Flag in half the
  // uniform deals, but a guarded setup can only have put it on c6. Both
  // Scouts can attack one of them.
  State s = State::from_board(
      ". . bF . . . "
      "b2 . b3 . . . "
      ". ~ . . ~ . "
      ". ~ . . ~ . "
      ". . . . . . "
      "r2 . r2 . . rF");
  s.apply(*s.parse_action("a1-a2"));
  s.apply(*s.parse_action("c5-d5"));  // the Miner steps aside
  for (const char* kind : {"pimc", "ismcts"}) {
    StrategoBotSettings cfg;
    cfg.kind = kind;
    cfg.playouts = 400;
    cfg.setups = State::Setups::kGuarded;
    auto bot = make_stratego_bot(cfg);
    EXPECT_EQ(s.action_to_string(bot->choose(s.observation(0))), "c1-c6") << kind;
  }
}

TEST(StrategoBots, TheOracleTakesTheFlagNoObservationCanTellFromTheBomb) {
  // Blue's unmoved pieces are a6 and c6, its Bomb and Flag in either order:
  // every deal puts the Flag on each half the time, and the Marshal on b6
  // wins on the Flag and dies on the Bomb. The oracle sees which is which.
  for (const auto& [board, flag_move] : std::vector<std::pair<const char*, const char*>>{
           {"bB rM bF . . b3 ", "b6-c6"}, {"bF rM bB . . b3 ", "b6-a6"}}) {
    State s = State::from_board(std::string(board) +
                                ". . . . . . "
                                ". ~ . . ~ . "
                                ". ~ . . ~ . "
                                ". . . . . . "
                                "r2 . . . . rF");
    s.apply(*s.parse_action("a1-b1"));
    s.apply(*s.parse_action("f6-f5"));  // the Miner moves: not the Flag
    StrategoBotSettings cfg;
    cfg.kind = "oracle";
    cfg.playouts = 400;
    OracleStrategoBot oracle(cfg);
    EXPECT_EQ(s.action_to_string(oracle.choose(s)), flag_move);
  }
  EXPECT_THROW(make_stratego_bot({.kind = "oracle"}), ConfigError);  // not a player
  const auto m = testing::run_process({ARBOR_BINARY, "match", "--game", "stratego", "--black",
                                       "oracle:40", "--white", "pimc:40", "--games", "2"});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_NE(m.out.find("a (oracle:40) against b (pimc:40)"), std::string::npos) << m.out;
}

TEST(StrategoBots, GreedyBeatsRandomInSeatSwappedPairs) {
  const double score = run_stratego_match({"greedy", "random", 60, 100, 3});
  EXPECT_GT(score, 0.6);
}

TEST(StrategoBots, PlayShowsOnlyTheHumansSide) {
  const auto r = testing::run_process(
      {ARBOR_BINARY, "play", "--game", "stratego", "--engine", "greedy", "--seed", "4"},
      "z9-z8\nquit\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("?'"), std::string::npos) << r.out;  // Blue's hidden pieces
  EXPECT_NE(r.out.find("not a legal move: 'z9-z8'"), std::string::npos) << r.out;
  const auto m = testing::run_process({ARBOR_BINARY, "match", "--game", "stratego", "--black",
                                       "greedy", "--white", "random:5", "--games", "2"});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_NE(m.out.find("a (greedy) against b (random:5)"), std::string::npos) << m.out;
}

TEST(StrategoBots, SearchersKeepTheirOwnExplorationUnlessOneIsGiven) {
  // SO-ISMCTS plays with c = 0.4 unless --c-uct (flag or file) says otherwise.
  const auto game = [](std::vector<std::string> extra) {
    std::vector<std::string> args = {ARBOR_BINARY, "play",   "--game",  "stratego",
                                     "--engine",   "ismcts", "--human", "none",
                                     "--playouts", "60",     "--seed",  "3"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = testing::run_process(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;
  };
  const std::string by_default = game({});
  EXPECT_EQ(by_default, game({"--c-uct", "0.4"}));
  EXPECT_NE(by_default, game({"--c-uct", "1.41421"}));
  testing::TempDir dir;
  const std::string file = dir.file("c.toml");
  std::ofstream(file) << "c-uct = 1.41421\n";
  EXPECT_EQ(game({"--config", file}), game({"--c-uct", "1.41421"}));
  // The match's bot specs the same way.
  const auto match = [](const std::string& spec) {
    const auto r =
        testing::run_process({ARBOR_BINARY, "match", "--game", "stratego", "--black", spec,
                              "--white", "pimc", "--games", "2", "--playouts", "60"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out.substr(0, r.out.find("a ("));  // the games, not the spec's name
  };
  EXPECT_EQ(match("ismcts"), match("ismcts:c=0.4"));
  EXPECT_EQ(match("ismcts"), match("ismcts:opponent=blind"));
  const auto zero = testing::run_process({ARBOR_BINARY, "play", "--game", "stratego", "--engine",
                                          "ismcts", "--human", "none", "--c-uct", "0"});
  EXPECT_NE(zero.exit_code, 0);
  EXPECT_NE(zero.err.find("ismcts need --c-uct above 0"), std::string::npos) << zero.err;
}

TEST(StrategoBots, MatchSpecsTakeOptionsAndRefuseBadOnes) {
  const auto ok =
      testing::run_process({ARBOR_BINARY, "match", "--game", "stratego", "--black",
                            "pimc:playouts=60,deals=2,depth=4,rollout=random,c=0.5", "--white",
                            "ismcts:40", "--games", "2", "--setups", "guarded"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("a (pimc:playouts=60,deals=2,depth=4,rollout=random,c=0.5) against b "
                        "(ismcts:40)"),
            std::string::npos)
      << ok.out;
  for (const auto& [spec, message] : std::vector<std::pair<std::string, std::string>>{
           {"pimc:deals=x", "deals must be a positive number"},
           {"pimc:playouts=0", "playouts must be a positive number"},
           {"pimc:rollout=smart", "rollout is captures or random"},
           {"pimc:c=-1", "c must be a positive number"},
           {"ismcts:opponent=all", "opponent is sighted or blind"},
           {"ismcts:stillness=-1", "stillness must be a number >= 0"},
           {"pimc:deals=2,depth", "'depth' is not key=value"},
           {"pimc:foo=1", "no option 'foo'"},
           {"ismcts:12x", "the budget after ':' must be a positive number"}}) {
    const auto bad = testing::run_process({ARBOR_BINARY, "match", "--game", "stratego", "--black",
                                           spec, "--white", "greedy", "--games", "2"});
    EXPECT_NE(bad.exit_code, 0) << spec;
    EXPECT_NE(bad.err.find(message), std::string::npos) << spec << ": " << bad.err;
  }
}

}  // namespace
}  // namespace arbor::cli
