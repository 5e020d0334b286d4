// The AlphaGo pipeline's supervised steps as a user runs them on 5x5: GNU Go
// plays itself into the store, the games come back in through import-sgf,
// and the SL policy net predicts the expert's held-out moves far better than
// a uniform choice among the legal moves.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "games/go/state.h"
#include "selfplay/sqlite.h"
#include "selfplay/store.h"
#include "selfplay/trainer.h"
#include "tests/support/process.h"

namespace arbor {
namespace {

const char* const kGnuGo = "/usr/games/gnugo";

// The sanitizer build runs the same steps on a sliver of the budget (its
// net steps and raw-policy games are about forty times slower) and leaves
// the nets' learning figures (SL accuracy, RL over SL, value net over the
// mean) to the Release build.
struct Budget {
  bool figures;
  std::string sl_steps, rl_iterations, rl_games, rl_eval_games, value_games, value_steps, playouts;
};
#ifdef NDEBUG
const Budget kBudget{true, "300", "40", "16", "200", "4000", "400", "100"};
#else
const Budget kBudget{false, "40", "4", "8", "20", "200", "20", "20"};
#endif

TEST(AlphaGoCli, ExpertGamesImportSgfAndTheSlPolicy) {
  if (!std::filesystem::exists(kGnuGo)) GTEST_SKIP() << "GNU Go is not installed";
  testing::TempDir dir;
  const std::string db = dir.file("run.sqlite"), sgf = dir.file("sgf");
  const std::string engine = std::string(kGnuGo) + " --mode gtp --level {level} --seed {game}";
  const auto played = testing::run_process({ARBOR_BINARY, "expert-games", "--db", db, "--size", "5",
                                            "--games", "60", "--levels", "1,2", "--random-moves",
                                            "2", "--engine", engine, "--sgf-dir", sgf});
  ASSERT_EQ(played.exit_code, 0) << played.err;
  int distinct_games = 0;
  {
    auto store = selfplay::open_store(db, false);
    EXPECT_EQ(store->game_count(selfplay::kExpertSource), 60);
    // Every sample is an expert move: one legal move with all the weight,
    // z the game's result from the mover's side; the two random opening
    // moves are not samples.
    selfplay::Database raw(db, false);
    selfplay::Statement lengths(raw.handle(), "SELECT sum(length - 2), sum(samples) FROM games");
    ASSERT_TRUE(lengths.step());
    EXPECT_EQ(lengths.integer(0), lengths.integer(1));
    // Short 5x5 games repeat now and then; import-sgf stores each once.
    selfplay::Statement distinct(raw.handle(), "SELECT count(DISTINCT moves) FROM games");
    ASSERT_TRUE(distinct.step());
    distinct_games = static_cast<int>(distinct.integer(0));
    const auto ids = store->sample_ids(selfplay::kExpertSource, selfplay::Split::kAll);
    EXPECT_EQ(static_cast<std::int64_t>(ids.size()), lengths.integer(1));
    for (const auto& s : store->samples_by_id(ids)) {
      ASSERT_EQ(s.policy.size(), 1u);
      EXPECT_EQ(s.policy[0].second, 1.0f);
      EXPECT_GE(s.moves.size(), 2u);
      const go::State at = selfplay::replay(go::State{5}, s.moves);
      EXPECT_TRUE(at.is_legal(static_cast<Action>(s.policy[0].first)));
      EXPECT_TRUE(s.z == 1.0f || s.z == -1.0f || s.z == 0.0f);
    }
  }
  // Resumed: the next games get the next seeds.
  const auto more = testing::run_process({ARBOR_BINARY, "expert-games", "--db", db, "--size", "5",
                                          "--games", "2", "--levels", "1", "--engine", engine});
  ASSERT_EQ(more.exit_code, 0) << more.err;
  EXPECT_NE(more.out.find("expert game 62:"), std::string::npos) << more.out;
  EXPECT_EQ(selfplay::open_store(db, false)->game_count(selfplay::kExpertSource), 62);

  // The SGF copies import once; a broken file, an illegal move and a 9x9
  // game are reported.
  std::ofstream(sgf + "/broken.sgf") << "(;GM[1]SZ[5];B[cc";
  std::ofstream(sgf + "/illegal.sgf") << "(;GM[1]SZ[5];B[cc];W[cc])";
  std::ofstream(sgf + "/nine.sgf") << "(;GM[1]SZ[9];B[ee];W[cc])";
  const std::string imported = dir.file("imported.sqlite");
  const auto first = testing::run_process(
      {ARBOR_BINARY, "import-sgf", "--db", imported, "--size", "5", "--path", sgf});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_GT(distinct_games, 40);
  EXPECT_NE(
      first.out.find(std::to_string(distinct_games) + " games imported from 63 files; skipped " +
                     std::to_string(60 - distinct_games) + " already stored"),
      std::string::npos)
      << first.out;
  EXPECT_NE(first.out.find("1 of another size"), std::string::npos) << first.out;
  EXPECT_NE(first.out.find("2 unreadable"), std::string::npos) << first.out;
  EXPECT_NE(first.err.find("broken.sgf"), std::string::npos) << first.err;
  EXPECT_NE(first.err.find("illegal.sgf: SGF error at byte 20: move 2 is illegal"),
            std::string::npos)
      << first.err;
  const auto again = testing::run_process(
      {ARBOR_BINARY, "import-sgf", "--db", imported, "--size", "5", "--path", sgf});
  EXPECT_NE(again.out.find("0 games imported"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("skipped 60 already stored"), std::string::npos) << again.out;

  // The SL policy: top-1 on the held-out games (every tenth) far above
  // uniform's.
  const auto sl = testing::run_process(
      {ARBOR_BINARY, "sl-train", "--db", db, "--size", "5", "--preset", "tiny", "--steps",
       kBudget.sl_steps, "--batch", "64", "--optimizer", "adam", "--lr", "0.002", "--seed", "2"});
  ASSERT_EQ(sl.exit_code, 0) << sl.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      sl.out, m, std::regex(R"(held-out top-1 ([0-9.]+)% against uniform's ([0-9.]+)%)")))
      << sl.out;
  const double top1 = std::stod(m[1]), uniform = std::stod(m[2]);
  if (kBudget.figures) {
    EXPECT_GT(top1, 40.0) << sl.out;
    EXPECT_GT(top1, 5 * uniform) << sl.out;
  }

  // The fast rollout policy: a linear softmax over local features, also far
  // above uniform, its file recorded under its own role.
  const auto rollout = testing::run_process(
      {ARBOR_BINARY, "rollout-train", "--db", db, "--size", "5", "--epochs", "3", "--seed", "2"});
  ASSERT_EQ(rollout.exit_code, 0) << rollout.err;
  ASSERT_TRUE(std::regex_search(
      rollout.out, m, std::regex(R"(held-out top-1 ([0-9.]+)% against uniform's ([0-9.]+)%)")))
      << rollout.out;
  EXPECT_GT(std::stod(m[1]), 30.0) << rollout.out;
  EXPECT_GT(std::stod(m[1]), 5 * std::stod(m[2])) << rollout.out;
  EXPECT_NE(rollout.out.find(" us a move"), std::string::npos) << rollout.out;

  // The RL policy: REINFORCE against its earlier selves beats the SL
  // policy it started from.
  const auto rl = testing::run_process({ARBOR_BINARY, "rl-policy", "--db", db, "--size", "5",
                                        "--iterations", kBudget.rl_iterations, "--games",
                                        kBudget.rl_games, "--lr", "0.01", "--save-every", "20",
                                        "--eval-games", kBudget.rl_eval_games, "--seed", "3"});
  ASSERT_EQ(rl.exit_code, 0) << rl.err;
  ASSERT_TRUE(std::regex_search(rl.out, m,
                                std::regex("against the SL policy ([0-9.]+)% of " +
                                           kBudget.rl_eval_games + R"( games \[([0-9.]+)%)")))
      << rl.out;
  if (kBudget.figures) {
    EXPECT_GT(std::stod(m[2]), 50.0) << rl.out;  // the interval's low end
  }

  // The value net: one position per game of SL, one random move, then RL;
  // its held-out error below that of always predicting the mean.
  const auto vg = testing::run_process(
      {ARBOR_BINARY, "value-games", "--db", db, "--size", "5", "--games", kBudget.value_games});
  ASSERT_EQ(vg.exit_code, 0) << vg.err;
  const auto vt =
      testing::run_process({ARBOR_BINARY, "value-train", "--db", db, "--size", "5", "--preset",
                            "tiny", "--steps", kBudget.value_steps, "--batch", "64", "--optimizer",
                            "adam", "--lr", "0.002", "--seed", "2"});
  ASSERT_EQ(vt.exit_code, 0) << vt.err;
  ASSERT_TRUE(std::regex_search(
      vt.out, m, std::regex(R"(held-out MSE ([0-9.]+) against ([0-9.]+) for the training mean)")))
      << vt.out;
  if (kBudget.figures) {
    EXPECT_LT(std::stod(m[1]), std::stod(m[2])) << vt.out;
  }
  // The rollout-only estimate, by the rollout policy the store holds: a
  // mean squared error of results in [-1, 1] lies in [0, 4], and 0 would
  // mean 32 rollouts foretold every held-out result exactly. The sign is
  // read too, so that a negative figure fails rather than missing the match.
  ASSERT_TRUE(std::regex_search(
      vt.out, m,
      std::regex(R"((-?[0-9.]+) for the mean of 32 rollouts of the fast rollout policy)")))
      << vt.out;
  EXPECT_GT(std::stod(m[1]), 0.0);
  EXPECT_LE(std::stod(m[1]), 4.0);

  auto store = selfplay::open_store(db, false);
  EXPECT_EQ(store->models("rl-policy").size(), kBudget.figures ? 2u : 1u);
  EXPECT_EQ(store->models("value").size(), 1u);
  EXPECT_EQ(store->game_count(selfplay::kValueSource), std::stoi(kBudget.value_games));
  ASSERT_EQ(store->models("rollout").size(), 1u);

  // AlphaGo-style search at the board: rollout-only (lambda 1), and mixed
  // with the value net.
  const std::string sl_net = store->models("sl-policy")[0].path;
  const std::string value_net = store->models("value")[0].path;
  const std::string rollout_policy = store->models("rollout")[0].path;
  for (const std::string lambda : {"1", "0.5"}) {
    const auto duel = testing::run_process({ARBOR_BINARY,
                                            "duel",
                                            "--game",
                                            "go",
                                            "--size",
                                            "5",
                                            "--games",
                                            "2",
                                            "--a-engine",
                                            "alphago",
                                            "--a-model",
                                            sl_net,
                                            "--a-value-model",
                                            value_net,
                                            "--a-rollout-model",
                                            rollout_policy,
                                            "--a-lambda",
                                            lambda,
                                            "--a-playouts",
                                            kBudget.playouts,
                                            "--b-engine",
                                            "random"});
    EXPECT_EQ(duel.exit_code, 0) << duel.err;
    EXPECT_NE(duel.out.find("a (alphago) against b (random)"), std::string::npos) << duel.out;
  }
  // Through GTP (and so `arbor match`): the nets' board size only.
  const auto gtp = testing::run_process(
      {ARBOR_BINARY, "gtp", "--engine", "alphago", "--model", sl_net, "--rollout-model",
       rollout_policy, "--lambda", "1", "--playouts", kBudget.playouts},
      "genmove b\nboardsize 9\nboardsize 5\nplay w c3\ngenmove b\nquit\n");
  EXPECT_EQ(gtp.exit_code, 0) << gtp.err;
  EXPECT_TRUE(std::regex_search(
      gtp.out,
      std::regex(
          R"(^= [A-E][1-5]\n\n\? unacceptable size\n\n=\n\n=\n\n= ([A-E][1-5]|PASS|pass)\n)")))
      << gtp.out;
  const auto zero_gtp = testing::run_process(
      {ARBOR_BINARY, "gtp", "--engine", "zero", "--model", sl_net, "--playouts", "20"},
      "boardsize 5\ngenmove w\nquit\n");
  EXPECT_TRUE(std::regex_search(zero_gtp.out, std::regex(R"(^=\n\n= [A-E][1-5]\n)")))
      << zero_gtp.out;
  // Each file where it belongs.
  const auto swapped = testing::run_process({ARBOR_BINARY, "duel", "--game", "go", "--size", "5",
                                             "--a-engine", "alphago", "--a-model", sl_net,
                                             "--a-lambda", "1", "--a-rollout-model", sl_net});
  EXPECT_EQ(swapped.exit_code, 2);
  EXPECT_NE(swapped.err.find("rollout-model: " + sl_net + ": not a rollout policy"),
            std::string::npos)
      << swapped.err;
  const auto no_value = testing::run_process({ARBOR_BINARY, "duel", "--game", "go", "--size", "5",
                                              "--a-engine", "alphago", "--a-model", sl_net});
  EXPECT_EQ(no_value.exit_code, 2);
  EXPECT_NE(no_value.err.find("lambda below 1 needs a value net"), std::string::npos)
      << no_value.err;
  const auto nine =
      testing::run_process({ARBOR_BINARY, "duel", "--game", "go", "--size", "9", "--a-engine",
                            "alphago", "--a-model", sl_net, "--a-lambda", "1"});
  EXPECT_EQ(nine.exit_code, 2);
  EXPECT_NE(nine.err.find("model: "), std::string::npos) << nine.err;
  EXPECT_TRUE(std::filesystem::exists(store->models("rollout")[0].path));
  ASSERT_EQ(store->models("sl-policy").size(), 1u);
  EXPECT_TRUE(store->models().empty());  // the Zero loop's list stays its own
  EXPECT_TRUE(std::filesystem::exists(store->models("sl-policy")[0].path));
}

// The nets shipped in models/ (tools/alphago_9x9) load and play 9x9 through
// `arbor gtp --engine alphago`, and the search beats uniform random play
// even on 30 playouts a move.
TEST(AlphaGoCli, ShippedNetsPlay9x9) {
  const std::string models = ARBOR_MODELS_DIR;
  const std::string sl = models + "/go9-alphago-sl-policy.arbnn",
                    value = models + "/go9-alphago-value.arbnn",
                    rollout = models + "/go9-alphago-rollout.arblin";
  std::vector<std::string> duel = {
      ARBOR_BINARY, "duel",    "--game",     "go",     "--size",       "9", "--games", "2",
      "--a-engine", "alphago", "--b-engine", "random", "--a-playouts", "30"};
  for (const std::string& arg : {std::string("--a-model"), sl, std::string("--a-value-model"),
                                 value, std::string("--a-rollout-model"), rollout})
    duel.push_back(arg);
  const auto played = testing::run_process(duel);
  ASSERT_EQ(played.exit_code, 0) << played.err;
  EXPECT_NE(played.out.find("a (alphago) against b (random): 2.0 of 2"), std::string::npos)
      << played.out;
  const auto gtp = testing::run_process(
      {ARBOR_BINARY, "gtp", "--engine", "alphago", "--model", sl, "--value-model", value,
       "--rollout-model", rollout, "--playouts", "50", "--resign-winrate", "0"},
      "boardsize 9\nclear_board\ngenmove b\nquit\n");
  EXPECT_EQ(gtp.exit_code, 0) << gtp.err;
  EXPECT_TRUE(std::regex_search(gtp.out, std::regex(R"(= [A-HJ][1-9]\n\n=\s*\n\n$)"))) << gtp.out;
  // The RL policy is a net of the same shape: it loads as the prior net.
  const auto rl = testing::run_process(
      {ARBOR_BINARY, "gtp", "--engine", "alphago", "--model",
       models + "/go9-alphago-rl-policy.arbnn", "--value-model", value, "--playouts", "20"},
      "boardsize 9\ngenmove w\nquit\n");
  EXPECT_EQ(rl.exit_code, 0) << rl.err;
  EXPECT_TRUE(std::regex_search(rl.out, std::regex(R"(= [A-HJ][1-9]\n\n)"))) << rl.out;
}

TEST(AlphaGoCli, ClearErrors) {
  testing::TempDir dir;
  const std::string db = dir.file("run.sqlite");
  const auto no_engine =
      testing::run_process({ARBOR_BINARY, "expert-games", "--db", db, "--size", "5", "--games", "5",
                            "--engine", "/nonexistent/gnugo --mode gtp"});
  EXPECT_EQ(no_engine.exit_code, 1);
  EXPECT_NE(no_engine.err.find("three games in a row failed"), std::string::npos) << no_engine.err;
  const auto bad_levels = testing::run_process(
      {ARBOR_BINARY, "expert-games", "--db", db, "--size", "5", "--levels", "1,x"});
  EXPECT_EQ(bad_levels.exit_code, 2);
  EXPECT_NE(bad_levels.err.find("'x' is not a level"), std::string::npos) << bad_levels.err;
  const auto empty = testing::run_process({ARBOR_BINARY, "sl-train", "--db", db, "--size", "5"});
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_NE(empty.err.find("no expert positions"), std::string::npos) << empty.err;
  const auto other = testing::run_process({ARBOR_BINARY, "sl-train", "--db", db, "--size", "9"});
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("is a run of 'go size=5'"), std::string::npos) << other.err;
  const auto gomoku = testing::run_process({ARBOR_BINARY, "duel", "--game", "gomoku", "--a-engine",
                                            "alphago", "--a-model", "x", "--a-lambda", "1"});
  EXPECT_EQ(gomoku.exit_code, 2);
  EXPECT_NE(gomoku.err.find("engine alphago does not play gomoku (it plays: go)"),
            std::string::npos)
      << gomoku.err;
  const auto nowhere = testing::run_process(
      {ARBOR_BINARY, "import-sgf", "--db", db, "--size", "5", "--path", dir.file("none")});
  EXPECT_EQ(nowhere.exit_code, 2);
  EXPECT_NE(nowhere.err.find("neither an SGF file nor a directory"), std::string::npos)
      << nowhere.err;
}

}  // namespace
}  // namespace arbor
