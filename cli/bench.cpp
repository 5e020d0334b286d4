// `arbor bench`: fixed workloads whose figures go into issue notes.
//   arbor bench playouts [--size N] [--seconds S]   light playouts per second
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <memory>

#include "cli/command.h"
#include "cli/options.h"
#include "games/go/state.h"

namespace arbor::cli {

namespace {

struct PlayoutBenchConfig {
  int size = 0;  // 0: 9, 13 and 19
  double seconds = 2.0;
  std::int64_t seed = 1;
};

int run_playout_bench(const PlayoutBenchConfig& cfg) {
  std::printf("%-6s %12s %10s %12s\n", "board", "playouts", "seconds", "playouts/s");
  for (int size : {9, 13, 19}) {
    if (cfg.size != 0 && cfg.size != size) continue;
    Rng rng(static_cast<std::uint64_t>(cfg.seed));
    const go::Board empty(size);
    long long playouts = 0, score = 0;
    const auto start = std::chrono::steady_clock::now();
    double elapsed = 0;
    while (elapsed < cfg.seconds) {
      for (int k = 0; k < 256; ++k) {
        go::Board b = empty;
        score += b.playout(go::kBlack, rng, 3 * size * size);
      }
      playouts += 256;
      elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    std::printf("%2dx%-3d %12lld %10.2f %12.0f   (mean final margin %+.2f for Black)\n", size, size,
                playouts, elapsed, static_cast<double>(playouts) / elapsed,
                static_cast<double>(score) / static_cast<double>(playouts));
  }
  return 0;
}

}  // namespace

Command add_bench_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand("bench", "Fixed benchmark workloads");
  app->require_subcommand(1);
  CLI::App* playouts =
      app->add_subcommand("playouts", "Light Go playouts per second, 1 thread, no tree");
  auto cfg = std::make_shared<PlayoutBenchConfig>();
  auto options = std::make_shared<Options>(*playouts);
  options->add("size", &cfg->size, "Board size (0: 9, 13 and 19)", 0, go::kMaxSize);
  options->add("seconds", &cfg->seconds, "Time per board size", 0.01, 3600.0);
  options->add("seed", &cfg->seed, "Seed of the playouts", 0,
               std::numeric_limits<std::int64_t>::max());
  return {app, [cfg, options] {
            options->resolve();
            if (options->print_config_requested()) {
              std::fputs(options->to_toml().c_str(), stdout);
              return 0;
            }
            return run_playout_bench(*cfg);
          }};
}

}  // namespace arbor::cli
