// The store's write rate, SQLite beside PostgreSQL, side by side in one run:
// 1, 2 and 8 writers (each with its own connection, as separate worker
// processes have) storing 9x9-sized games for a few seconds each, and what
// that costs a self-play worker at 9x9 self-play speed.
//   arbor_store_bench [seconds per figure] [self-play games/min on 2 cores]
// The PostgreSQL server is a throwaway one on a Unix socket (as the tests
// start it, but flushing every commit to disk as a real server does);
// SQLite writes a file in a temporary folder (WAL, synchronous=NORMAL, as
// the store opens it).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "core/rng.h"
#include "selfplay/store.h"
#include "tests/support/postgres_server.h"

namespace {

using namespace arbor;
using Clock = std::chrono::steady_clock;

// A 9x9 self-play game as the store sees one: 70 plies, each with a sparse
// policy over 25 moves (about what 100 visits spread).
selfplay::GameRecord nine_by_nine_game(std::uint64_t seed) {
  Rng rng(seed);
  selfplay::GameRecord g;
  g.seed = seed;
  g.worker = "bench";
  g.model = 0;
  g.result = rng.uniform(2) ? 1.0f : -1.0f;
  for (int ply = 0; ply < 70; ++ply) {
    g.moves.push_back(static_cast<int>(rng.uniform(82)));
    selfplay::SampleRecord s;
    s.ply = ply;
    s.to_move = ply % 2;
    s.z = s.to_move == 0 ? g.result : -g.result;
    for (int k = 0; k < 25; ++k) s.policy.emplace_back(static_cast<int>(rng.uniform(82)), 0.04f);
    s.root_value = 0.1f;
    g.samples.push_back(s);
  }
  return g;
}

struct Rate {
  double games_per_s = 0, samples_per_s = 0, ms_per_game = 0;
};

Rate measure(const std::string& location, int writers, double seconds) {
  std::atomic<long> games{0};
  std::atomic<double> busy{0};
  std::vector<std::thread> threads;
  const auto stop = Clock::now() + std::chrono::duration<double>(seconds);
  for (int w = 0; w < writers; ++w)
    threads.emplace_back([&, w] {
      auto store = selfplay::open_store(location);
      double mine = 0;
      for (std::uint64_t k = 0; Clock::now() < stop; ++k) {
        const selfplay::GameRecord g = nine_by_nine_game(static_cast<std::uint64_t>(w) << 32 | k);
        const auto t0 = Clock::now();
        store->add_game(g);
        mine += std::chrono::duration<double>(Clock::now() - t0).count();
        ++games;
      }
      double old = busy.load();
      while (!busy.compare_exchange_weak(old, old + mine)) {
      }
    });
  for (auto& t : threads) t.join();
  Rate r;
  r.games_per_s = static_cast<double>(games.load()) / seconds;
  r.samples_per_s = r.games_per_s * 70;
  r.ms_per_game = 1000.0 * busy.load() / std::max(1L, games.load());
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 5.0;
  const double games_per_min = argc > 2 ? std::atof(argv[2]) : 21.0;
  testing::TempDir dir;
  testing::PostgresServer server(true);
  std::printf("store writes, %.0f s a figure; a game is 70 samples of 25 moves each\n", seconds);
  std::printf("%-10s %8s %10s %12s %12s %14s\n", "backend", "writers", "games/s", "samples/s",
              "ms a game", "share at 9x9");
  for (const char* backend : {"sqlite", "postgres"}) {
    for (const int writers : {1, 2, 8}) {
      const std::string location = std::string(backend) == "sqlite"
                                       ? dir.file("w" + std::to_string(writers) + ".sqlite")
                                       : server.new_database();
      const Rate r = measure(location, writers, seconds);
      // A self-play worker on two cores stores games_per_min games a minute
      // on two threads; its time in the store, as a share of both threads.
      const double share = games_per_min / 60.0 * r.ms_per_game / 1000.0 / 2.0;
      std::printf("%-10s %8d %10.1f %12.0f %12.2f %13.3f%%\n", backend, writers, r.games_per_s,
                  r.samples_per_s, r.ms_per_game, 100.0 * share);
    }
  }
  return 0;
}
