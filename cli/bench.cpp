// `arbor bench`: fixed workloads whose figures go into issue notes.
//   arbor bench                    the search signature workload
//   arbor bench playouts           light Go playouts and the rollout policy's, per second
//   arbor bench threads            UCT playouts/s, 1 against 2 threads, side by side
//   arbor bench nn                 network positions/s and training samples/s
//   arbor bench gomoku             gomoku playouts/s on the empty 15x15 board
//   arbor bench time               move times against their budgets (a clock, or --seconds)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "cli/bench_nn.h"
#include "cli/bench_search.h"
#include "cli/command.h"
#include "cli/engine_options.h"
#include "cli/options.h"
#include "cli/search_engines.h"
#include "cli/zero_run.h"
#include "core/time_control.h"
#include "engine/mcts.h"
#include "games/go/state.h"
#include "games/gomoku/state.h"
#include "nn/linear_policy.h"

namespace arbor::cli {

namespace {

struct PlayoutBenchConfig {
  int size = 0;  // 0: 9, 13 and 19
  double seconds = 2.0;
  std::int64_t seed = 1;
  std::string rollout_model;  // the fast rollout policy's file; empty: zero weights
};

// Playouts from the empty board for cfg.seconds: (playouts, seconds, sum
// of final margins).
template <class Playout>
std::tuple<long long, double, long long> time_playouts(const PlayoutBenchConfig& cfg, int size,
                                                       Playout&& playout) {
  Rng rng(static_cast<std::uint64_t>(cfg.seed));
  const go::Board empty(size);
  long long playouts = 0, score = 0;
  const auto start = std::chrono::steady_clock::now();
  double elapsed = 0;
  while (elapsed < cfg.seconds) {
    for (int k = 0; k < 64; ++k) {
      go::Board b = empty;
      score += playout(b, rng);
    }
    playouts += 64;
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return {playouts, elapsed, score};
}

// Light (uniform, eye-avoiding) playouts and the fast rollout policy's,
// side by side on each board.
int run_playout_bench(const PlayoutBenchConfig& cfg) {
  if (cfg.size != 0 && cfg.size < go::kMinSize)
    throw ConfigError("size: Go boards are " + std::to_string(go::kMinSize) + ".." +
                      std::to_string(go::kMaxSize) + " (0: 9, 13 and 19), not " +
                      std::to_string(cfg.size));
  std::printf("%-6s %-22s %12s %10s %12s\n", "board", "playouts", "playouts", "seconds",
              "playouts/s");
  const std::vector<int> sizes =
      cfg.size != 0 ? std::vector<int>{cfg.size} : std::vector<int>{9, 13, 19};
  for (const int size : sizes) {
    const auto print = [&](const char* kind, const std::tuple<long long, double, long long>& r) {
      const auto [playouts, elapsed, score] = r;
      std::printf("%2dx%-3d %-22s %12lld %10.2f %12.0f   (mean final margin %+.2f for Black)\n",
                  size, size, kind, playouts, elapsed, static_cast<double>(playouts) / elapsed,
                  static_cast<double>(score) / static_cast<double>(playouts));
      return static_cast<double>(playouts) / elapsed;
    };
    const double light = print("light", time_playouts(cfg, size, [&](go::Board& b, Rng& rng) {
                                 return b.playout(go::kBlack, rng, 3 * size * size);
                               }));
    nn::LinearPolicy policy(go::move_feature::kCount);
    if (!cfg.rollout_model.empty()) {
      try {
        policy = nn::LinearPolicy::load(cfg.rollout_model, rollout_tag_of(go::State(size)));
      } catch (const nn::NnError& e) {
        throw ConfigError(std::string("rollout-model: ") + e.what());
      }
    }
    const auto score = [&](std::span<const int> ids) { return policy.score(ids); };
    const double rollout =
        print(cfg.rollout_model.empty() ? "rollout policy (zeros)" : "rollout policy",
              time_playouts(cfg, size, [&](go::Board& b, Rng& rng) {
                return go::policy_playout(b, go::kBlack, go::kNoPoint, rng, 3 * size * size, score);
              }));
    std::printf("%2dx%-3d the rollout policy's playouts take %.1fx the light ones' time\n", size,
                size, light / rollout);
  }
  return 0;
}

struct GomokuBenchConfig {
  int size = 15;
  std::string rule = "freestyle";
  double seconds = 2.0;
  std::int64_t seed = 1;
};

// Threat-aware playouts from the empty board alone, then UCT (one thread)
// from it, tree and all.
int run_gomoku_bench(const GomokuBenchConfig& cfg) {
  gomoku::Rules rules;
  rules.width = rules.height = cfg.size;
  rules.exact_five = cfg.rule == "exact";
  const gomoku::State empty(rules);
  Rng rng(static_cast<std::uint64_t>(cfg.seed));
  long long playouts = 0, stones = 0, black = 0;
  const auto start = std::chrono::steady_clock::now();
  double elapsed = 0;
  while (elapsed < cfg.seconds) {
    for (int k = 0; k < 64; ++k) {
      gomoku::State s = empty;
      black += s.playout(rng)[0] > 0;
      stones += s.stones();
    }
    playouts += 64;
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  std::printf(
      "%dx%d %s: %lld playouts in %.2f s: %.0f playouts/s (%.1f stones each, Black wins %.1f%%)\n",
      cfg.size, cfg.size, cfg.rule.c_str(), playouts, elapsed, playouts / elapsed,
      static_cast<double>(stones) / static_cast<double>(playouts),
      100.0 * static_cast<double>(black) / static_cast<double>(playouts));
  SearchConfig sc;
  sc.seed = static_cast<std::uint64_t>(cfg.seed);
  Mcts<gomoku::State, RolloutEvaluator> mcts(sc, RolloutEvaluator{});
  mcts.set_root(empty);
  SearchLimits limits;
  limits.seconds = cfg.seconds;
  const SearchSummary s = mcts.search(limits);
  std::printf("UCT from the empty board: %d playouts in %.2f s: %.0f playouts/s, %u nodes\n",
              s.playouts, s.seconds, s.playouts / s.seconds, s.nodes);
  // The threats engine as `arbor gomocup` plays it, on one thread.
  SearchConfig pc = sc;
  pc.rule = SelectionRule::kPuct;
  pc.c_puct = ThreatsSearch::kCPuct;
  pc.expand_visits = 0;
  Mcts<gomoku::State, HeuristicPriorRolloutEvaluator> threats(pc, HeuristicPriorRolloutEvaluator{});
  threats.set_root(empty);
  const SearchSummary t = threats.search(limits);
  std::printf(
      "threats engine from the empty board: %d playouts in %.2f s: %.0f playouts/s, %u nodes\n",
      t.playouts, t.seconds, t.playouts / t.seconds, t.nodes);
  return 0;
}

int run_signature_bench() {
  const BenchResult r = run_search_bench();
  std::printf("%-24s %10s %10s %8s %12s  %s\n", "position", "playouts", "nodes", "seconds",
              "playouts/s", "best");
  double seconds = 0;
  long long playouts = 0;
  for (const BenchLine& l : r.lines) {
    std::printf("%-24s %10d %10u %8.3f %12.0f  %s\n", l.name.c_str(), l.playouts, l.nodes,
                l.seconds, l.playouts / l.seconds, l.best.c_str());
    seconds += l.seconds;
    playouts += l.playouts;
  }
  std::printf("total: %lld playouts in %.3f s (%.0f playouts/s)\n", playouts, seconds,
              static_cast<double>(playouts) / seconds);
  std::printf("signature: %llu\n", static_cast<unsigned long long>(r.signature));
  return 0;
}

struct ThreadBenchConfig {
  int rounds = 5;
  double seconds = 1.0;
  int expand_visits = 8;
};

// UCT from the empty 9x9 board with 1 and then 2 threads, alternating, so
// both see the same machine state; the median ratio is the figure.
int run_thread_bench(const ThreadBenchConfig& cfg) {
  std::vector<double> ratios;
  std::printf("%-6s %16s %16s %8s\n", "round", "1 thread /s", "2 threads /s", "ratio");
  for (int round = 0; round < cfg.rounds; ++round) {
    double rate[2];
    for (int t = 1; t <= 2; ++t) {
      SearchConfig config;
      config.threads = t;
      config.expand_visits = cfg.expand_visits;
      config.max_memory = std::size_t{2} << 30;
      config.seed = static_cast<std::uint64_t>(round + 1);
      Mcts<go::State, RolloutEvaluator> mcts(config, RolloutEvaluator{});
      mcts.set_root(go::State(9));
      SearchLimits limits;
      limits.seconds = cfg.seconds;
      const SearchSummary s = mcts.search(limits);
      rate[t - 1] = s.playouts / s.seconds;
    }
    ratios.push_back(rate[1] / rate[0]);
    std::printf("%-6d %16.0f %16.0f %8.3f\n", round + 1, rate[0], rate[1], ratios.back());
  }
  std::sort(ratios.begin(), ratios.end());
  std::printf("median ratio (2 threads / 1 thread): %.3f\n", ratios[ratios.size() / 2]);
  return 0;
}

struct TimeBenchConfig {
  int moves = 500;
  double main_time = 5.0;
  double period = 1.0;
  int stones = 10;
  // The engine (uct by default; zero and alphago with the shipped 9x9 nets
  // unless given others), its threads and knobs; --seconds gives every move
  // that budget instead of the Canadian clock's.
  EngineSettings engine = [] {
    EngineSettings e;
    e.playouts = 0;  // the clock or --seconds decides, never a playout cap
    e.threads = 2;
    return e;
  }();
};

// Self-play on 9x9, every move's wall time (tree reuse, search, the move
// chosen) against its budget: under a Canadian clock, or a fixed budget.
template <class E>
int time_moves(const TimeBenchConfig& cfg, const SearchConfig& config, E evaluator) {
  const bool fixed = cfg.engine.seconds > 0;
  const TimeSettings settings{cfg.main_time, Overtime::kCanadian, cfg.period, cfg.stones, 0, false};
  Mcts<go::State, E> mcts(config, std::move(evaluator));
  std::vector<double> over;    // used - budget, a move
  std::vector<double> follow;  // the tree's advance to the new position, a move
  double total_budget = 0, total_used = 0;
  int games = 0, lost_on_time = 0;
  while (static_cast<int>(over.size()) < cfg.moves) {
    go::State state(9);
    Clock clocks[2] = {start_clock(settings), start_clock(settings)};
    mcts.set_root(state);
    Action last = kNoAction;  // played, not yet followed by the tree
    ++games;
    while (!state.is_terminal() && static_cast<int>(over.size()) < cfg.moves) {
      Clock& clock = clocks[state.to_move()];
      const double budget =
          fixed ? cfg.engine.seconds : move_budget(settings, clock, state.ply(), 81);
      // As under GTP, the move's time runs from the request: the tree
      // follows the last move first, on the move's budget.
      const auto t0 = std::chrono::steady_clock::now();
      if (last != kNoAction) mcts.advance(last);
      const double followed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (last != kNoAction) follow.push_back(followed);
      SearchLimits limits;
      limits.seconds = search_seconds_for(budget - followed);
      const Action a = mcts.search(limits).best_action();
      const double used =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      last = a;
      over.push_back(used - budget);
      total_budget += budget;
      total_used += used;
      if (!fixed && !charge(settings, clock, used)) ++lost_on_time;
      state.apply(a);
    }
  }
  const int moves = static_cast<int>(over.size());
  std::printf("%d moves in %d games, engine %s, %d threads, ", moves, games,
              cfg.engine.engine.c_str(), config.threads);
  if (fixed)
    std::printf("%.3f s a move\n", cfg.engine.seconds);
  else
    std::printf("clock %.0f s + %.0f s per %d stones\n", cfg.main_time, cfg.period, cfg.stones);
  std::printf("mean budget %.1f ms, mean used %.1f ms\n", 1000 * total_budget / moves,
              1000 * total_used / moves);
  std::sort(over.begin(), over.end());
  const auto over_50ms = std::count_if(over.begin(), over.end(), [](double d) { return d > 0.05; });
  std::printf(
      "over the budget: median %.2f ms, 99th percentile %.2f ms, largest %.2f ms; %ld "
      "moves more than 50 ms over\n",
      1000 * over[over.size() / 2], 1000 * over[over.size() * 99 / 100], 1000 * over.back(),
      static_cast<long>(over_50ms));
  std::sort(follow.begin(), follow.end());
  if (!follow.empty())
    std::printf("tree reuse (part of each move): median %.2f ms, largest %.2f ms\n",
                1000 * follow[follow.size() / 2], 1000 * follow.back());
  if (!fixed) std::printf("lost on time: %d\n", lost_on_time);
  return 0;
}

int run_time_bench(TimeBenchConfig cfg) {
  use_shipped_go9_nets(cfg.engine);
  return make_search_engine(
      cfg.engine, go::State(9),
      [&]<class E>(const SearchConfig& config, E evaluator, std::shared_ptr<const void> keep) {
        (void)keep;  // alive until the bench returns
        return time_moves(cfg, config, std::move(evaluator));
      });
}

}  // namespace

Command add_bench_command(CLI::App& parent) {
  CLI::App* app =
      add_subcommand(parent, "bench", "Fixed benchmark workloads (default: the search signature)");
  require_subcommands(*app, 0, 1);
  CLI::App* timing =
      add_subcommand(*app, "time", "Move times against their budgets under a real clock");
  auto mcfg = std::make_shared<TimeBenchConfig>();
  auto moptions = std::make_shared<Options>(*timing);
  moptions->add("moves", &mcfg->moves, "Moves to play", 1, 1'000'000);
  moptions->add("main-time", &mcfg->main_time, "Main time, seconds", 0.0, 86400.0);
  moptions->add("period", &mcfg->period, "Canadian period, seconds", 0.01, 86400.0);
  moptions->add("stones", &mcfg->stones, "Stones per period", 1, 1000);
  add_engine_options(*moptions, mcfg->engine, "");
  CLI::App* threads = add_subcommand(*app, "threads", "UCT playouts/s on 9x9, 1 against 2 threads");
  auto tcfg = std::make_shared<ThreadBenchConfig>();
  auto toptions = std::make_shared<Options>(*threads);
  toptions->add("rounds", &tcfg->rounds, "Alternating rounds", 1, 1000);
  toptions->add("seconds", &tcfg->seconds, "Seconds per run", 0.01, 3600.0);
  toptions->add("expand-visits", &tcfg->expand_visits, "Visits before a leaf is expanded", 0,
                1 << 20);
  CLI::App* playouts =
      add_subcommand(*app, "playouts", "Light Go playouts per second, 1 thread, no tree");
  auto cfg = std::make_shared<PlayoutBenchConfig>();
  auto options = std::make_shared<Options>(*playouts);
  options->add("size", &cfg->size, "Board size (0: 9, 13 and 19)", 0, go::kMaxSize);
  options->add("seconds", &cfg->seconds, "Time per board size", 0.01, 3600.0);
  options->add("seed", &cfg->seed, "Seed of the playouts", 0,
               std::numeric_limits<std::int64_t>::max());
  options->add("rollout-model", &cfg->rollout_model,
               "A fast rollout policy (rollout-train's .arblin) for its playouts; none: zero "
               "weights (its cost alone)");
  CLI::App* gomokub =
      add_subcommand(*app, "gomoku", "Gomoku playouts/s on the empty board, alone and under UCT");
  auto gcfg = std::make_shared<GomokuBenchConfig>();
  auto goptions = std::make_shared<Options>(*gomokub);
  goptions->add("size", &gcfg->size, "Board size", gomoku::kMinSize, gomoku::kMaxSize);
  goptions->add("rule", &gcfg->rule, "Five or more, or exactly five", {"freestyle", "exact"});
  goptions->add("seconds", &gcfg->seconds, "Seconds per figure", 0.01, 3600.0);
  goptions->add("seed", &gcfg->seed, "Seed", 0, std::numeric_limits<std::int64_t>::max());
  CLI::App* nnb = add_subcommand(*app, "nn", "Network forward positions/s and training samples/s");
  auto ncfg = std::make_shared<NnBenchConfig>();
  auto noptions = std::make_shared<Options>(*nnb);
  noptions->add("preset", &ncfg->preset, "Net preset", {"tiny", "small", "medium", "all"});
  noptions->add("size", &ncfg->size, "Board size (0: 9, 15 and 19)", 0, 64);
  noptions->add("planes", &ncfg->planes, "Input planes", 1, 1024);
  noptions->add("batches", &ncfg->batches, "Forward batch sizes, comma-separated");
  noptions->add("train-batch", &ncfg->train_batch, "Training batch (0: no training figure)", 0,
                65536);
  noptions->add("seconds", &ncfg->seconds, "Seconds per figure", 0.01, 3600.0);
  noptions->add("threads", &ncfg->threads, "Nets running at once, one per thread", 1, 64);
  noptions->add("global-pool", &ncfg->global_pool,
                "Also measure each net with global pooling every this many blocks (0: not)", 0, 64);
  noptions->add("seed", &ncfg->seed, "Seed of the weights and inputs", 0,
                std::numeric_limits<std::int64_t>::max());
  return {app, [=] {
            if (was_given(*gomokub)) {
              goptions->resolve();
              if (goptions->print_config_if_requested()) return 0;
              return run_gomoku_bench(*gcfg);
            }
            if (was_given(*nnb)) {
              noptions->resolve();
              if (noptions->print_config_if_requested()) return 0;
              return run_nn_bench(*ncfg);
            }
            if (was_given(*timing)) {
              moptions->resolve();
              if (moptions->print_config_if_requested()) return 0;
              return run_time_bench(*mcfg);
            }
            if (was_given(*threads)) {
              toptions->resolve();
              if (toptions->print_config_if_requested()) return 0;
              return run_thread_bench(*tcfg);
            }
            if (was_given(*playouts)) {
              options->resolve();
              if (options->print_config_if_requested()) return 0;
              return run_playout_bench(*cfg);
            }
            return run_signature_bench();
          }};
}

}  // namespace arbor::cli
