// A run on a PostgreSQL server, as a fleet uses it: the trainer's loop on
// one machine, self-play workers on others that share no file system with
// it (each started in a directory of its own, with the trainer's net files
// out of reach), the nets fetched from the store and checked, a damaged
// net in the store passed over for the last good one, a following worker
// that switches to each new net and rides out a server restart, and a run
// moved from a file to a server and back.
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
    EXPECT_EQ(*bytes, testing::read_file(m.path));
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
  EXPECT_EQ(sha256_hex(testing::read_file(fetched)), models[2].sha256);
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

  // A net for another game, whole and with its digest, as the newest
  // generation: refused by what it is, and the last good one is played.
  const std::string foreign = third.file("foreign.arbnn");
  ASSERT_EQ(testing::run_process({ARBOR_BINARY, "nn", "init", "--out", foreign, "--preset", "tiny",
                                  "--planes", "4", "--size", "9", "--tag", "go 4x9x9 82"})
                .exit_code,
            0);
  const std::string bytes = testing::read_file(foreign);
  store->add_model({0, 3, "/elsewhere/gen-0003.arbnn", sha256_hex(bytes), "", true}, {}, bytes);
  testing::TempDir fourth;
  std::filesystem::rename(trainer.path(), moved);
  const auto refused = arbor_in(fourth.path(), {"selfplay", "--db", db, "--game", "tictactoe",
                                                "--games", "1", "--visits", "16", "--seed", "12"});
  std::filesystem::rename(moved, trainer.path());
  ASSERT_EQ(refused.exit_code, 0) << refused.err;
  EXPECT_NE(refused.err.find("generation 3 is unusable"), std::string::npos) << refused.err;
  EXPECT_NE(refused.out.find("generation 1"), std::string::npos) << refused.out;
  EXPECT_EQ(store->game_count(), 18);

  // The report reads the server's store, into the current directory.
  const auto report = arbor_in(third.path(), {"report", "--db", db, "--games", "0"});
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const std::string page = testing::read_file(third.file(name + "-report/report.md"));
  EXPECT_NE(page.find("18 self-play games"), std::string::npos) << page;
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
      start_in(worker.path(), args({"selfplay", "--db", db, "--follow", "--games", "1000",
                                    "--threads", "1", "--visits", "8", "--worker", "w1"}));
  // Stopped however the test ends: a failed assertion must not leave a
  // worker retrying forever against a server that is gone.
  struct Reap {
    pid_t pid;
    ~Reap() {
      if (pid > 0 && kill(pid, SIGKILL) == 0) waitpid(pid, nullptr, 0);
    }
  } reap{pid};
  auto store = open_store(db);
  ASSERT_TRUE(eventually([&] { return store->game_count() >= 4; }));
  // A new generation: the worker plays it from its next game on (its round
  // of 1000 games ends there).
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
  reap.pid = -1;
  const std::string err = testing::read_file(worker.file("err"));
  EXPECT_NE(err.find("store error"), std::string::npos) << err;
  EXPECT_NE(err.find("trying again"), std::string::npos) << err;
  // Every game whole, and ids dense.
  const auto check = PgConnection(db).query(
      "SELECT count(*), coalesce(max(id), 0), coalesce(sum(samples), 0), (SELECT count(*) FROM "
      "samples) FROM games");
  EXPECT_EQ(check.integer(0, 0), check.integer(0, 1));
  EXPECT_EQ(check.integer(0, 2), check.integer(0, 3));
}

bool same_games(Store& a, Store& b) {
  const auto x = a.games_after(0, 1 << 20), y = b.games_after(0, 1 << 20);
  if (x.size() != y.size()) return false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const GameRecord &g = x[i].second, &h = y[i].second;
    if (x[i].first != y[i].first || g.seed != h.seed || g.worker != h.worker ||
        g.result != h.result || g.moves != h.moves || g.source != h.source ||
        g.no_resign != h.no_resign || g.samples.size() != h.samples.size())
      return false;
    for (std::size_t k = 0; k < g.samples.size(); ++k) {
      const SampleRecord &s = g.samples[k], &t = h.samples[k];
      if (s.ply != t.ply || s.policy != t.policy || s.z != t.z || s.to_move != t.to_move ||
          s.root_value != t.root_value)
        return false;
    }
  }
  return true;
}

// A run begun on one machine (SQLite) moves to a server, its workers go on
// there, and it comes back to a file: nothing lost or changed on the way.
TEST(Fleet, ARunMovesToAServerAndBackWhole) {
  testing::TempDir dir, worker;
  const std::string file = dir.file("run.sqlite");
  const auto loop = testing::run_process(
      {ARBOR_BINARY,     "loop", "--db",          file, "--game",      "tictactoe",
       "--iterations",   "2",    "--games",       "6",  "--visits",    "16",
       "--steps",        "10",   "--batch",       "32", "--threads",   "1",
       "--gate-games",   "2",    "--gate-visits", "8",  "--threshold", "0",
       "--report-games", "0"});
  ASSERT_EQ(loop.exit_code, 0) << loop.err;
  const std::string server = testing::postgres_server().new_database();
  const auto copy =
      testing::run_process({ARBOR_BINARY, "store", "copy", "--from", file, "--to", server});
  ASSERT_EQ(copy.exit_code, 0) << copy.err;
  EXPECT_NE(copy.out.find("12 games"), std::string::npos) << copy.out;
  EXPECT_NE(copy.out.find("3 models (3 with their nets), 2 gates"), std::string::npos) << copy.out;

  auto a = open_store(file, false);
  auto b = open_store(server);
  EXPECT_EQ(b->run()->game, "tictactoe");
  EXPECT_TRUE(same_games(*a, *b));
  const auto ma = a->all_models(), mb = b->all_models();
  ASSERT_EQ(ma.size(), mb.size());
  for (std::size_t i = 0; i < ma.size(); ++i) {
    EXPECT_EQ(ma[i].generation, mb[i].generation);
    EXPECT_EQ(ma[i].sha256, mb[i].sha256);
    EXPECT_EQ(ma[i].promoted, mb[i].promoted);
    const auto net = b->model_weights(mb[i].id);
    ASSERT_TRUE(net.has_value());
    EXPECT_EQ(*net, testing::read_file(ma[i].path));
  }
  const auto la = a->training_logs(), lb = b->training_logs();
  ASSERT_EQ(la.size(), lb.size());
  for (std::size_t i = 0; i < la.size(); ++i) EXPECT_EQ(la[i].policy, lb[i].policy);
  const auto ga = a->gate_results(), gb = b->gate_results();
  ASSERT_EQ(ga.size(), gb.size());
  for (std::size_t i = 0; i < ga.size(); ++i) EXPECT_EQ(ga[i].wins, gb[i].wins);
  Rng r1(4), r2(4);
  const auto wa = a->sample_window(40, 64, r1), wb = b->sample_window(40, 64, r2);
  ASSERT_EQ(wa.size(), wb.size());
  for (std::size_t i = 0; i < wa.size(); ++i) EXPECT_EQ(wa[i].moves, wb[i].moves);

  // A worker elsewhere goes on with the copied run's newest net.
  const auto play = arbor_in(worker.path(), {"selfplay", "--db", server, "--game", "tictactoe",
                                             "--games", "2", "--visits", "8", "--worker", "w2"});
  ASSERT_EQ(play.exit_code, 0) << play.err;
  EXPECT_EQ(b->game_count(), 14);

  // Back to a file; a copy never goes into a store that holds a run.
  const std::string back = dir.file("back.sqlite");
  ASSERT_EQ(testing::run_process({ARBOR_BINARY, "store", "copy", "--from", server, "--to", back})
                .exit_code,
            0);
  auto c = open_store(back, false);
  EXPECT_TRUE(same_games(*b, *c));
  EXPECT_EQ(c->all_models().size(), 3u);
  const auto again =
      testing::run_process({ARBOR_BINARY, "store", "copy", "--from", file, "--to", server});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("not empty"), std::string::npos) << again.err;
  EXPECT_EQ(b->game_count(), 14);
}

// The trainer killed at random moments on a server's run: every generation
// the store holds has its training log and its whole net, and a worker
// elsewhere plays the newest.
TEST(Fleet, AKilledTrainerLeavesWholeGenerationsWithTheirNets) {
  const std::string db = testing::postgres_server().new_database();
  testing::TempDir trainer, worker;
  ASSERT_EQ(arbor_in(trainer.path(), {"selfplay", "--db", db, "--games", "30"}).exit_code, 0);
  Rng rng(11);
#ifdef NDEBUG
  const int rounds = 16, min_us = 50000, spread_us = 600000;
#else
  const int rounds = 5, min_us = 1500000, spread_us = 3000000;
#endif
  auto store = open_store(db);
  std::size_t generations = store->models().size();
  for (int round = 0; round < rounds; ++round) {
    const pid_t pid = start_in(
        trainer.path(),
        {"train", "--db", db, "--steps", std::to_string(20 + rng.uniform(600)), "--batch", "32"});
    usleep(static_cast<useconds_t>(min_us + static_cast<int>(rng.uniform(spread_us))));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    const std::size_t now = store->models().size();
    if (WIFEXITED(status)) {
      ASSERT_EQ(WEXITSTATUS(status), 0) << testing::read_file(trainer.file("err"));
      ASSERT_EQ(now, generations + 1);
    } else {
      ASSERT_TRUE(now == generations || now == generations + 1) << now << " after " << generations;
    }
    generations = now;
    const auto orphans = PgConnection(db).query(
        "SELECT count(*) FROM training t WHERE NOT EXISTS (SELECT 1 FROM models m WHERE m.id = "
        "t.model)");
    ASSERT_EQ(orphans.integer(0, 0), 0) << "a training log without its model";
  }
  const auto logs = store->training_logs();
  for (const ModelRow& m : store->models()) {
    const auto net = store->model_weights(m.id);
    ASSERT_TRUE(net.has_value()) << "generation " << m.generation;
    EXPECT_EQ(sha256_hex(*net), m.sha256) << "generation " << m.generation;
    bool logged = m.generation == 0;
    for (const TrainingLog& l : logs) logged = logged || l.model == m.id;
    EXPECT_TRUE(logged) << "generation " << m.generation << " has no training log";
  }
  for (std::size_t i = 1; i < logs.size(); ++i) EXPECT_LT(logs[i - 1].step, logs[i].step);
  const auto play =
      arbor_in(worker.path(), {"selfplay", "--db", db, "--games", "2", "--worker", "elsewhere"});
  EXPECT_EQ(play.exit_code, 0) << play.err;
}

}  // namespace
}  // namespace arbor::selfplay
