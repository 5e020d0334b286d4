// The store, on both backends (a SQLite file; a throwaway PostgreSQL
// server): what is written is read back, games are atomic even when the
// writer is killed mid-transaction, concurrent writers never fail, sampling
// is uniform over the window, a newer schema is refused, and bad files or
// locations give clear errors without touching stored data.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <thread>

#include "selfplay/postgres.h"
#include "selfplay/sqlite.h"
#include "selfplay/store.h"
#include "tests/support/postgres_server.h"
#include "tests/support/process.h"

namespace arbor::selfplay {
namespace {

// A game whose content is a function of its seed, so a reader can check
// every stored sample against what the writer meant to store.
GameRecord synthetic_game(std::uint64_t seed, const std::string& worker) {
  Rng rng(seed);
  GameRecord g;
  g.seed = seed;
  g.worker = worker;
  g.model = 0;
  const int length = 5 + static_cast<int>(rng.uniform(40));
  for (int i = 0; i < length; ++i) g.moves.push_back(static_cast<int>(rng.uniform(82)));
  g.result = rng.uniform(2) ? 1.0f : -1.0f;
  for (int ply = 0; ply < length; ++ply) {
    SampleRecord s;
    s.ply = ply;
    s.to_move = ply % 2;
    s.z = s.to_move == 0 ? g.result : -g.result;
    s.policy = {{g.moves[static_cast<std::size_t>(ply)], 0.75f}, {81, 0.25f}};
    s.root_value = 0.5f - 0.01f * static_cast<float>(ply);
    g.samples.push_back(s);
  }
  return g;
}

enum class Backend { kSqlite, kPostgres };
void PrintTo(Backend b, std::ostream* os) {
  *os << (b == Backend::kSqlite ? "sqlite" : "postgres");
}

// Each TEST_P runs once a backend, on a new empty store of it.
class StoreTest : public ::testing::TestWithParam<Backend> {
 public:
  std::string fresh() {
    if (GetParam() == Backend::kPostgres) return testing::postgres_server().new_database();
    return dir_.file("run" + std::to_string(++files_) + ".sqlite");
  }

  // Runs `sql` on the store's database without the store, as the tests'
  // own view of what is stored: `columns` columns of every row, as text.
  std::vector<std::vector<std::string>> raw(const std::string& location, const std::string& sql,
                                            int columns) {
    std::vector<std::vector<std::string>> out;
    if (GetParam() == Backend::kPostgres) {
      PgConnection db(location);
      const PgResult r = db.query(sql);
      for (int i = 0; i < r.rows(); ++i) {
        out.emplace_back();
        for (int c = 0; c < columns; ++c) out.back().push_back(r.text(i, c));
      }
      return out;
    }
    Database db(location, false);
    Statement st(db.handle(), sql);
    while (st.step()) {
      out.emplace_back();
      for (int c = 0; c < columns; ++c) out.back().push_back(st.text(c));
    }
    return out;
  }

  // Changes the database without the store (the damage a test does).
  void raw_exec(const std::string& location, const std::string& sql) {
    if (GetParam() == Backend::kPostgres) {
      PgConnection(location).exec(sql);
    } else {
      Database(location, false).exec(sql);
    }
  }

 private:
  testing::TempDir dir_;
  int files_ = 0;
};

INSTANTIATE_TEST_SUITE_P(Backends, StoreTest,
                         ::testing::Values(Backend::kSqlite, Backend::kPostgres),
                         [](const ::testing::TestParamInfo<Backend>& backend) {
                           return backend.param == Backend::kSqlite ? "Sqlite" : "Postgres";
                         });

TEST_P(StoreTest, WritesAndReadsBack) {
  const std::string path = fresh();
  {
    auto store = open_store(path);
    EXPECT_FALSE(store->run().has_value());
    store->set_run({"go", "size=9 komi=7", "visits = 200"});
    for (std::uint64_t seed = 1; seed <= 5; ++seed) store->add_game(synthetic_game(seed, "w0"));
  }
  auto store = open_store(path, false);  // reopened: nothing lost
  ASSERT_TRUE(store->run().has_value());
  EXPECT_EQ(store->run()->rules, "size=9 komi=7");
  EXPECT_EQ(store->game_count(), 5);
  std::int64_t expected = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    expected += static_cast<std::int64_t>(synthetic_game(seed, "").samples.size());
  EXPECT_EQ(store->sample_count(), expected);
  std::vector<std::vector<int>> games;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) games.push_back(synthetic_game(seed, "").moves);
  Rng rng(1);
  std::vector<std::int64_t> ids;
  for (const StoredSample& s : store->sample_window(1 << 20, 200, rng)) {
    // The moves before the sample and after it make up its whole game.
    std::vector<int> whole = s.moves;
    whole.insert(whole.end(), s.later_moves.begin(), s.later_moves.end());
    EXPECT_NE(std::find(games.begin(), games.end(), whole), games.end());
    ASSERT_FALSE(s.later_moves.empty());
    ASSERT_EQ(s.policy.size(), 2u);
    EXPECT_FLOAT_EQ(s.policy[0].second, 0.75f);
    EXPECT_EQ(s.policy[1].first, 81);
    EXPECT_TRUE(s.z == 1.0f || s.z == -1.0f);
    // The search's value at the sample, which a value target may mix in.
    EXPECT_FLOAT_EQ(s.root_value, 0.5f - 0.01f * static_cast<float>(s.moves.size()));
    ids.push_back(s.id);
  }
  // By id, as supervised training reads them: the same samples.
  const std::vector<StoredSample> by_id = store->samples_by_id(ids);
  ASSERT_EQ(by_id.size(), ids.size());
  for (const StoredSample& s : by_id)
    EXPECT_FLOAT_EQ(s.root_value, 0.5f - 0.01f * static_cast<float>(s.moves.size()));
}

TEST_P(StoreTest, NoResignGamesReadBackNewestFirstWithTheirValues) {
  auto store = open_store(fresh());
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    GameRecord g = synthetic_game(seed, "w0");
    g.no_resign = seed % 2 == 0;
    for (SampleRecord& s : g.samples) s.root_value = static_cast<float>(seed) + 0.01f * s.ply;
    store->add_game(g);
  }
  GameRecord expert = synthetic_game(8, "gnugo");
  expert.source = kExpertSource;
  expert.no_resign = true;  // not self-play: never calibrates the threshold
  store->add_game(expert);
  const std::vector<ResignTrace> traces = store->no_resign_traces(2);
  ASSERT_EQ(traces.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const std::uint64_t seed = i == 0 ? 6 : 4;  // newest first
    const GameRecord want = synthetic_game(seed, "");
    EXPECT_EQ(traces[i].result, want.result);
    ASSERT_EQ(traces[i].values.size(), want.samples.size());
    for (std::size_t ply = 0; ply < want.samples.size(); ++ply) {
      EXPECT_EQ(traces[i].values[ply].first, want.samples[ply].to_move);
      EXPECT_FLOAT_EQ(traces[i].values[ply].second,
                      static_cast<float>(seed) + 0.01f * static_cast<float>(ply));
    }
  }
  EXPECT_EQ(store->no_resign_traces(100).size(), 3u);
}

TEST_P(StoreTest, ModelsTheirTrainingLogsAndGatesReadBack) {
  auto store = open_store(fresh());
  const std::int64_t g0 = store->add_model({0, 0, "g0.arbnn", "aa", "initial", true});
  const std::int64_t g1 =
      store->add_model({0, 1, "g1.arbnn", "bb", "", false},
                       {{0, 10, 2.0, 0.9, 0.1, 0.02}, {0, 20, 1.5, 0.8, 0.1, 0.02}});
  const auto logs = store->training_logs();
  ASSERT_EQ(logs.size(), 2u);
  EXPECT_EQ(logs[0].model, g1);  // tied to the model they produced
  EXPECT_EQ(logs[1].step, 20);
  EXPECT_DOUBLE_EQ(logs[1].policy, 1.5);
  EXPECT_EQ(store->best_model()->id, g0);
  EXPECT_EQ(store->latest_model()->id, g1);
  store->add_gate_result({g1, g0, 12, 6, 2, true});
  EXPECT_EQ(store->best_model()->id, g1);
  const auto gates = store->gate_results();
  ASSERT_EQ(gates.size(), 1u);
  EXPECT_EQ(gates[0].wins, 12);
  EXPECT_EQ(gates[0].draws, 2);
  EXPECT_TRUE(gates[0].promoted);
  // A generation number is taken once: the second insert and its logs are
  // rolled back together.
  EXPECT_THROW(store->add_model({0, 1, "dup.arbnn", "cc", "", false}, {{0, 30, 1, 1, 1, 1}}),
               StoreError);
  EXPECT_EQ(store->training_logs().size(), 2u);
  EXPECT_EQ(store->models().size(), 2u);
}

TEST_P(StoreTest, SamplesAreUniformOverTheNewestWindow) {
  auto store = open_store(fresh());
  for (std::uint64_t seed = 1; seed <= 30; ++seed) store->add_game(synthetic_game(seed, "w"));
  const std::int64_t total = store->sample_count(), window = 200;
  Rng rng(7);
  std::map<std::int64_t, int> hits;
  const int draws = 40000;
  for (int i = 0; i < draws / 500; ++i)
    for (const StoredSample& s : store->sample_window(window, 500, rng)) ++hits[s.id];
  ASSERT_EQ(static_cast<std::int64_t>(hits.size()), window);  // all of the window, nothing older
  EXPECT_EQ(hits.begin()->first, total - window + 1);
  EXPECT_EQ(hits.rbegin()->first, total);
  const double mean = static_cast<double>(draws) / window, sigma = std::sqrt(mean);
  for (const auto& [id, n] : hits) EXPECT_NEAR(n, mean, 5 * sigma) << id;
  // The stored prefix of moves is the game's up to the sample's ply.
  Rng again(3);
  for (const StoredSample& s : store->sample_window(total, 100, again))
    EXPECT_LE(s.moves.size(), 44u);
}

TEST_P(StoreTest, ConcurrentWritersAndAReaderNeverFail) {
  const std::string path = fresh();
  open_store(path)->set_run({"tictactoe", "", ""});
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int w = 0; w < 3; ++w)
    threads.emplace_back([&, w] {
      try {
        auto store = open_store(path, false);  // its own connection, as a separate process has
        for (int k = 0; k < 40; ++k)
          store->add_game(synthetic_game(static_cast<std::uint64_t>(w * 1000 + k), "w"));
      } catch (const std::exception& e) {
        ADD_FAILURE() << e.what();
        ++failures;
      }
    });
  threads.emplace_back([&] {
    try {
      auto store = open_store(path, false);
      Rng rng(1);
      for (int k = 0; k < 60; ++k) store->sample_window(1000, 32, rng);
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
      ++failures;
    }
  });
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(open_store(path, false)->game_count(), 120);
}

TEST(Store, ConnectionsOpeningANewFileAtOnceAllSucceed) {
  // A tournament's first matches, or the workers of a new run, open a file
  // that does not exist yet at the same moment; each switches it to WAL.
  testing::TempDir dir;
  std::atomic<int> failures{0};
  for (int round = 0; round < 20; ++round) {
    const std::string path = dir.file("new" + std::to_string(round) + ".sqlite");
    std::atomic<int> ready{0};
    std::vector<std::thread> threads;
    for (int w = 0; w < 4; ++w)
      threads.emplace_back([&, w] {
        ++ready;
        while (ready.load() < 4) std::this_thread::yield();
        try {
          Database db(path, true);
          db.write([&] {
            db.exec("CREATE TABLE IF NOT EXISTS t (w INTEGER)");
            db.exec("INSERT INTO t VALUES (" + std::to_string(w) + ")");
          });
        } catch (const std::exception& e) {
          ADD_FAILURE() << "round " << round << ": " << e.what();
          ++failures;
        }
      });
    for (auto& t : threads) t.join();
    Database db(path, false);
    Statement count(db.handle(), "SELECT count(DISTINCT w) FROM t");
    ASSERT_TRUE(count.step());
    EXPECT_EQ(count.integer(0), 4) << "round " << round;
  }
  EXPECT_EQ(failures.load(), 0);
}

// What a killed writer may leave: whole games only, ids dense.
void expect_consistent(StoreTest& t, Backend backend, const std::string& path,
                       std::int64_t* games_out) {
  if (backend == Backend::kSqlite) {
    const auto check = t.raw(path, "PRAGMA integrity_check", 1);
    ASSERT_EQ(check.size(), 1u);
    EXPECT_EQ(check[0][0], "ok");
  }
  const auto games = t.raw(path,
                           "SELECT g.id, g.seed, g.samples, count(s.id), count(DISTINCT s.ply), "
                           "min(s.id), max(s.id) FROM games g LEFT JOIN samples s ON s.game = g.id "
                           "GROUP BY g.id ORDER BY g.id",
                           7);
  std::int64_t n = 0, next_sample = 1;
  for (const auto& row : games) {
    ++n;
    EXPECT_EQ(std::stoll(row[0]), n) << "game ids are dense";
    const GameRecord want = synthetic_game(std::stoull(row[1]), "");
    EXPECT_EQ(std::stoll(row[2]), static_cast<std::int64_t>(want.samples.size()));
    EXPECT_EQ(row[3], row[2]) << "game " << row[0];
    EXPECT_EQ(row[4], row[2]) << "game " << row[0];
    // A game's samples are one run of ids, right after the game before's.
    EXPECT_EQ(std::stoll(row[5]), next_sample) << "game " << row[0];
    EXPECT_EQ(std::stoll(row[6]), next_sample + std::stoll(row[2]) - 1) << "game " << row[0];
    next_sample += std::stoll(row[2]);
  }
  const auto orphans =
      t.raw(path, "SELECT count(*) FROM samples WHERE game NOT IN (SELECT id FROM games)", 1);
  EXPECT_EQ(orphans[0][0], "0");
  *games_out = n;
}

TEST_P(StoreTest, KilledWritersLeaveOnlyWholeGames) {
  const std::string path = fresh();
  open_store(path)->set_run({"go", "size=9", ""});
  Rng rng(2024);
  std::int64_t before = 0;
  for (int round = 0; round < 30; ++round) {
    int ready[2];
    ASSERT_EQ(pipe(ready), 0);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      // The child writes games as fast as it can until it is killed.
      try {
        auto store = open_store(path, false);
        const char byte = 1;
        if (write(ready[1], &byte, 1) != 1) _exit(4);
        for (std::uint64_t k = 0;; ++k)
          store->add_game(synthetic_game(static_cast<std::uint64_t>(round) * 100000 + k, "child"));
      } catch (...) {
        _exit(3);
      }
    }
    // The kill lands at a random moment of the writing, however slow the
    // machine is to start the child and open the store.
    close(ready[1]);
    char byte = 0;
    [[maybe_unused]] const auto got = read(ready[0], &byte, 1);
    close(ready[0]);
    usleep(static_cast<useconds_t>(2000 + rng.uniform(40000)));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the writer stopped by itself: " << status;
    std::int64_t games = 0;
    expect_consistent(*this, GetParam(), path, &games);
    EXPECT_GE(games, before);  // nothing committed was lost
    before = games;
  }
  EXPECT_GT(before, 30);
}

TEST(Store, BadFilesGiveClearErrorsAndLoseNothing) {
  testing::TempDir dir;
  const std::string junk = dir.file("junk.sqlite");
  std::ofstream(junk)
      << "this is not a database, just some text that is long enough to be a header....";
  try {
    open_store(junk);
    ADD_FAILURE();
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("junk.sqlite"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a database"), std::string::npos) << e.what();
  }
  EXPECT_THROW(open_store(dir.file("missing.sqlite"), false), StoreError);

  const std::string path = dir.file("run.sqlite");
  open_store(path)->add_game(synthetic_game(1, "w"));
  // A read-only file: reading works, writing is a clear error, the data stays.
  if (geteuid() != 0) {
    std::filesystem::permissions(path, std::filesystem::perms::owner_read);
    EXPECT_THROW(open_store(path, false)->add_game(synthetic_game(2, "w")), StoreError);
    std::filesystem::permissions(
        path, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  }
  EXPECT_EQ(open_store(path, false)->game_count(), 1);
}

// Structural damage (a table page claiming more cells than it can hold)
// that SQLite would meet only on the page: the open refuses the file,
// naming it and the damage, before writing a byte of it.
TEST(Store, ADamagedFileIsRefusedAtOpenAndNotWritten) {
  testing::TempDir dir;
  const std::string path = dir.file("run.sqlite");
  {
    auto store = open_store(path);
    for (std::uint64_t seed = 1; seed <= 40; ++seed) store->add_game(synthetic_game(seed, "w"));
  }
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t page =
      (static_cast<unsigned char>(bytes[16]) << 8) | static_cast<unsigned char>(bytes[17]);
  ASSERT_GE(page, 512u);
  ASSERT_GT(bytes.size() / page, 3u);
  std::size_t damaged = 0;
  for (std::size_t p = 1; p < bytes.size() / page && damaged == 0; ++p)
    if (bytes[p * page] == 0x0D) damaged = p;  // a leaf page of a table, not the first
  ASSERT_NE(damaged, 0u);
  bytes[damaged * page + 3] = static_cast<char>(0xFF);  // its cell count: 65,535
  bytes[damaged * page + 4] = static_cast<char>(0xFF);
  { std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes; }

  for (const bool read_only : {false, true}) {
    try {
      if (read_only)
        open_store_read_only(path);
      else
        open_store(path, false)->add_game(synthetic_game(99, "w"));
      ADD_FAILURE() << "a damaged store opened";
    } catch (const StoreError& e) {
      EXPECT_NE(std::string(e.what()).find("run.sqlite: the database is damaged"),
                std::string::npos)
          << e.what();
    }
  }
  std::ifstream in(path, std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), bytes) << "the file was written";
}

// A fleet's shape: eight writer processes and a trainer (reading windows,
// adding generations) at once. Every game stored whole, no sample lost or
// counted twice, ids dense and each game's samples one run of them.
TEST_P(StoreTest, EightWriterProcessesAndATrainerAtOnce) {
  const std::string path = fresh();
  open_store(path)->set_run({"go", "size=9", ""});
  constexpr int kWriters = 8, kGames = 25;
  std::vector<pid_t> children;
  for (int w = 0; w <= kWriters; ++w) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid > 0) {
      children.push_back(pid);
      continue;
    }
    try {
      auto store = open_store(path, false);
      if (w == kWriters) {  // the trainer
        Rng rng(5);
        for (int k = 0; k < 40; ++k) {
          store->sample_window(1000, 64, rng);
          if (k % 10 == 9)
            store->add_model({0, k / 10, "gen", "x", "", true}, {{0, k, 1, 1, 0, 0}});
        }
      } else {
        for (int k = 0; k < kGames; ++k)
          store->add_game(synthetic_game(static_cast<std::uint64_t>(w * 1000 + k), "w"));
      }
      _exit(0);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child %d: %s\n", w, e.what());
      _exit(3);
    }
  }
  for (const pid_t pid : children) {
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  }
  std::int64_t games = 0;
  expect_consistent(*this, GetParam(), path, &games);
  EXPECT_EQ(games, kWriters * kGames);
  std::int64_t samples = 0;
  for (int w = 0; w < kWriters; ++w)
    for (int k = 0; k < kGames; ++k)
      samples += static_cast<std::int64_t>(
          synthetic_game(static_cast<std::uint64_t>(w * 1000 + k), "").samples.size());
  auto store = open_store(path, false);
  EXPECT_EQ(store->sample_count(), samples);
  EXPECT_EQ(store->models().size(), 4u);
  EXPECT_EQ(store->training_logs().size(), 4u);
}

TEST_P(StoreTest, ANewerOrDamagedSchemaIsRefusedAndNothingIsLost) {
  const std::string path = fresh();
  open_store(path)->add_game(synthetic_game(1, "w"));
  // Opened for writing and read-only, the store is refused with `want`.
  const auto expect_refused = [&](const std::string& want_writing,
                                  const std::string& want_reading) {
    for (const bool read_only : {false, true}) {
      try {
        if (read_only) {
          open_store_read_only(path);
        } else {
          open_store(path, false);
        }
        ADD_FAILURE() << "opened a store it should refuse (" << want_writing << ")";
      } catch (const StoreError& e) {
        const std::string& want = read_only ? want_reading : want_writing;
        EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
      }
    }
  };
  raw_exec(path, "UPDATE meta SET value = '99' WHERE key = 'schema_version'");
  expect_refused("schema version 99 is newer than this build knows",
                 "schema version 99 is not this build's");
  // A damaged version text (a store file written over): a clear error.
  raw_exec(path, "UPDATE meta SET value = '7x' WHERE key = 'schema_version'");
  expect_refused("schema version '7x' is not a number", "schema version '7x' is not a number");
  raw_exec(path, "UPDATE meta SET value = '" + std::to_string(kSchemaVersion) +
                     "' WHERE key = 'schema_version'");
  EXPECT_EQ(open_store(path, false)->game_count(), 1);
}

// `arbor report` reads through a store that changes nothing.
TEST_P(StoreTest, AReadOnlyStoreReadsAndRefusesWrites) {
  const std::string path = fresh();
  open_store(path)->add_game(synthetic_game(1, "w"));
  auto store = open_store_read_only(path);
  EXPECT_EQ(store->game_count(), 1);
  EXPECT_THROW(store->add_game(synthetic_game(2, "w")), StoreError);
  EXPECT_EQ(store->game_count(), 1);
  EXPECT_EQ(open_store(path, false)->game_count(), 1);
}

// The trainer draws the same samples from the same games on either
// What a copy reads: whole games in id order from any point, and every
// role's models.
TEST_P(StoreTest, GamesReadBackWholeInIdOrderFromAnyPoint) {
  auto store = open_store(fresh());
  for (std::uint64_t seed = 1; seed <= 7; ++seed) {
    GameRecord g = synthetic_game(seed, std::to_string(seed) + "w");
    g.no_resign = seed == 3;
    g.source = seed == 5 ? kExpertSource : kSelfplaySource;
    store->add_game(g);
  }
  const auto games = store->games_after(2, 4);
  ASSERT_EQ(games.size(), 4u);
  for (std::size_t i = 0; i < games.size(); ++i) {
    const std::uint64_t seed = 3 + i;
    const GameRecord want = synthetic_game(seed, "");
    const GameRecord& got = games[i].second;
    EXPECT_EQ(games[i].first, static_cast<std::int64_t>(seed));
    EXPECT_EQ(got.seed, seed);
    EXPECT_EQ(got.worker, std::to_string(seed) + "w");
    EXPECT_EQ(got.moves, want.moves);
    EXPECT_EQ(got.result, want.result);
    EXPECT_EQ(got.no_resign, seed == 3);
    EXPECT_EQ(got.source, seed == 5 ? kExpertSource : kSelfplaySource);
    ASSERT_EQ(got.samples.size(), want.samples.size());
    for (std::size_t k = 0; k < want.samples.size(); ++k) {
      EXPECT_EQ(got.samples[k].ply, want.samples[k].ply);
      EXPECT_EQ(got.samples[k].policy, want.samples[k].policy);
      EXPECT_EQ(got.samples[k].z, want.samples[k].z);
      EXPECT_EQ(got.samples[k].to_move, want.samples[k].to_move);
    }
  }
  EXPECT_TRUE(store->games_after(7, 10).empty());
  store->add_model({0, 0, "gen-0000", "x", "", true, "zero"});
  store->add_model({0, 0, "sl-0000", "y", "", false, "sl-policy"}, {}, "the net's bytes");
  const auto all = store->all_models();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[1].role, "sl-policy");
  EXPECT_FALSE(store->model_weights(all[0].id).has_value());
  EXPECT_EQ(store->model_weights(all[1].id).value_or(""), "the net's bytes");
}

// backend: a run moved between them goes on as it would have.
TEST(Store, OneSeedDrawsTheSameSamplesOnBothBackends) {
  testing::TempDir dir;
  auto lite = open_store(dir.file("run.sqlite"));
  auto pg = open_store(testing::postgres_server().new_database());
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    EXPECT_EQ(lite->add_game(synthetic_game(seed, "w")), pg->add_game(synthetic_game(seed, "w")));
  }
  for (const std::int64_t window : {std::int64_t{50}, std::int64_t{1} << 20}) {
    Rng a(99), b(99);
    const auto x = lite->sample_window(window, 300, a);
    const auto y = pg->sample_window(window, 300, b);
    ASSERT_EQ(x.size(), 300u);
    ASSERT_EQ(y.size(), 300u);
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_EQ(x[i].id, y[i].id);
      EXPECT_EQ(x[i].moves, y[i].moves);
      EXPECT_EQ(x[i].policy, y[i].policy);
      EXPECT_EQ(x[i].z, y[i].z);
    }
  }
  EXPECT_EQ(lite->sample_ids(kSelfplaySource, Split::kHeldOut),
            pg->sample_ids(kSelfplaySource, Split::kHeldOut));
}

// Workers of a new run open its empty database at the same moment; one
// creates the schema, the others wait for it.
TEST(Store, WorkersOpeningANewDatabaseAtOnceAllSucceed) {
  for (int round = 0; round < 5; ++round) {
    const std::string location = testing::postgres_server().new_database();
    std::atomic<int> ready{0}, failures{0};
    std::vector<std::thread> threads;
    for (int w = 0; w < 6; ++w)
      threads.emplace_back([&, w] {
        ++ready;
        while (ready.load() < 6) std::this_thread::yield();
        try {
          open_store(location)->add_game(synthetic_game(static_cast<std::uint64_t>(w), "w"));
        } catch (const std::exception& e) {
          ADD_FAILURE() << "round " << round << ": " << e.what();
          ++failures;
        }
      });
    for (auto& t : threads) t.join();
    EXPECT_EQ(failures.load(), 0);
    EXPECT_EQ(open_store(location)->game_count(), 6) << "round " << round;
  }
}

TEST(Store, BadServerLocationsGiveClearErrors) {
  const auto message = [](const std::string& location) {
    try {
      open_store(location);
    } catch (const StoreError& e) {
      return std::string(e.what());
    }
    return std::string("(opened)");
  };
  // A password on the command line would be in ps and the shell history.
  const std::string with_password = message("postgresql://arbor:secret@localhost/go9");
  EXPECT_NE(with_password.find("~/.pgpass"), std::string::npos) << with_password;
  EXPECT_NE(message("mysql://host/db").find("not a store location"), std::string::npos);
  // No server where the location points.
  testing::TempDir empty;
  const std::string nobody_there = message("postgresql:///go9?host=" + empty.path());
  EXPECT_NE(nobody_there.find("cannot connect to the PostgreSQL server"), std::string::npos)
      << nobody_there;
  EXPECT_NE(message("postgresql://[broken").find("postgresql://[broken"), std::string::npos);
  // A database the server does not have.
  const std::string missing = message(testing::postgres_server().location("no_such_run"));
  EXPECT_NE(missing.find("no_such_run"), std::string::npos) << missing;
}

// Supervised data: games by source, samples split by game into training
// and held-out sets (every tenth game id held out), models by role.
TEST_P(StoreTest, SourcesSplitsAndRoles) {
  auto store = open_store(fresh());
  std::map<std::int64_t, std::int64_t> samples_of_game;
  for (std::uint64_t seed = 1; seed <= 25; ++seed) {
    GameRecord g = synthetic_game(seed, "w");
    g.source = seed % 5 == 1 ? kSelfplaySource : kExpertSource;
    const std::int64_t id = store->add_game(g);
    if (g.source == kExpertSource)
      samples_of_game[id] = static_cast<std::int64_t>(g.samples.size());
  }
  EXPECT_EQ(store->game_count(kExpertSource), 20);
  EXPECT_EQ(store->game_count(kSelfplaySource), 5);
  EXPECT_EQ(store->game_count(kSgfSource), 0);
  EXPECT_TRUE(store->has_game(kExpertSource, synthetic_game(2, "").moves));
  EXPECT_FALSE(store->has_game(kSgfSource, synthetic_game(2, "").moves));
  EXPECT_FALSE(store->has_game(kSelfplaySource, synthetic_game(2, "").moves));

  std::int64_t train = 0, held = 0;
  for (const auto& [id, n] : samples_of_game) (id % kHeldOutEvery == 0 ? held : train) += n;
  const auto train_ids = store->sample_ids(kExpertSource, Split::kTrain);
  const auto held_ids = store->sample_ids(kExpertSource, Split::kHeldOut);
  EXPECT_EQ(static_cast<std::int64_t>(train_ids.size()), train);
  EXPECT_EQ(static_cast<std::int64_t>(held_ids.size()), held);
  EXPECT_GT(held, 0);
  EXPECT_EQ(store->sample_ids(kExpertSource, Split::kAll).size(),
            train_ids.size() + held_ids.size());
  // Read back by id: the positions of games 10 and 20 (held out; game ids
  // are the seeds here), in order.
  const auto back = store->samples_by_id(held_ids);
  ASSERT_EQ(back.size(), held_ids.size());
  std::size_t i = 0;
  for (const std::uint64_t seed : {10u, 20u}) {
    const GameRecord g = synthetic_game(seed, "");
    for (std::size_t ply = 0; ply < g.samples.size(); ++ply, ++i) {
      ASSERT_LT(i, back.size());
      EXPECT_EQ(back[i].id, held_ids[i]);
      EXPECT_EQ(back[i].moves, std::vector<int>(g.moves.begin(), g.moves.begin() + ply));
      EXPECT_EQ(back[i].policy, g.samples[ply].policy);
    }
  }
  EXPECT_EQ(i, back.size());
  EXPECT_THROW(store->samples_by_id({999999}), StoreError);

  // Roles keep their own generations; the Zero loop sees only its own.
  store->add_model({0, 0, "gen-0000", "x", "", true, "zero"});
  store->add_model({0, 0, "sl-0000", "y", "top1=0.5", false, "sl-policy"});
  store->add_model({0, 1, "sl-0001", "z", "top1=0.6", false, "sl-policy"});
  EXPECT_EQ(store->models().size(), 1u);
  EXPECT_EQ(store->latest_model()->path, "gen-0000");
  ASSERT_EQ(store->models("sl-policy").size(), 2u);
  EXPECT_EQ(store->models("sl-policy")[1].path, "sl-0001");
  EXPECT_EQ(store->models("sl-policy")[1].role, "sl-policy");
  EXPECT_THROW(store->add_model({0, 1, "again", "z", "", false, "sl-policy"}), StoreError);
}

// A store written by the first schema opens under the second with its
// games, samples and models kept: games are self-play, models the Zero
// loop's.
TEST(Store, MigratesTheFirstSchema) {
  testing::TempDir dir;
  const std::string path = dir.file("v1.sqlite");
  {
    Database db(path, true);
    db.exec(R"(CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
      INSERT INTO meta VALUES ('schema_version', '1');
      CREATE TABLE runs (id INTEGER PRIMARY KEY, game TEXT NOT NULL, rules TEXT NOT NULL,
                         config TEXT NOT NULL, created TEXT NOT NULL);
      CREATE TABLE models (id INTEGER PRIMARY KEY, generation INTEGER NOT NULL UNIQUE,
                           path TEXT NOT NULL, sha256 TEXT NOT NULL, created TEXT NOT NULL,
                           metrics TEXT NOT NULL DEFAULT '', promoted INTEGER NOT NULL DEFAULT 0);
      CREATE TABLE games (id INTEGER PRIMARY KEY, model INTEGER NOT NULL, seed INTEGER NOT NULL,
                          worker TEXT NOT NULL, result REAL NOT NULL, length INTEGER NOT NULL,
                          moves TEXT NOT NULL, seconds REAL NOT NULL, samples INTEGER NOT NULL,
                          created TEXT NOT NULL);
      CREATE TABLE samples (id INTEGER PRIMARY KEY, game INTEGER NOT NULL REFERENCES games(id),
                            ply INTEGER NOT NULL, policy BLOB NOT NULL, z REAL NOT NULL,
                            to_move INTEGER NOT NULL, root_value REAL NOT NULL);
      CREATE TABLE training (id INTEGER PRIMARY KEY, model INTEGER NOT NULL, step INTEGER NOT NULL,
                             policy_loss REAL NOT NULL, value_loss REAL NOT NULL, l2 REAL NOT NULL,
                             lr REAL NOT NULL, created TEXT NOT NULL);
      CREATE TABLE gates (id INTEGER PRIMARY KEY, candidate INTEGER NOT NULL, best INTEGER NOT NULL,
                          wins INTEGER NOT NULL, losses INTEGER NOT NULL, draws INTEGER NOT NULL,
                          promoted INTEGER NOT NULL, created TEXT NOT NULL);
      INSERT INTO runs VALUES (1, 'go', 'size=9', '', 'then');
      INSERT INTO models VALUES (1, 0, 'gen-0000.arbnn', 'abc', 'then', 'initial', 1);
      INSERT INTO models VALUES (2, 1, 'gen-0001.arbnn', 'def', 'then', 'policy=2', 0);
      INSERT INTO games VALUES (1, 1, 7, 'w0', 1.0, 2, '40 41', 0.5, 2, 'then');
      INSERT INTO samples VALUES (1, 1, 0, X'2800' || X'0000803F', 1.0, 0, 0.1);
      INSERT INTO samples VALUES (2, 1, 1, X'2900' || X'0000803F', -1.0, 1, 0.2);
      INSERT INTO training VALUES (1, 2, 10, 2.0, 0.5, 0.01, 0.02, 'then');)");
  }
  auto store = open_store(path, false);
  EXPECT_EQ(store->run()->rules, "size=9");
  EXPECT_EQ(store->game_count(), 1);
  EXPECT_EQ(store->game_count(kSelfplaySource), 1);
  EXPECT_EQ(store->sample_count(), 2);
  const auto samples = store->samples_by_id({1, 2});
  EXPECT_EQ(samples[1].moves, std::vector<int>{40});
  EXPECT_EQ(samples[1].policy, (std::vector<std::pair<int, float>>{{41, 1.0f}}));
  const auto models = store->models();
  ASSERT_EQ(models.size(), 2u);
  EXPECT_EQ(models[1].path, "gen-0001.arbnn");
  EXPECT_EQ(models[1].role, "zero");
  EXPECT_EQ(store->best_model()->generation, 0);
  ASSERT_EQ(store->training_logs().size(), 1u);
  EXPECT_EQ(store->training_logs()[0].step, 10);
  // Old games were not played out on purpose (the column came with schema 3).
  EXPECT_TRUE(store->no_resign_traces(10).empty());
  // New rows go on after the old ones.
  store->add_model({0, 2, "gen-0002.arbnn", "ghi", "", false});
  EXPECT_EQ(store->latest_model()->generation, 2);
}

TEST(Store, PolicyBlobRoundTripsAndDamageIsDetected) {
  const std::vector<std::pair<int, float>> p{{0, 0.5f}, {361, 0.25f}, {65535, 0.25f}};
  EXPECT_EQ(decode_policy(encode_policy(p)), p);
  EXPECT_THROW(decode_policy("abcde"), StoreError);
}

}  // namespace
}  // namespace arbor::selfplay
