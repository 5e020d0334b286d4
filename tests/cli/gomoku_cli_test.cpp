// The gomoku commands as users and managers run them: `arbor gomocup`
// (and the same binary named pbrain-arbor) through a whole managed game,
// and `arbor match --game gomoku` between two brains.
#include <gtest/gtest.h>
#include <regex>
#include <sstream>
#include <vector>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "games/gomoku/state.h"
#include "gtp/gomocup_client.h"
#include "selfplay/store.h"
#include "tests/support/process.h"

namespace arbor {
namespace {

// The test is the manager and plays White at random near the stones; the
// brain must answer every move legally and in time, and win or draw.
void play_one_game(const std::string& command, std::uint64_t seed) {
  gtp::GomocupClient brain(command);
  ASSERT_EQ(brain.request("START 15", 30), "OK");
  const int turn_ms = 300;
  brain.send("INFO timeout_turn " + std::to_string(turn_ms));
  brain.send("INFO timeout_match 0");
  brain.send("INFO max_memory 83886080");
  brain.send("INFO rule 1");
  gomoku::State s(gomoku::Rules{15, 15, true, 0});
  Rng rng(seed);
  std::string command_line = "BEGIN";
  double slowest = 0;
  while (!s.is_terminal()) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string answer = brain.request(command_line, 30);
    slowest = std::max(
        slowest, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    int x = -1, y = -1;
    ASSERT_EQ(std::sscanf(answer.c_str(), "%d,%d", &x, &y), 2) << answer;
    ASSERT_TRUE(s.is_legal(y * 15 + x)) << answer << "\n" << s.to_string();
    s.apply(y * 15 + x);
    if (s.is_terminal()) break;
    ActionList near;
    s.candidate_actions(near);
    const Action a = near[rng.uniform(static_cast<std::uint32_t>(near.size()))];
    s.apply(a);
    command_line = "TURN " + std::to_string(a % 15) + "," + std::to_string(a / 15);
  }
  EXPECT_NE(s.winner(), 1) << "the brain lost to random moves\n" << s.to_string();
  std::printf("slowest answer %.3f s for a %d ms turn\n", slowest, turn_ms);
#ifdef NDEBUG
  EXPECT_LT(slowest, turn_ms / 1000.0) << "over the turn limit";
#endif
}

TEST(GomokuCli, GomocupBrainPlaysAManagedGame) {
  play_one_game(std::string(ARBOR_BINARY) + " gomocup --seed 3", 3);
}

TEST(GomokuCli, PbrainNameStartsTheBrain) {
  const std::string pbrain =
      (std::filesystem::path(ARBOR_BINARY).parent_path() / "pbrain-arbor").string();
  ASSERT_TRUE(std::filesystem::exists(pbrain));
  const auto r = testing::run_process(
      {pbrain}, "ABOUT\r\nSTART 20\r\nINFO timeout_turn 100\r\nBEGIN\r\nEND\r\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("name=\"Arbor\"", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("OK\n10,10\n"), std::string::npos) << r.out;
}

TEST(GomokuCli, MatchBetweenTwoBrains) {
  const std::string arbor = ARBOR_BINARY;
  const auto r =
      testing::run_process({arbor, "match", "--game", "gomoku", "--games", "2", "--timeout-turn",
                            "100", "--black", arbor + " gomocup --seed {game}", "--white",
                            arbor + " gomocup --engine random --seed {game}"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("a's score 2.0 of 2"), std::string::npos) << r.out;
  // A brain that is not there forfeits, and the match still ends.
  const auto bad = testing::run_process({arbor, "match", "--game", "gomoku", "--games", "1",
                                         "--black", "/nonexistent/pbrain-x", "--white",
                                         arbor + " gomocup --engine random"});
  EXPECT_EQ(bad.exit_code, 0) << bad.err;
  EXPECT_NE(bad.out.find("W+F"), std::string::npos) << bad.out;
}

// From the openings: both brains get the opening's stones by BOARD (White
// moves first after it, Black at its first turn), each opening is played
// from both sides, and the record keeps the three stones.
TEST(GomokuCli, MatchFromTheOpeningsPlaysEachFromBothSides) {
  const std::string arbor = ARBOR_BINARY;
  const auto dir =
      std::filesystem::temp_directory_path() / ("arbor-openings-" + std::to_string(::getpid()));
  const auto r = testing::run_process(
      {arbor, "match", "--game", "gomoku", "--games", "2", "--timeout-turn", "100", "--openings",
       "renju26", "--sgf-dir", dir.string(), "--black", arbor + " gomocup --seed {game}", "--white",
       arbor + " gomocup --engine pure-mcts --playouts 200 --seed {game}"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("a's score 2.0 of 2"), std::string::npos) << r.out;
  std::size_t named = 0;
  for (std::size_t at = r.out.find("opening h8 h9 h10"); at != std::string::npos;
       at = r.out.find("opening h8 h9 h10", at + 1))
    ++named;
  EXPECT_EQ(named, 2u) << r.out;
  for (const char* game : {"game-0001.sgf", "game-0002.sgf"}) {
    std::ifstream in(dir / game);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("];B[hh];W[hg];B[hf];W["), std::string::npos) << text.str();
  }
  std::filesystem::remove_all(dir);
  const auto go = testing::run_process({arbor, "match", "--openings", "renju26", "--black",
                                        "gnugo --mode gtp", "--white", "gnugo --mode gtp"});
  EXPECT_EQ(go.exit_code, 2);
  EXPECT_NE(go.err.find("opening sets are gomoku's"), std::string::npos) << go.err;
}

// A match's games as supervised data (`--store`): every stone an engine
// chose is a sample whose policy is that stone alone and whose value target
// is the outcome for its mover; the opening's stones are moves, not
// samples. The game record is the one the SGF keeps, a forfeit is not
// stored, and the trainer learns from what was stored.
TEST(GomokuCli, MatchStoresTheStonesTheEnginesChoseAsSamples) {
  testing::TempDir dir;
  const std::string arbor = ARBOR_BINARY;
  const std::string db = dir.file("m.sqlite");
  const auto r = testing::run_process({arbor,
                                       "match",
                                       "--game",
                                       "gomoku",
                                       "--size",
                                       "9",
                                       "--games",
                                       "2",
                                       "--timeout-turn",
                                       "100",
                                       "--openings",
                                       "renju26",
                                       "--sgf-dir",
                                       dir.file("sgf"),
                                       "--store",
                                       db,
                                       "--worker",
                                       "pair",
                                       "--black",
                                       arbor + " gomocup --seed {game}",
                                       "--white",
                                       arbor + " gomocup --engine random --seed {game}"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("stored 2 games in " + db), std::string::npos) << r.out;
  auto store = selfplay::open_store(db);
  ASSERT_TRUE(store->run());
  EXPECT_EQ(store->run()->game, "gomoku");
  EXPECT_EQ(store->run()->rules, "size=9 rule=freestyle");
  EXPECT_EQ(store->game_count(selfplay::kExpertSource), 2);
  const auto games = store->games_after(0, 10);
  ASSERT_EQ(games.size(), 2u);
  std::int64_t samples = 0;
  for (std::size_t g = 0; g < games.size(); ++g) {
    const selfplay::GameRecord& game = games[g].second;
    EXPECT_EQ(game.worker, "pair");
    std::ifstream in(dir.file("sgf/game-000" + std::to_string(g + 1) + ".sgf"));
    std::stringstream text;
    text << in.rdbuf();
    std::string sgf_moves;
    gomoku::State s(gomoku::Rules{9, 9, false, 0});
    for (std::size_t i = 0; i < game.moves.size(); ++i) {
      const int a = game.moves[i];
      sgf_moves += std::string(";") + (i % 2 == 0 ? "B" : "W") + "[" +
                   static_cast<char>('a' + a % 9) + static_cast<char>('a' + a / 9) + "]";
      ASSERT_TRUE(s.is_legal(a));
      s.apply(a);
    }
    EXPECT_NE(text.str().find(sgf_moves + ")"), std::string::npos) << text.str();
    ASSERT_TRUE(s.is_terminal());
    ASSERT_GE(s.winner(), 0) << "a full 9x9 board against random play";
    EXPECT_EQ(game.result, s.winner() == 0 ? 1.0f : -1.0f);
    ASSERT_EQ(game.samples.size(), game.moves.size() - 3);
    for (std::size_t i = 0; i < game.samples.size(); ++i) {
      const selfplay::SampleRecord& sample = game.samples[i];
      EXPECT_EQ(sample.ply, static_cast<int>(i) + 3);
      EXPECT_EQ(sample.to_move, sample.ply % 2);
      ASSERT_EQ(sample.policy.size(), 1u);
      EXPECT_EQ(sample.policy[0].first, game.moves[static_cast<std::size_t>(sample.ply)]);
      EXPECT_EQ(sample.policy[0].second, 1.0f);
      EXPECT_EQ(sample.z, sample.to_move == s.winner() ? 1.0f : -1.0f);
    }
    samples += static_cast<std::int64_t>(game.samples.size());
  }
  EXPECT_EQ(store->sample_count(), samples);
  store.reset();

  // A forfeit's result is not the board's: nothing is added.
  const auto bad = testing::run_process({arbor, "match", "--game", "gomoku", "--size", "9",
                                         "--games", "1", "--store", db, "--black",
                                         "/nonexistent/pbrain-x", "--white", arbor + " gomocup"});
  EXPECT_EQ(bad.exit_code, 0) << bad.err;
  EXPECT_NE(bad.out.find("stored 0 games"), std::string::npos) << bad.out;
  // The store is a run of its rules; Go's matches store nothing.
  const auto other =
      testing::run_process({arbor, "match", "--game", "gomoku", "--games", "1", "--store", db,
                            "--black", arbor + " gomocup", "--white", arbor + " gomocup"});
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("is a run of 'gomoku size=9 rule=freestyle'"), std::string::npos)
      << other.err;
  const auto go = testing::run_process({arbor, "match", "--store", db, "--black",
                                        "gnugo --mode gtp", "--white", "gnugo --mode gtp"});
  EXPECT_EQ(go.exit_code, 2);
  EXPECT_NE(go.err.find("only Stratego's and gomoku's matches"), std::string::npos) << go.err;

  // The trainer learns from the stored stones; the run's best net (the
  // first, none being promoted) grows into the threat planes and plays
  // with them.
  const auto train = testing::run_process({arbor, "train", "--game", "gomoku", "--size", "9",
                                           "--db", db, "--steps", "2", "--batch", "8"});
  ASSERT_EQ(train.exit_code, 0) << train.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("m-models/gen-0001.arbnn"))) << train.out;
  const auto wider =
      testing::run_process({arbor, "train", "--game", "gomoku", "--size", "9", "--db", db,
                            "--steps", "2", "--batch", "8", "--features", "threats"});
  ASSERT_EQ(wider.exit_code, 0) << wider.err;
  EXPECT_NE(wider.out.find("input_planes=12 added: generation 0 -> 2"), std::string::npos)
      << wider.out;
  const std::string grown = dir.file("m-models/gen-0003.arbnn");
  ASSERT_TRUE(std::filesystem::exists(grown)) << wider.out;
  const auto duel =
      testing::run_process({arbor, "duel", "--game", "gomoku", "--size", "9", "--games", "2",
                            "--a-engine", "zero", "--a-model", grown, "--a-playouts", "30"});
  EXPECT_EQ(duel.exit_code, 0) << duel.err;
  EXPECT_NE(duel.out.find("a (zero) against b (random)"), std::string::npos) << duel.out;
  const auto unknown =
      testing::run_process({arbor, "train", "--game", "gomoku", "--size", "9", "--db", db,
                            "--steps", "1", "--features", "observation"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("'observation' is not one of stones, threats"), std::string::npos)
      << unknown.err;
}

TEST(GomokuCli, DuelAndPlayKnowGomoku) {
  const auto duel = testing::run_process({ARBOR_BINARY, "duel", "--game", "gomoku", "--size", "9",
                                          "--games", "2", "--a-playouts", "300"});
  ASSERT_EQ(duel.exit_code, 0) << duel.err;
  EXPECT_NE(duel.out.find("a (uct) against b (random): 2.0 of 2"), std::string::npos) << duel.out;
  const auto play = testing::run_process(
      {ARBOR_BINARY, "play", "--game", "gomoku", "--size", "7", "--playouts", "50"},
      "d4\nz9\nquit\n");
  EXPECT_EQ(play.exit_code, 0) << play.err;
  EXPECT_NE(play.out.find("not a legal move: 'z9'"), std::string::npos) << play.out;
  const auto size = testing::run_process({ARBOR_BINARY, "duel", "--game", "go", "--size", "21"});
  EXPECT_EQ(size.exit_code, 2);
  EXPECT_NE(size.err.find("Go boards are"), std::string::npos) << size.err;
}

TEST(GomokuCli, ZeroLoopRunsOnGomoku) {
  testing::TempDir dir;
  const std::string db = dir.file("g.sqlite");
  const auto r = testing::run_process(
      {ARBOR_BINARY,   "loop", "--db",          db,      "--game",         "gomoku",
       "--size",       "6",    "--rule",        "exact", "--iterations",   "1",
       "--games",      "4",    "--visits",      "20",    "--steps",        "3",
       "--gate-games", "2",    "--gate-visits", "10",    "--report-games", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("g-report/strength.svg")));
  // The run remembers its rules.
  const auto other = testing::run_process(
      {ARBOR_BINARY, "train", "--db", db, "--game", "gomoku", "--size", "6", "--steps", "1"});
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("size=6 rule=exact"), std::string::npos) << other.err;
  // The trained generation plays as --engine zero; on another board it is refused.
  const std::string model = dir.file("g-models/gen-0001.arbnn");
  const auto duel =
      testing::run_process({ARBOR_BINARY, "duel", "--game", "gomoku", "--size", "6", "--games", "2",
                            "--a-engine", "zero", "--a-model", model, "--a-playouts", "20"});
  EXPECT_EQ(duel.exit_code, 0) << duel.err;
  EXPECT_NE(duel.out.find("a (zero) against b (random)"), std::string::npos) << duel.out;
  const auto wrong = testing::run_process({ARBOR_BINARY, "duel", "--game", "gomoku", "--size", "7",
                                           "--a-engine", "zero", "--a-model", model});
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_NE(wrong.err.find("the net was trained for 'gomoku 4x6x6 36'"), std::string::npos)
      << wrong.err;
  const auto none = testing::run_process({ARBOR_BINARY, "duel", "--game", "gomoku", "--a-engine",
                                          "zero", "--a-model", dir.file("missing.arbnn")});
  EXPECT_EQ(none.exit_code, 2);

  // The same net as the Gomocup brain: a START on another board gets ERROR
  // and the brain plays on; a missing file stops it before it starts.
  const auto brain = testing::run_process(
      {ARBOR_BINARY, "gomocup", "--engine", "zero", "--model", model, "--playouts", "20"},
      "START 6\nBEGIN\nTURN 0,0\nSTART 7\nBEGIN\nSTART 6\nBEGIN\nEND\n");
  EXPECT_EQ(brain.exit_code, 0) << brain.err;
  const std::regex move(R"(^[0-5],[0-5]$)");
  std::vector<std::string> lines;
  std::istringstream replies(brain.out);
  for (std::string line; std::getline(replies, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 7u) << brain.out;
  EXPECT_EQ(lines[0], "OK");
  EXPECT_TRUE(std::regex_match(lines[1], move)) << lines[1];
  EXPECT_TRUE(std::regex_match(lines[2], move)) << lines[2];
  EXPECT_NE(lines[2], "0,0");
  EXPECT_EQ(lines[3], "OK");
  EXPECT_EQ(lines[4].rfind("ERROR model: ", 0), 0u) << lines[4];
  EXPECT_NE(lines[4].find("trained for 'gomoku 4x6x6 36'"), std::string::npos) << lines[4];
  EXPECT_EQ(lines[5], "OK");
  EXPECT_TRUE(std::regex_match(lines[6], move)) << lines[6];
  const auto no_file = testing::run_process(
      {ARBOR_BINARY, "gomocup", "--engine", "zero", "--model", dir.file("missing.arbnn")},
      "START 6\n");
  EXPECT_EQ(no_file.exit_code, 2);
  EXPECT_NE(no_file.err.find("missing.arbnn"), std::string::npos) << no_file.err;
}

// The net shipped in models/ (tools/gomoku_9x9) loads, plays its board
// and beats uniform random play even on a small search.
TEST(GomokuCli, ShippedNetPlaysItsBoard) {
  const std::string model = std::string(ARBOR_MODELS_DIR) + "/gomoku9-freestyle-zero.arbnn";
  const auto duel =
      testing::run_process({ARBOR_BINARY, "duel", "--game", "gomoku", "--size", "9", "--games", "4",
                            "--a-engine", "zero", "--a-model", model, "--a-playouts", "50"});
  ASSERT_EQ(duel.exit_code, 0) << duel.err;
  EXPECT_NE(duel.out.find("a (zero) against b (random): 4.0 of 4"), std::string::npos) << duel.out;
  const auto brain = testing::run_process(
      {ARBOR_BINARY, "gomocup", "--engine", "zero", "--model", model, "--playouts", "50"},
      "START 9\nBEGIN\nEND\n");
  EXPECT_EQ(brain.exit_code, 0) << brain.err;
  EXPECT_TRUE(std::regex_search(brain.out, std::regex(R"(^OK\n[0-8],[0-8]\n$)"))) << brain.out;
}

// The 15x15 freestyle net in models/ (tools/gomoku_15x15) is the brain's
// default on its board: the default answers as `--engine zero` with it
// does, and not as the threats engine; on another board or rule the
// default is the threats engine, and the net named there is refused with
// its board. On a small search it beats the threats engine from both sides.
TEST(GomokuCli, ShippedFifteenNetIsTheBrainsDefaultOnItsBoard) {
  const std::string model = std::string(ARBOR_MODELS_DIR) + "/gomoku15-freestyle.arbnn";
  ASSERT_TRUE(std::filesystem::exists(model));
  // Black h8 i9 h10 j9, White h9 i8 j8 on 15x15 (the same shape in the
  // corner of 9x9): White to move, nothing forced.
  const auto position = [](int size, const std::string& rule, int shift) {
    std::string text =
        "START " + std::to_string(size) + "\nINFO timeout_turn 5000\n" + rule + "BOARD\n";
    const int stones[7][3] = {{7, 7, 2}, {7, 6, 1}, {8, 6, 2}, {8, 7, 1},
                              {7, 5, 2}, {9, 7, 1}, {9, 6, 2}};
    for (const auto& st : stones)
      text += std::to_string(st[0] - shift) + "," + std::to_string(st[1] - shift) + "," +
              std::to_string(st[2]) + "\n";
    return text + "DONE\nEND\n";
  };
  const auto answer = [&](const std::string& board, std::vector<std::string> args) {
    args.insert(args.begin(), {ARBOR_BINARY, "gomocup", "--playouts", "200", "--seed", "3"});
    const auto r = testing::run_process(args, board);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(std::regex_match(r.out, std::regex(R"(^OK\n[0-9]+,[0-9]+\n$)"))) << r.out;
    return r.out;
  };
  const std::string fifteen = position(15, "", 0);
  const std::string by_default = answer(fifteen, {});
  EXPECT_EQ(by_default, answer(fifteen, {"--engine", "zero", "--model", model}));
  EXPECT_NE(by_default, answer(fifteen, {"--engine", "threats"}));
  for (const std::string& board : {position(9, "", 3), position(15, "INFO rule 1\n", 0)})
    EXPECT_EQ(answer(board, {}), answer(board, {"--engine", "threats"})) << board;

  const auto named = testing::run_process(
      {ARBOR_BINARY, "gomocup", "--engine", "zero", "--model", model, "--playouts", "50"},
      "START 9\nBEGIN\nEND\n");
  EXPECT_EQ(named.exit_code, 0) << named.err;
  EXPECT_NE(named.out.find("ERROR model: "), std::string::npos) << named.out;
  EXPECT_NE(named.out.find("trained for 'gomoku 12x15x15 225'"), std::string::npos) << named.out;

  const auto duel =
      testing::run_process({ARBOR_BINARY, "duel", "--game", "gomoku", "--size", "15", "--games",
                            "2", "--a-engine", "zero", "--a-model", model, "--a-playouts", "100",
                            "--b-engine", "threats", "--b-playouts", "100"});
  ASSERT_EQ(duel.exit_code, 0) << duel.err;
  EXPECT_NE(duel.out.find("a (zero) against b (threats): 2.0 of 2"), std::string::npos) << duel.out;
}

}  // namespace
}  // namespace arbor
