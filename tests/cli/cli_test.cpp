// The `arbor` binary as a user meets it: help, version, errors, configuration.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "tests/support/process.h"

namespace arbor {
namespace {

using testing::run_process;

const std::string kArbor = ARBOR_BINARY;

int count_lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}
std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

TEST(Cli, HelpListsTheSubcommands) {
  const auto r = run_process({kArbor, "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("play"), std::string::npos);
  EXPECT_NE(r.out.find("version"), std::string::npos);
  const auto sub = run_process({kArbor, "play", "--help"});
  EXPECT_EQ(sub.exit_code, 0);
  EXPECT_NE(sub.out.find("--playouts"), std::string::npos);
  // The registries' listing, on the top-level help only.
  EXPECT_NE(r.out.find("\nGames: tictactoe, nim, go, gomoku, stratego\n"), std::string::npos)
      << r.out;
  for (const char* engine : {"uct", "random", "zero", "alphago", "greedy", "pimc", "ismcts"})
    EXPECT_NE(r.out.find(std::string("\n  ") + engine + ": "), std::string::npos) << engine;
  EXPECT_EQ(sub.out.find("Engines (--engine):"), std::string::npos) << sub.out;
}

TEST(Cli, VersionPrintsNumberAndRevision) {
  const auto r = run_process({kArbor, "version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("arbor 0.", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("(git "), std::string::npos);
  EXPECT_EQ(count_lines(r.out), 1);
}

TEST(Cli, UnknownCommandIsAOneLineErrorWithUsageAndExitTwo) {
  const auto r = run_process({kArbor, "nonsense"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(first_line(r.err), "arbor: error: unknown command 'nonsense'");
  EXPECT_NE(r.err.find("Usage:"), std::string::npos);
  EXPECT_TRUE(r.out.empty());
}

TEST(Cli, BadFlagsExitTwo) {
  for (const std::vector<std::string>& argv :
       {std::vector<std::string>{kArbor, "play", "--bogus"},
        std::vector<std::string>{kArbor, "play", "--playouts", "many"},
        std::vector<std::string>{kArbor}}) {
    const auto r = run_process(argv);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("arbor: error: ", 0), 0u) << r.err;
  }
}

TEST(Cli, OutOfRangeValueNamesTheKey) {
  const auto r = run_process({kArbor, "play", "--playouts", "-3"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("playouts: -3 is out of range"), std::string::npos) << r.err;
  const auto never = run_process({kArbor, "play", "--playouts", "0"});
  EXPECT_EQ(never.exit_code, 2);
  EXPECT_NE(never.err.find("playouts and seconds are both 0"), std::string::npos) << never.err;
  const auto timed =
      run_process({kArbor, "play", "--root", "gumbel", "--playouts", "0", "--seconds", "1"}, "");
  EXPECT_EQ(timed.exit_code, 2);
  EXPECT_NE(timed.err.find("root gumbel needs playouts"), std::string::npos) << timed.err;
  const auto c = run_process({kArbor, "play", "--game", "chess"});
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("game: 'chess' is not one of"), std::string::npos) << c.err;
}

TEST(Cli, ConfigFileIsReadCheckedAndOverriddenByFlags) {
  testing::TempDir dir;
  const std::string good = dir.file("good.toml");
  std::ofstream(good) << "playouts = 123\nseed = 9\ngame = \"nim\"\n";
  auto r = run_process({kArbor, "play", "--config", good, "--seed", "4", "--print-config"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("playouts = 123"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("seed = 4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("game = 'nim'"), std::string::npos) << r.out;

  // The printed configuration reads back as the same configuration.
  const std::string printed = dir.file("printed.toml");
  std::ofstream(printed) << r.out;
  const auto again = run_process({kArbor, "play", "--config", printed, "--print-config"});
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, r.out);

  const std::string unknown = dir.file("unknown.toml");
  std::ofstream(unknown) << "playouts = 5\nplayots = 6\n";
  r = run_process({kArbor, "play", "--config", unknown});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown key 'playots'"), std::string::npos) << r.err;

  const std::string range = dir.file("range.toml");
  std::ofstream(range) << "playouts = -5\n";
  r = run_process({kArbor, "play", "--config", range});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("playouts: -5 is out of range"), std::string::npos) << r.err;

  const std::string typed = dir.file("typed.toml");
  std::ofstream(typed) << "playouts = \"lots\"\n";
  r = run_process({kArbor, "play", "--config", typed});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'playouts' must be an integer"), std::string::npos) << r.err;

  const std::string broken = dir.file("broken.toml");
  std::ofstream(broken) << "playouts = = 3\n";
  r = run_process({kArbor, "play", "--config", broken});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("broken.toml:1:"), std::string::npos) << r.err;
}

TEST(Cli, PlayIsAPlayableGame) {
  // The human (X) plays the centre, tries an occupied cell and a junk word,
  // then leaves; the engine answered in between.
  const auto r = run_process({kArbor, "play", "--playouts", "2000"}, "b2\nb2\nxyz\nquit\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("arbor (O) plays"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not a legal move: 'b2'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not a legal move: 'xyz'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bye"), std::string::npos);
}

TEST(Cli, EngineAgainstItselfDrawsTicTacToe) {
  const auto r = run_process({kArbor, "play", "--human", "none", "--playouts", "20000"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("draw"), std::string::npos) << r.out;
}

TEST(Cli, UctBeatsRandomGoInADuel) {
  // The CI-sized version of the 20-game acceptance match (see the note).
  const auto r = run_process(
      {kArbor, "duel", "--game", "go", "--size", "9", "--games", "2", "--a-playouts", "300"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2.0 of 2"), std::string::npos) << r.out;
}

TEST(Cli, PlaysGoInTheTerminal) {
  const auto r = run_process(
      {kArbor, "play", "--game", "go", "--size", "9", "--playouts", "200", "--human", "second"},
      "E5\nZ9\npass\nquit\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("arbor (Black) plays"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not a legal move: 'Z9'"), std::string::npos) << r.out;
}

TEST(Cli, NnWritesInspectsAndEvaluatesWeightFiles) {
  testing::TempDir dir;
  const std::string net = dir.file("net.arbnn");
  const auto init = run_process({kArbor, "nn", "init", "--out", net, "--preset", "tiny", "--planes",
                                 "3", "--size", "5", "--tag", "test 5x5", "--seed", "4"});
  ASSERT_EQ(init.exit_code, 0) << init.err;
  EXPECT_NE(init.out.find("4x32 on 3x5x5 -> 26 actions"), std::string::npos) << init.out;
  const auto info = run_process({kArbor, "nn", "info", net});
  EXPECT_EQ(info.exit_code, 0);
  EXPECT_NE(info.out.find("tag: test 5x5"), std::string::npos) << info.out;
  // Two positions of 3 x 5 x 5 zeros: 26 logits and a value each.
  const std::string in = dir.file("in.bin"), out = dir.file("out.bin");
  std::ofstream(in, std::ios::binary) << std::string(2 * 75 * 4, '\0');
  const auto eval =
      run_process({kArbor, "nn", "eval", "--model", net, "--inputs", in, "--out", out});
  EXPECT_EQ(eval.exit_code, 0) << eval.err;
  std::ifstream result(out, std::ios::binary | std::ios::ate);
  EXPECT_EQ(static_cast<long>(result.tellg()), 2 * 27 * 4);
  // A damaged file is an error message, not a crash.
  {
    std::fstream f(net, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(100);
    f.put('\x55');
  }
  const auto bad = run_process({kArbor, "nn", "info", net});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("checksum mismatch"), std::string::npos) << bad.err;
  const auto odd = run_process(
      {kArbor, "nn", "eval", "--model", dir.file("missing.arbnn"), "--inputs", in, "--out", out});
  EXPECT_EQ(odd.exit_code, 1);
  EXPECT_NE(odd.err.find("cannot open"), std::string::npos) << odd.err;
}

TEST(Cli, BenchPrintsASignature) {
  const auto r = run_process({kArbor, "bench"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\nsignature: "), std::string::npos) << r.out;
  const auto again = run_process({kArbor, "bench"});
  EXPECT_EQ(r.out.substr(r.out.find("signature")), again.out.substr(again.out.find("signature")));
}

TEST(Cli, GtpPlaysAndAnalysesWithTheRealEngine) {
  const auto r = run_process(
      {kArbor, "gtp", "--engine", "uct", "--playouts", "500"},
      "boardsize 9\nclear_board\n1 genmove b\n2 lz-analyze w 10\n\n3 play w zz\nquit\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("=1 "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("=2\ninfo move "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("?3 invalid vertex\n\n"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("[warn]"), std::string::npos) << "logs belong on stderr";
}

// Without --engine, `arbor gtp` plays the shipped 9x9 net (the file
// go9-zero.arbnn of $ARBOR_MODELS_DIR), or the one --model names, on 9x9 and
// UCT on other sizes; with no such file, UCT everywhere. Each move is checked against the engine
// named outright with the same settings (one thread, a fixed seed: the same move).
TEST(Cli, GtpPlaysTheShippedNetOn9x9ByDefault) {
  testing::TempDir dir;
  const std::string net = dir.file("go9-zero.arbnn");
  std::filesystem::copy_file(std::string(ARBOR_MODELS_DIR) + "/go9-alphago-sl-policy.arbnn", net);
  // The first move on an empty board of `size`, and what was said on stderr.
  const auto first_move = [&](const std::string& models, int size,
                              std::vector<std::string> engine) {
    std::vector<std::string> argv{"/usr/bin/env", "ARBOR_MODELS_DIR=" + models,
                                  kArbor,         "gtp",
                                  "--playouts",   "40",
                                  "--seed",       "3"};
    argv.insert(argv.end(), engine.begin(), engine.end());
    const auto r = run_process(argv, "boardsize " + std::to_string(size) + "\ngenmove b\nquit\n");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const std::size_t at = r.out.find("\n\n= ");
    EXPECT_NE(at, std::string::npos) << r.out;
    return std::make_pair(
        at == std::string::npos ? "" : r.out.substr(at + 4, r.out.find('\n', at + 4) - at - 4),
        r.err);
  };
  const auto nine = first_move(dir.path(), 9, {});
  EXPECT_NE(nine.second.find("Arbor-Zero with " + net + " on 9x9"), std::string::npos)
      << nine.second;
  EXPECT_EQ(nine.first, first_move(dir.path(), 9, {"--engine", "zero", "--model", net}).first);
  const std::string uct9 = first_move(dir.path(), 9, {"--engine", "uct"}).first;
  EXPECT_NE(nine.first, uct9) << "the check cannot tell the engines apart";
  EXPECT_EQ(first_move(dir.path(), 7, {}).first,
            first_move(dir.path(), 7, {"--engine", "uct"}).first);

  const auto without_net = first_move(dir.file("none"), 9, {});
  EXPECT_EQ(without_net.second.find("Arbor-Zero"), std::string::npos) << without_net.second;
  EXPECT_EQ(without_net.first, uct9);

  // --model without --engine: that net, not the shipped one.
  const std::string other = dir.file("other.arbnn");
  std::filesystem::copy_file(std::string(ARBOR_MODELS_DIR) + "/go9-alphago-rl-policy.arbnn", other);
  const auto chosen = first_move(dir.path(), 9, {"--model", other});
  EXPECT_NE(chosen.second.find("Arbor-Zero with " + other + " on 9x9"), std::string::npos)
      << chosen.second;
  EXPECT_EQ(chosen.first, first_move(dir.path(), 9, {"--engine", "zero", "--model", other}).first);
}

// The search's knobs have one spelling everywhere a search runs, and the
// resolved values print with --print-config.
TEST(Cli, EverySubcommandThatSearchesTakesTheSameSearchFlags) {
  const std::vector<std::pair<std::string, std::string>> commands{
      {"play", ""},     {"gtp", ""},  {"gomocup", ""}, {"duel", "a-"}, {"duel", "b-"},
      {"selfplay", ""}, {"loop", ""}, {"gate", ""},    {"report", ""}};
  const std::vector<std::pair<std::string, std::string>> knobs{
      {"c-puct", "2.5"},          {"fpu", "loss"},
      {"fpu-reduction", "0.125"}, {"dirichlet-epsilon", "0.375"},
      {"dirichlet-alpha", "0.5"}, {"expand-visits", "3"},
      {"max-memory-mb", "77"},    {"root", "gumbel"},
      {"gumbel-actions", "8"}};
  for (const auto& [command, prefix] : commands) {
    std::vector<std::string> argv{kArbor, command, "--print-config"};
    const bool no_noise = command == "gate" || command == "report";  // no noise in these games
    if (command == "selfplay" || command == "loop" || no_noise)
      argv.insert(argv.end(), {"--db", "x.sqlite"});
    for (const auto& [key, value] : knobs) {
      if (no_noise && key.rfind("dirichlet", 0) == 0) continue;
      argv.insert(argv.end(), {"--" + prefix + key, value});
    }
    const auto r = run_process(argv);
    ASSERT_EQ(r.exit_code, 0) << command << ": " << r.err;
    for (const auto& [key, value] : knobs) {
      if (no_noise && key.rfind("dirichlet", 0) == 0) continue;
      const bool text = key == "fpu" || key == "root";
      const std::string line = prefix + key + " = " + (text ? "'" + value + "'" : value) + "\n";
      EXPECT_NE(r.out.find(line), std::string::npos) << command << " lacks " << line << r.out;
    }
  }
}

// The knobs reach Arbor-Zero's search at the GTP board: with one thread and
// a fixed seed the same settings give the same search, and another c_puct
// or first-play urgency another (the stderr line gives the chosen move's
// visits and win rate).
TEST(Cli, GtpSearchFlagsReachTheSearch) {
  const auto chosen = [](std::vector<std::string> extra) {
    std::vector<std::string> argv{kArbor, "gtp",    "--engine", "zero",      "--playouts",
                                  "300",  "--seed", "3",        "--threads", "1"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const auto r = run_process(argv, "boardsize 9\ngenmove b\nquit\n");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const std::size_t at = r.err.find("arbor gtp: 300 visits in ");
    EXPECT_NE(at, std::string::npos) << r.err;
    return at == std::string::npos
               ? std::string()
               : r.err.substr(r.err.find("); ", at), r.err.find("; ", r.err.find("); ", at) + 3));
  };
  const std::string base = chosen({});
  EXPECT_NE(base.find(" visits, win rate "), std::string::npos) << base;
  EXPECT_EQ(base, chosen({"--c-puct", "1.5"}));
  EXPECT_NE(base, chosen({"--c-puct", "0.05"}));
  EXPECT_NE(base, chosen({"--fpu", "loss"}));
  const std::string gumbel = chosen({"--root", "gumbel"});
  EXPECT_NE(base, gumbel);
  EXPECT_EQ(gumbel, chosen({"--root", "gumbel", "--gumbel-actions", "16"}));
  EXPECT_NE(gumbel, chosen({"--root", "gumbel", "--gumbel-actions", "4"}));
}

// --engine zero and --engine alphago without their weight files play the
// nets shipped in models/ on 9x9, at the GTP board and in duel.
TEST(Cli, EnginesWithoutTheirNetsPlayTheShipped9x9Ones) {
  const auto r =
      run_process({kArbor, "gtp", "--engine", "alphago", "--playouts", "30", "--threads", "1"},
                  "boardsize 9\ngenmove b\nboardsize 7\nquit\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\n\n= "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n\n? unacceptable size"), std::string::npos) << r.out;  // 9x9 only
  const auto duel = run_process({kArbor, "duel", "--games", "1", "--a-engine", "alphago",
                                 "--a-playouts", "20", "--b-engine", "zero", "--b-playouts", "20"});
  ASSERT_EQ(duel.exit_code, 0) << duel.err;
  EXPECT_NE(duel.out.find("a (alphago) against b (zero): "), std::string::npos) << duel.out;
  // A board the shipped nets were not trained for still needs a net named.
  const auto seven = run_process({kArbor, "duel", "--games", "1", "--size", "7", "--a-engine",
                                  "alphago", "--a-playouts", "20"});
  EXPECT_NE(seven.exit_code, 0);
  EXPECT_NE(seven.err.find("needs the SL policy net"), std::string::npos) << seven.err;
}

// After the opponent's pass, a pass of ours ends the game, and the search
// must see that end as it is scored (area, as the board stands). 5x5, komi
// 0.5, White's wall on C, Black's on D: White's area is 15 points to 10
// and White ends it by passing; a black stone on A1 makes all of White's
// side neutral (B+5.5 on the board), and White plays on to take it.
TEST(Cli, GtpPassesAfterAPassOnlyWhenTheBoardCountWins) {
  const auto reply = [](const std::string& extra) {
    std::string in = "boardsize 5\nclear_board\nkomi 0.5\n";
    for (const char* p : {"C1", "C2", "C3", "C4", "C5"}) in += std::string("play w ") + p + "\n";
    for (const char* p : {"D1", "D2", "D3", "D4", "D5"}) in += std::string("play b ") + p + "\n";
    in += extra + "play b pass\ngenmove w\nquit\n";
    const auto r = run_process(
        {kArbor, "gtp", "--engine", "uct", "--playouts", "3000", "--threads", "1", "--seed", "1"},
        in);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const std::size_t at = r.out.rfind("= ");
    return at == std::string::npos ? std::string()
                                   : r.out.substr(at + 2, r.out.find('\n', at) - at - 2);
  };
  EXPECT_EQ(reply(""), "pass");
  const std::string behind = reply("play b A1\n");
  EXPECT_FALSE(behind.empty());
  EXPECT_NE(behind, "pass");
}

TEST(Cli, MatchAgainstGnuGoIsPlayedScoredAndRecorded) {
  testing::TempDir dir;
  const auto r =
      run_process({kArbor, "match", "--black", kArbor + " gtp --engine uct --playouts 200",
                   "--white", "/usr/games/gnugo --mode gtp --level 1", "--games", "1", "--size",
                   "9", "--sgf-dir", dir.file("sgf"), "--db", dir.file("results.sqlite")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("game 1/1: a is Black; "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Elo difference"), std::string::npos) << r.out;
  std::ifstream sgf(dir.file("sgf") + "/game-0001.sgf");
  ASSERT_TRUE(sgf) << "no SGF written";
  std::ostringstream text;
  text << sgf.rdbuf();
  EXPECT_NE(text.str().find("PW[GNU Go]"), std::string::npos) << text.str();
  const auto rows = run_process({"/usr/bin/sqlite3", dir.file("results.sqlite"),
                                 "select count(*), min(moves) > 0 from match_games"});
  EXPECT_EQ(rows.out, "1|1\n") << rows.err;
}

// A GTP engine that answers everything at once but thinks 1.3 s over every
// genmove, whatever its clock says.
const std::string kSlowEngine =
    "bash -c 'while read -r cmd rest; do case $cmd in genmove) sleep 1.3; printf \"= "
    "pass\\n\\n\";; "
    "quit) printf \"=\\n\\n\"; exit;; name) printf \"= slow\\n\\n\";; *) printf \"=\\n\\n\";; "
    "esac; done'";

TEST(Cli, MatchKeepsBothClocksAndAFlagFallLosesTheGame) {
  // No main time, one second a move (Canadian, one stone a period; Japanese,
  // one period): the slow engine's first genmove is over.
  for (const std::vector<std::string>& clock :
       {std::vector<std::string>{"--byo-yomi-time", "1", "--byo-yomi-stones", "1"},
        std::vector<std::string>{"--byo-yomi-time", "1", "--byo-yomi-periods", "1"}}) {
    std::vector<std::string> argv = {
        kArbor,    "match", "--black", kSlowEngine, "--white", kArbor + " gtp --engine random",
        "--games", "1",     "--size",  "5"};
    argv.insert(argv.end(), clock.begin(), clock.end());
    const auto r = run_process(argv);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("W+T in 0 moves (Black lost on time"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("lost on time: a 1, b 0"), std::string::npos) << r.out;
  }
}

TEST(Cli, ArborPlaysAWholeGameOnTheClockWithoutLosingOnTime) {
  // Searches limited by the clock (a playout cap out of reach): 2 s of main time,
  // then 1 s for every 5 stones, kept by the match from time_left to flag.
  const std::string arbor = kArbor + " gtp --engine uct --playouts 10000000 --resign-winrate 0";
  const auto r =
      run_process({kArbor, "match", "--black", arbor, "--white", arbor, "--games", "1", "--size",
                   "5", "--main-time", "2", "--byo-yomi-time", "1", "--byo-yomi-stones", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("lost on time: a 0, b 0"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("lost on time ("), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("scored by area"), std::string::npos) << r.out;  // played to the end
}

TEST(Cli, MatchGamesCountedOnTheBoardAreDecidedByTheScorerAndCrossChecked) {
  const auto match = [](const std::string& scorer) {
    // Seeded and never resigning: the same game, counted on the board, every time.
    return run_process({kArbor, "match", "--black",
                        kArbor + " gtp --engine uct --playouts 200 --resign-winrate 0", "--white",
                        "/usr/games/gnugo --mode gtp --level 1 --seed 1", "--games", "1", "--size",
                        "9", "--scorer", scorer});
  };
  // GNU Go counting by area (its Chinese rules) sees what Arbor's count sees.
  auto r = match("/usr/games/gnugo --mode gtp --chinese-rules");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("two passes, scored by area; the scorer agrees with Arbor's count"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("scorer: 0 of 1 counted games scored against Arbor's own count"),
            std::string::npos)
      << r.out;
  // A scorer that gives every game to Black (here a, who lost on the board)
  // decides the game, and the disagreement is reported.
  const std::string for_black =
      "while read l; do case $l in final_score*) printf '= B+100\\n\\n';; *) printf '=\\n\\n';; "
      "esac; done";
  r = match(for_black);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("game 1/1: a is Black; B+100 in"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the scorer's count, against Arbor's W+"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("a wins; a 1.0 of 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("scorer: 1 of 1 counted games"), std::string::npos) << r.out;
  // A scorer that dies leaves Arbor's count standing.
  r = match("exit 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("the scorer failed, Arbor's count"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("b wins"), std::string::npos) << r.out;
  // Gomoku has no count to check.
  r = run_process(
      {kArbor, "match", "--game", "gomoku", "--black", "x", "--white", "y", "--scorer", "gnugo"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("scorer: only Go games"), std::string::npos) << r.err;
}

TEST(Cli, MatchWithAResultsFileItCannotUseIsAClearErrorAndTouchesNothing) {
  testing::TempDir dir;
  const std::string text = "these are someone's notes, not a database\n";
  std::ofstream(dir.file("notes.txt")) << text;
  const std::string engine = kArbor + " gtp --engine uct --playouts 10";
  for (const auto& [db, says] :
       {std::pair{dir.file("notes.txt"), std::string("file is not a database")},
        std::pair{dir.file("missing/results.sqlite"), std::string("cannot open the database")}}) {
    const auto r = run_process({kArbor, "match", "--black", engine, "--white", engine, "--games",
                                "1", "--size", "5", "--db", db});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("arbor match: error: db: " + db), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("game 1/1"), std::string::npos) << "played without a results file";
  }
  std::ifstream in(dir.file("notes.txt"));
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), text);
}

TEST(Cli, MatchEnginesThatFailLoseTheirGamesAndTheMatchGoesOn) {
  const std::string arbor = kArbor + " gtp --engine uct --playouts 50";
  // Answers "= A1" to everything: its second move is illegal.
  const std::string parrot = "while read l; do printf '= A1\\n\\n'; done";
  auto r = run_process(
      {kArbor, "match", "--black", parrot, "--white", arbor, "--games", "2", "--size", "9"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("B+F in"), std::string::npos)
      << r.out;  // game 2: the parrot is White and forfeits
  EXPECT_NE(r.out.find("played an illegal move 'A1'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("a's score 0.0 of 2"), std::string::npos) << r.out;
  // Dies at once, and hangs: both forfeit.
  r = run_process({kArbor, "match", "--black", "exit 3", "--white", arbor, "--games", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("W+F"), std::string::npos) << r.out;
  r = run_process({kArbor, "match", "--black", "sleep 30", "--white", arbor, "--games", "1",
                   "--move-timeout", "0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("no answer within"), std::string::npos) << r.out;
}

TEST(Cli, AResumedMatchPlaysTheGamesTheWholeSeriesWouldHave) {
  testing::TempDir dir;
  const auto series = [&](const std::string& out, const std::string& games,
                          const std::string& first) {
    return run_process({kArbor, "match", "--black", kArbor + " gtp --playouts 60 --seed {game}",
                        "--white", kArbor + " gtp --playouts 20 --seed {game}", "--size", "7",
                        "--games", games, "--first-game", first, "--sgf-dir", dir.file(out)});
  };
  const auto whole = series("whole", "3", "1");
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const auto rest = series("rest", "2", "2");
  ASSERT_EQ(rest.exit_code, 0) << rest.err;
  EXPECT_NE(rest.out.find("game 2/3: a is White"), std::string::npos) << rest.out;
  EXPECT_NE(rest.out.find("game 3/3: a is Black"), std::string::npos) << rest.out;
  const auto text = [](const std::string& path) {
    std::ifstream in(path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  };
  EXPECT_FALSE(std::ifstream(dir.file("rest") + "/game-0001.sgf")) << "game 1 was not asked for";
  for (const char* name : {"/game-0002.sgf", "/game-0003.sgf"}) {
    const std::string a = text(dir.file("whole") + name), b = text(dir.file("rest") + name);
    EXPECT_FALSE(a.empty()) << name;
    EXPECT_EQ(a, b) << name;
  }
  const auto stratego = run_process({kArbor, "match", "--game", "stratego", "--black", "random",
                                     "--white", "greedy", "--first-game", "3"});
  EXPECT_EQ(stratego.exit_code, 2);
  EXPECT_NE(stratego.err.find("first-game"), std::string::npos) << stratego.err;
}

TEST(Cli, MatchStopsWhenTheSprtDecides) {
  const auto r = run_process({kArbor, "match", "--black",
                              kArbor + " gtp --engine uct --playouts 400 --seed {game}", "--white",
                              kArbor + " gtp --engine uct --playouts 10 --seed {game}", "--games",
                              "40", "--sprt", "0,200"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("SPRT: H1 (a is at least elo1 better) accepted after"), std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("game 40/40"), std::string::npos) << r.out;
  const auto bad =
      run_process({kArbor, "match", "--black", "x", "--white", "y", "--sprt", "200,0"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("sprt: elo1 must be greater than elo0"), std::string::npos) << bad.err;
}

TEST(Cli, GtpKeepsPlayingAfterTwoPasses) {
  // Regression: a genmove after two passes (a match's dead-stone cleanup)
  // used to abort on tree reuse through a finished game.
  const auto r =
      run_process({kArbor, "gtp", "--playouts", "300"},
                  "1 genmove b\nplay w pass\nplay b pass\nplay w pass\n2 genmove b\nplay w D4\n"
                  "3 genmove b\nplay w pass\n4 genmove b\nplay w pass\n5 genmove b\nquit\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (int id = 1; id <= 5; ++id) {
    // Appending (not "=" + ...): GCC 12 warns falsely on operator+ here.
    const std::string reply = std::string("=").append(std::to_string(id)).append(" ");
    EXPECT_NE(r.out.find(reply), std::string::npos) << id << "\n" << r.out;
  }
}

TEST(Cli, EndOfInputEndsTheGameCleanly) {
  const auto r = run_process({kArbor, "play"}, "");
  EXPECT_EQ(r.exit_code, 0);
}

}  // namespace
}  // namespace arbor
