// A run on a PostgreSQL server, as a fleet uses it: the trainer's loop on
// one machine, self-play workers on others that share no file system with
// it (each started in a directory of its own, with the trainer's net files
// out of reach), the nets fetched from the store and checked, a damaged
// net in the store passed over for the last good one, a following worker
// that switches to each new net and rides out a server restart.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <future>
#include <memory>
#include <thread>

#include "core/sha256.h"
#include "nn/weight_file.h"
#include "selfplay/postgres.h"
#include "selfplay/store.h"
#include "tests/support/postgres_server.h"
#include "tests/support/process.h"

namespace arbor::selfplay {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// `arbor args...` started in `dir`, as on a machine of its own.
testing::ProcessResult arbor_in(const std::string& dir, const std::vector<std::string>& args) {
  std::string line = "cd '" + dir + "' && exec '" + ARBOR_BINARY + "'";
  for (const std::string& a : args) line += " '" + a + "'";
  return testing::run_process({"/bin/bash", "-c", line});
}

TEST(Fleet, TheTrainerPublishesNetsThroughTheStoreAndWorkersElsewhereFetchThem) {
  const std::string db = testing::postgres_server().new_database();
  testing::TempDir trainer, worker, third;
  const auto loop = arbor_in(
      trainer.path(),
      {"loop", "--db",     db,   "--game",       "tictactoe", "--iterations",   "2",  "--games",
       "6",    "--visits", "16", "--steps",      "10",        "--batch",        "32", "--threads",
       "1",    "--seed",   "5",  "--gate-games", "0",         "--report-games", "0"});
  ASSERT_EQ(loop.exit_code, 0) << loop.err;
  auto store = open_store(db);
  const auto models = store->models();
  ASSERT_EQ(models.size(), 3u) << loop.out;
  for (const ModelRow& m : models) {
    // Each generation's file beside the trainer, and the same bytes in the
    // store.
    EXPECT_EQ(m.path.rfind(trainer.path(), 0), 0u) << m.path;
    const auto bytes = store->model_weights(m.id);
    ASSERT_TRUE(bytes.has_value()) << m.generation;
    EXPECT_EQ(sha256_hex(*bytes), m.sha256);
    EXPECT_EQ(*bytes, read_file(m.path));
  }
  EXPECT_EQ(store->game_count(), 12);

  // A worker elsewhere: the trainer's files are out of its reach.
  const std::string moved = trainer.path() + "-away";
  std::filesystem::rename(trainer.path(), moved);
  const auto play = arbor_in(worker.path(), {"selfplay", "--db", db, "--game", "tictactoe",
                                             "--games", "3", "--visits", "16", "--seed", "9"});
  std::filesystem::rename(moved, trainer.path());
  ASSERT_EQ(play.exit_code, 0) << play.err;
  EXPECT_NE(play.out.find("generation 2"), std::string::npos) << play.out;
  EXPECT_EQ(store->game_count(), 15);
  const std::string name = store_name(db);
  const std::string fetched = worker.file(name + "-models/gen-0002.arbnn");
  ASSERT_TRUE(std::filesystem::exists(fetched));
  EXPECT_EQ(sha256_hex(read_file(fetched)), models[2].sha256);
  EXPECT_NO_THROW(nn::load_net(fetched));
  // Only the net it plays is fetched.
  EXPECT_FALSE(std::filesystem::exists(worker.file(name + "-models/gen-0001.arbnn")));

  // The newest net damaged in the store (its file away too): the worker
  // says so and plays the generation before it.
  PgConnection(db).query("UPDATE models SET weights = $1 WHERE generation = 2",
                         {PgParam::bytes("not a net at all")});
  std::filesystem::rename(trainer.path(), moved);
  const auto fallback = arbor_in(third.path(), {"selfplay", "--db", db, "--game", "tictactoe",
                                                "--games", "2", "--visits", "16", "--seed", "11"});
  std::filesystem::rename(moved, trainer.path());
  ASSERT_EQ(fallback.exit_code, 0) << fallback.err;
  EXPECT_NE(fallback.err.find("generation 2 is unusable"), std::string::npos) << fallback.err;
  EXPECT_NE(fallback.err.find("damaged"), std::string::npos) << fallback.err;
  EXPECT_NE(fallback.out.find("generation 1"), std::string::npos) << fallback.out;
  EXPECT_FALSE(std::filesystem::exists(third.file(name + "-models/gen-0002.arbnn")));
  EXPECT_EQ(store->game_count(), 17);

  // The report reads the server's store, into the current directory.
  const auto report = arbor_in(third.path(), {"report", "--db", db, "--games", "0"});
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const std::string page = read_file(third.file(name + "-report/report.md"));
  EXPECT_NE(page.find("17 self-play games"), std::string::npos) << page;
}

TEST(Fleet, WorkersStartingANewServerRunAtOnceShareOneGenerationZero) {
  const std::string db = testing::postgres_server().new_database();
  std::vector<std::unique_ptr<testing::TempDir>> dirs;
  std::vector<std::future<testing::ProcessResult>> workers;
  for (int w = 0; w < 3; ++w) {
    dirs.push_back(std::make_unique<testing::TempDir>());
    workers.push_back(std::async(std::launch::async, [&db, w, dir = dirs.back()->path()] {
      return arbor_in(dir,
                      {"selfplay", "--db", db, "--games", "1", "--seed", std::to_string(w + 1)});
    }));
  }
  for (auto& w : workers) {
    const auto r = w.get();
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  auto store = open_store(db);
  EXPECT_EQ(store->models().size(), 1u);
  EXPECT_EQ(store->game_count(), 3);
}

// `arbor args...` in `dir`, in the background, its output in dir/out and
// dir/err.
pid_t start_in(const std::string& dir, const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(126);
    const int out = open("out", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open("err", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, 1);
    dup2(err, 2);
    std::vector<char*> argv{const_cast<char*>(ARBOR_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(ARBOR_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

// Waits (up to a minute) until `done()`.
template <class F>
bool eventually(F&& done) {
  for (int i = 0; i < 600; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

TEST(Fleet, AFollowingWorkerPlaysEachNewNetAndRidesOutAServerRestart) {
  const std::string db = testing::postgres_server().new_database();
  testing::TempDir trainer, worker;
  const std::vector<std::string> game{"--game", "tictactoe", "--seed", "3"};
  auto args = [&](std::vector<std::string> a) {
    a.insert(a.end(), game.begin(), game.end());
    return a;
  };
  const pid_t pid =
      start_in(worker.path(), args({"selfplay", "--db", db, "--follow", "--games", "2", "--threads",
                                    "1", "--visits", "8", "--worker", "w1"}));
  auto store = open_store(db);
  ASSERT_TRUE(eventually([&] { return store->game_count() >= 4; }));
  // A new generation: the worker plays it from its next round on.
  const auto train =
      arbor_in(trainer.path(), args({"train", "--db", db, "--steps", "5", "--batch", "16"}));
  ASSERT_EQ(train.exit_code, 0) << train.err;
  const auto gate = arbor_in(trainer.path(), args({"gate", "--db", db, "--gate-games", "0"}));
  ASSERT_EQ(gate.exit_code, 0) << gate.err;
  const std::int64_t generation1 = store->best_model()->id;
  ASSERT_EQ(store->best_model()->generation, 1);
  const auto games_of = [&](std::int64_t model) {
    return PgConnection(db)
        .query("SELECT count(*) FROM games WHERE model = $1 AND worker = 'w1'", {model})
        .integer(0, 0);
  };
  EXPECT_TRUE(eventually([&] { return games_of(generation1) >= 2; }));

  // The server goes away and comes back: the worker says so, waits, and
  // goes on; nothing stored before is lost.
  store.reset();
  testing::postgres_server().stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  testing::postgres_server().start();
  store = open_store(db);
  const std::int64_t before = store->game_count();
  EXPECT_TRUE(eventually([&] { return store->game_count() >= before + 4; }));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string err = read_file(worker.file("err"));
  EXPECT_NE(err.find("store error"), std::string::npos) << err;
  EXPECT_NE(err.find("trying again"), std::string::npos) << err;
  // Every game whole, and ids dense.
  const auto check = PgConnection(db).query(
      "SELECT count(*), coalesce(max(id), 0), coalesce(sum(samples), 0), (SELECT count(*) FROM "
      "samples) FROM games");
  EXPECT_EQ(check.integer(0, 0), check.integer(0, 1));
  EXPECT_EQ(check.integer(0, 2), check.integer(0, 3));
}

}  // namespace
}  // namespace arbor::selfplay
