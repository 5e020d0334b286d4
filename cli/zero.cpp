// The AlphaGo Zero cycle as subcommands over one store:
//   arbor selfplay --db run.sqlite --game G --games N --threads T --visits V
//   arbor train    --db run.sqlite --steps S --batch B --window W
//   arbor gate     --db run.sqlite --games N --visits V --threshold 0.55
//   arbor loop     --db run.sqlite --game G --iterations K
//   arbor selfplay --db postgresql://host/run --follow --worker NAME   (a fleet worker)
// Each reads what it needs from the store, so any of them can be stopped
// and started again: the run carries on from what was committed.
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "cli/command.h"
#include "cli/game_choice.h"
#include "cli/options.h"
#include "cli/report.h"
#include "cli/search_options.h"
#include "cli/zero_run.h"
#include "core/rng.h"
#include "core/sha256.h"
#include "engine/batching_evaluator.h"
#include "nn/inference.h"
#include "nn/weight_file.h"
#include "selfplay/arena.h"
#include "selfplay/selfplay.h"
#include "selfplay/trainer.h"

namespace arbor::cli {
namespace {

struct ZeroConfig {
  std::string db;
  GameChoice game{"tictactoe"};
  std::string preset = "tiny";
  std::string init_model;  // empty: generation 0 has fresh weights
  bool aux_heads = false;  // generation 0 of a new run gets ownership and score heads
  int global_pool = 0;     // the nets pool globally every this many blocks (0: as they are)
  std::string features;    // Go, Stratego: the feature set the nets read (empty: as they are)
  std::int64_t seed = 1;
  // self-play
  int games = 20;
  bool follow = false;              // a fleet worker: rounds of `games` until stopped
  std::string worker = "selfplay";  // the games' worker name
  int threads = 2;
  int visits = 100;
  int temperature_moves = 8;
  double fast_share = 0.0;
  int fast_visits = 32;
  double resign_value = -0.95;       // the threshold, or where its calibration starts
  double false_resign_share = 0.05;  // 0: the threshold stays as given
  SearchOptions search = selfplay_search_options();
  // training
  int steps = 100;
  int batch = 128;
  std::int64_t window = 50000;
  std::string optimizer = "sgd";
  double lr = 0.02;
  double l2 = 1e-4;
  double weight_decay = 0;
  double value_weight = 1.0;
  double root_value_weight = 0.0;
  double ownership_weight = selfplay::TrainConfig{}.ownership_weight;
  double score_weight = selfplay::TrainConfig{}.score_weight;
  // gating
  int gate_games = 20;
  int gate_visits = 50;
  double threshold = 0.55;
  // loop
  int iterations = 3;
  double hours = 0;  // 0: no time limit
  int report_games = 10;
};

void add_common(Options& o, ZeroConfig& c, bool train_only) {
  o.add("db", &c.db,
        "The run's store: a SQLite file (created if missing) or postgresql://user@host/db (a "
        "database that exists; the PG* variables and ~/.pgpass fill in the rest)");
  if (train_only)
    add_game_options(o, c.game, TrainGames{});
  else
    add_game_options(o, c.game, ZeroGames{});
  o.add("seed", &c.seed, "Seed (workers use seed, seed + 1, ...)", 0,
        std::numeric_limits<std::int64_t>::max());
}
void add_selfplay(Options& o, ZeroConfig& c) {
  o.add("preset", &c.preset, "Net preset of generation 0", {"tiny", "small", "medium"});
  o.add("init-model", &c.init_model,
        "Weight file copied as generation 0 of a new run instead of fresh weights (a warm start; "
        "its optimizer state is dropped)");
  o.add("aux-heads", &c.aux_heads,
        "Generation 0 of a new run gets the auxiliary heads, ownership and score, trained on the "
        "final position of every game that ends on the board (grafted onto --init-model's net "
        "when it has none)");
  o.add("global-pool", &c.global_pool,
        "Global pooling every this many residual blocks (each channel's board mean and max "
        "mapped to a bias of every point): generation 0 of a new run gets it, and a resumed run "
        "whose newest net has none gets a next generation that is the same net with it added "
        "(zero maps: the same play until training moves them); 0: the nets stay as they are",
        0, 64);
  o.add("features", &c.features,
        "The input feature set of the nets (Go: alphazero: 17 planes of stones and colour; "
        "alphazero-liberties: 24, those and chains in atari, of 2 and 3 liberties, and the ko "
        "point; alphazero-ladders: 26, those and the chains a ladder kills and the ataris that "
        "start one); Stratego: observation or observation-flags; gomoku: stones or threats (those "
        "and each side's five, four, winning-four and open-three cells): generation 0 of a new "
        "run reads it, and a resumed run whose newest net reads a narrower set gets a next "
        "generation that is the same net reading the wider "
        "one (zero weights on the new planes: the same play until training moves them)");
  o.add("games", &c.games, "Self-play games", 1, 10'000'000);
  o.add("threads", &c.threads, "Games at once (one search thread each)", 1, 256);
  o.add("visits", &c.visits, "Visits per move", 1, 1'000'000);
  o.add("temperature-moves", &c.temperature_moves, "Plies sampled at temperature 1", 0, 1000);
  o.add("fast-share", &c.fast_share,
        "Share of moves searched fast, without root noise, and not stored (playout cap)", 0.0, 1.0);
  o.add("fast-visits", &c.fast_visits, "Visits of a fast move (with --fast-share)", 1, 1'000'000);
  o.add("resign-value", &c.resign_value,
        "Resign below this root value (-1: never); with --false-resign-share, until the "
        "no-resign games calibrate it",
        -1.0, 0.0);
  o.add("false-resign-share", &c.false_resign_share,
        "Calibrate the resign threshold so that at most this share of the no-resign games would "
        "have resigned wrongly (0: keep --resign-value)",
        0.0, 1.0);
  add_search_options(o, c.search, "",
                     kKnobsPuct | kKnobsExpand | kKnobsNoise | kKnobsMemory | kKnobsRoot);
}
void add_train(Options& o, ZeroConfig& c) {
  o.add("steps", &c.steps, "Training steps", 1, 100'000'000);
  o.add("batch", &c.batch, "Batch size", 1, 65536);
  o.add("window", &c.window, "Newest samples drawn from", 1,
        std::numeric_limits<std::int64_t>::max());
  o.add("optimizer", &c.optimizer, "Optimizer", {"sgd", "adam"});
  o.add("lr", &c.lr, "Learning rate", 1e-8, 10.0);
  o.add("l2", &c.l2, "L2 coefficient c", 0.0, 1.0);
  o.add("weight-decay", &c.weight_decay,
        "Decoupled weight decay per unit of learning rate (AdamW), instead of or besides --l2", 0.0,
        1.0);
  o.add("value-weight", &c.value_weight,
        "Weight of the value loss (below 1 against over-fitting the few results of a small run)",
        0.0, 100.0);
  o.add("value-target-q", &c.root_value_weight,
        "Share of the search's root value in the value target, the rest the game's outcome "
        "(for stores whose searches stored their root values)",
        0.0, 1.0);
  o.add("ownership-weight", &c.ownership_weight,
        "Weight of the ownership loss (the mean over points of the squared error), for a net "
        "with aux heads",
        0.0, 100.0);
  o.add("score-weight", &c.score_weight,
        "Weight of the score loss (the squared error of the margin over the board's area), for "
        "a net with aux heads",
        0.0, 100.0);
}
// `search` is bound by add_selfplay when the command plays self-play too.
void add_gate(Options& o, ZeroConfig& c, bool bind_search) {
  o.add("gate-games", &c.gate_games,
        "Gating games (colours alternate); 0: every new generation is promoted unplayed, as in "
        "AlphaZero (measure it against fixed references instead)",
        0, 100000);
  o.add("gate-visits", &c.gate_visits, "Visits per move in gating", 1, 1'000'000);
  o.add("threshold", &c.threshold, "Score the candidate needs to be promoted", 0.0, 1.0);
  if (bind_search)
    add_search_options(o, c.search, "", kKnobsPuct | kKnobsExpand | kKnobsMemory | kKnobsRoot);
}

std::unique_ptr<selfplay::Store> open_run(const ZeroConfig& c) {
  return cli::open_run(c.db, c.game);
}

// What --features and --global-pool ask of a net that reads `net`: the
// input planes to grow to (0: as they are) and the pooling period to add
// (0: none). Throws ConfigError for what a net cannot grow by: another
// game's sets, a set that does not keep the net's planes first, a change
// of period.
struct Growth {
  int planes = 0;
  int global_pool = 0;
  bool any() const { return planes != 0 || global_pool != 0; }
  std::string text() const {
    std::string t;
    if (planes) t += " input_planes=" + std::to_string(planes);
    if (global_pool) t += " global_pool_every=" + std::to_string(global_pool);
    return t.empty() ? t : t.substr(1);
  }
};

template <Game S>
int planes_of_features(const ZeroConfig& c, const S& start) {
  if (c.features.empty()) return 0;
  if constexpr (std::is_same_v<S, go::State>) {
    const auto f = go::features_named(c.features);
    if (!f || *f == go::Features::kCompact)
      throw ConfigError("features: '" + c.features +
                        "' is not one of alphazero, alphazero-liberties, alphazero-ladders");
    return go::feature_planes(*f);
  } else if constexpr (std::is_same_v<S, stratego::State>) {
    if (const int planes = stratego::State::feature_planes(c.features)) return planes;
    throw ConfigError("features: '" + c.features +
                      "' is not one of observation, observation-flags");
  } else if constexpr (std::is_same_v<S, gomoku::State>) {
    if (const int planes = gomoku::State::feature_planes(c.features)) return planes;
    throw ConfigError("features: '" + c.features + "' is not one of stones, threats");
  } else {
    (void)start;
    throw ConfigError("features: only Go, gomoku and Stratego have feature sets (this run is " +
                      std::string(S::kName) + ")");
  }
}

template <Game S>
Growth growth_for(const ZeroConfig& c, const S& start, const nn::NetConfig& net) {
  Growth g;
  if (const int planes = planes_of_features(c, start); planes && planes != net.input_planes) {
    // Only a set that keeps the net's planes first can be grown into (the
    // AlphaZero planes into those and liberties, and those into ladders;
    // Stratego's observation into it and the Flag squares; gomoku's stones
    // into them and the threats).
    bool grows = false;
    if constexpr (std::is_same_v<S, go::State>) {
      const auto from = go::features_for_planes(net.input_planes);
      const auto to = go::features_for_planes(planes);
      grows = from && to && go::features_extend(*to, *from);
    } else if constexpr (std::is_same_v<S, stratego::State>) {
      grows = net.input_planes == stratego::State::kPlanes &&
              planes == stratego::State::kPlanesWithFlags;
    } else if constexpr (std::is_same_v<S, gomoku::State>) {
      grows =
          net.input_planes == gomoku::State::kPlanes && planes == gomoku::State::kPlanesWithThreats;
    }
    if (!grows)
      throw ConfigError("features: a net of " + std::to_string(net.input_planes) +
                        " input planes cannot grow into '" + c.features + "'");
    g.planes = planes;
  }
  if (c.global_pool && net.global_pool_every != c.global_pool) {
    if (net.global_pool_every != 0)
      throw ConfigError("global-pool: this run's nets pool every " +
                        std::to_string(net.global_pool_every) +
                        " blocks; a run does not change its period");
    g.global_pool = c.global_pool;
  }
  return g;
}

std::unique_ptr<nn::PolicyValueNet<float>> grown(const nn::PolicyValueNet<float>& net,
                                                 const Growth& g) {
  auto out = std::make_unique<nn::PolicyValueNet<float>>(net);
  if (g.planes) out = nn::with_input_planes(*out, g.planes);
  if (g.global_pool) out = nn::with_global_pooling(*out, g.global_pool);
  return out;
}

// Writes the next generation: `from`'s net grown (new planes and pooling
// maps with zero weights, so the same play), promoted, with its
// optimizer's moments carried over (zero for what is new) so that training
// goes on as it would have.
template <Game S>
void write_grown(selfplay::Store& store, const ZeroConfig& c, const S& start,
                 const LoadedModel& from, const Growth& g) {
  const auto net = grown(*from.net.net, g);
  std::optional<nn::Optimizer> opt;
  if (from.net.optimizer) opt.emplace(from.net.restore_optimizer_for(*net));
  const int generation = next_generation(store);
  write_model(store, *net, opt ? &*opt : nullptr, generation, c.db, start, true,
              g.text() + " added to generation " + std::to_string(from.row.generation));
  std::printf("%s added: generation %d -> %d (the same outputs)\n", g.text().c_str(),
              from.row.generation, generation);
}

// The best usable model, making generation 0 on a new run (fresh weights,
// or a copy of --init-model).
template <Game S>
LoadedModel best_or_new(selfplay::Store& store, const ZeroConfig& c, const S& start) {
  if (!c.init_model.empty() && !std::filesystem::is_regular_file(c.init_model))
    throw ConfigError("init-model: " + c.init_model + ": no such file");
  const std::string init_digest = c.init_model.empty() ? "" : file_digest(c.init_model);
  if (store.best_model()) {
    // Resuming with --init-model is allowed (the same command runs again),
    // but not with another file than the run started from.
    if (!init_digest.empty() &&
        store.models("zero").front().metrics.find(init_digest) == std::string::npos)
      throw ConfigError("init-model: " + c.init_model +
                        " is not the net this run's generation 0 was copied from");
    auto best = newest_usable(store, start, true);
    if (!best) throw nn::NnError("no promoted generation of this run has a usable weight file");
    if (!growth_for(c, start, best->net.net->config()).any()) return std::move(*best);
    {
      const RunLock lock(c.db);  // one worker adds the generation, the others load it
      auto again = newest_usable(store, start, true);
      if (!again) throw nn::NnError("no promoted generation of this run has a usable weight file");
      if (const Growth g = growth_for(c, start, again->net.net->config()); g.any())
        write_grown(store, c, start, *again, g);
    }
    auto now = newest_usable(store, start, true);
    if (!now) throw nn::NnError("no promoted generation of this run has a usable weight file");
    return std::move(*now);
  }
  // Workers started at once on a new run would each make a generation 0;
  // the first to hold the lock makes it, the others load it.
  const RunLock lock(c.db);
  if (store.best_model()) return best_or_new(store, c, start);
  if (!init_digest.empty()) {
    nn::LoadedNet init = nn::load_net(c.init_model);
    check_net_for(init, c.init_model, start);
    std::string how = "initial: copy of " + c.init_model + " sha256=" + init_digest;
    // A supervised policy trained before its value head was frozen has a
    // head of all but zero weights: it answers a constant and does not learn.
    if (init.net->value_head_collapsed()) {
      Rng rng(static_cast<std::uint64_t>(c.seed));
      init.net->reinit_value_head(rng);
      how += " value_head=reinitialised";
      std::fprintf(stderr,
                   "init-model: %s: the value head has collapsed (a layer of weights all below "
                   "1e-6: it answers a constant and does not learn); generation 0 gets a value "
                   "head drawn afresh\n",
                   c.init_model.c_str());
    }
    if (c.aux_heads && !init.net->config().aux_heads) {
      Rng rng(static_cast<std::uint64_t>(c.seed) + 1);
      init.net = nn::with_aux_heads(*init.net, rng);
      how += " aux_heads=added";
    }
    if (const Growth g = growth_for(c, start, init.net->config()); g.any()) {
      init.net = grown(*init.net, g);
      how += " " + g.text() + " added";
    }
    write_model(store, *init.net, nullptr, 0, c.db, start, true, how);
  } else {
    Rng rng(static_cast<std::uint64_t>(c.seed));
    nn::NetConfig config = net_config_of(start, c.preset);
    if (const int planes = planes_of_features(c, start)) config.input_planes = planes;
    config.aux_heads = c.aux_heads ? 1 : 0;
    config.global_pool_every = c.global_pool;
    nn::validate(config);  // a period longer than the preset's tower is refused by name
    nn::PolicyValueNet<float> net(config);
    net.init(rng);
    std::string how = c.aux_heads ? "initial aux_heads=1" : "initial";
    if (c.global_pool) how += " global_pool_every=" + std::to_string(c.global_pool);
    if (!c.features.empty()) how += " features=" + c.features;
    write_model(store, net, nullptr, 0, c.db, start, true, how);
  }
  return load_model(store, *store.best_model(), start);
}

template <Game S>
using NetEval = BatchingEvaluator<S, nn::InferenceNet>;

template <Game S>
int selfplay_phase(selfplay::Store& store, const ZeroConfig& c, const S& start,
                   const std::function<bool()>& stop_before_next = {}) {
  LoadedModel model = best_or_new(store, c, start);
  // One single-threaded net per game thread: on this CPU two nets on two
  // cores evaluate twice as fast as one net given batches of two (see the
  // nn threads benchmark), and no game waits for another's leaf.
  const int nets = std::max(1, c.threads);
  std::vector<std::unique_ptr<nn::InferenceNet>> infs;
  std::vector<std::shared_ptr<BatchQueue<nn::InferenceNet>>> queues;  // destroyed before infs
  for (int i = 0; i < nets; ++i) {
    infs.push_back(std::make_unique<nn::InferenceNet>(*model.net.net, 1));
    queues.push_back(std::make_shared<BatchQueue<nn::InferenceNet>>(
        *infs.back(), BatchingConfig{1, std::chrono::microseconds(0), true}));
  }
  std::atomic<int> next_queue{0};
  auto cache = std::make_shared<EvalCache>(1 << 16);
  selfplay::SelfplayConfig sc;
  sc.search = search_config_of(c.search, SelectionRule::kPuct);
  // The Gumbel root explores by its own noise (the paper adds no Dirichlet).
  if (sc.search.root_rule == RootRule::kGumbel) sc.search.dirichlet_epsilon = 0.0f;
  sc.visits = c.visits;
  sc.temperature_moves = c.temperature_moves;
  sc.fast_share = c.fast_share;
  sc.fast_visits = c.fast_visits;
  sc.resign_value = static_cast<float>(c.resign_value);
  if (c.false_resign_share > 0) {
    // AlphaGo Zero kept false resigns under 5% this way. The newest games
    // follow the net as it changes; fewer than kMinGames say too little.
    constexpr int kGames = 200, kMinGames = 20;
    const auto traces = store.no_resign_traces(kGames);
    if (static_cast<int>(traces.size()) >= kMinGames) {
      sc.resign_value = selfplay::calibrated_resign_value(traces, c.false_resign_share);
      std::printf("selfplay: resign threshold %.2f, calibrated on the %zu newest no-resign games\n",
                  sc.resign_value, traces.size());
    } else {
      std::printf(
          "selfplay: resign threshold %.2f until %d no-resign games calibrate it (%zu so far)\n",
          sc.resign_value, kMinGames, traces.size());
    }
  }
  // Seeds continue from the games already stored, so a restarted worker
  // plays new games rather than repeating old ones; a named worker's own
  // seeds differ from another's that reads the same count.
  const std::uint64_t named =
      c.worker == "selfplay" ? 0 : Rng::hash_seed(c.worker) & 0xFFFF'FFFF'0000'0000ULL;
  const auto seed = static_cast<std::uint64_t>(c.seed) * 1'000'003 +
                    static_cast<std::uint64_t>(store.game_count()) + named;
  const selfplay::WorkerReport r = selfplay::run_selfplay(
      start, sc,
      [&] {
        return NetEval<S>(queues[static_cast<std::size_t>(next_queue++ % nets)], true, cache, seed);
      },
      store, model.row.id, c.games, c.threads, seed, c.worker,
      [tty = isatty(STDERR_FILENO) != 0](const selfplay::WorkerReport& p) {
        // A live line on a terminal; nothing in a log file.
        if (tty)
          std::fprintf(stderr, "\rselfplay: %d games, %ld samples, %.1f games/min ", p.games,
                       p.samples, 60.0 * p.games / std::max(1e-9, p.seconds));
      },
      stop_before_next);
  if (isatty(STDERR_FILENO)) std::fprintf(stderr, "\n");
  std::printf(
      "selfplay: generation %d, %d games, %ld samples in %.1f s (%.1f games/min); resigned %d, "
      "no-resign games %d with %d false resigns; %.2f%% of the time in the store\n",
      model.row.generation, r.games, r.samples, r.seconds, 60.0 * r.games / r.seconds, r.resigned,
      r.no_resign, r.false_resigns, 100.0 * r.store_seconds / (r.seconds * c.threads));
  return 0;
}

template <Game S>
int train_phase(selfplay::Store& store, const ZeroConfig& c, const S& start) {
  best_or_new(store, c, start);
  LoadedModel latest = *newest_usable(store, start, false);  // best_or_new made one usable
  nn::OptimizerConfig oc;
  oc.kind = nn::optimizer_kind(c.optimizer);
  oc.lr.base = c.lr;
  oc.weight_decay = c.weight_decay;
  nn::Optimizer opt = latest.net.optimizer && latest.net.optimizer->config.kind == oc.kind
                          ? latest.net.restore_optimizer(oc)
                          : nn::Optimizer(oc, *latest.net.net);
  selfplay::TrainConfig tc;
  tc.steps = c.steps;
  tc.batch = c.batch;
  tc.window = c.window;
  tc.l2 = c.l2;
  tc.value_weight = static_cast<float>(c.value_weight);
  tc.root_value_weight = static_cast<float>(c.root_value_weight);
  tc.ownership_weight = static_cast<float>(c.ownership_weight);
  tc.score_weight = static_cast<float>(c.score_weight);
  Rng rng(static_cast<std::uint64_t>(c.seed) * 7919 + static_cast<std::uint64_t>(opt.steps()));
  const selfplay::TrainReport r = [&] {
    if constexpr (std::is_same_v<S, stratego::State>) {
      // Each stored game began from the armies its seed dealt.
      const selfplay::DealtStart<S> dealt(stratego_game_start);
      return selfplay::train(dealt, store, *latest.net.net, opt, tc, rng, latest.row.id);
    } else {
      return selfplay::train(start, store, *latest.net.net, opt, tc, rng, latest.row.id);
    }
  }();
  const bool aux = latest.net.net->config().aux_heads != 0;
  std::ostringstream metrics;
  metrics << "policy=" << r.last.policy << " value=" << r.last.value << " l2=" << r.last.l2;
  if (aux) metrics << " ownership=" << r.last.ownership << " score=" << r.last.score;
  const int generation = next_generation(store);
  write_model(store, *latest.net.net, &opt, generation, c.db, start, false, metrics.str(), r.logs);
  std::printf("train: generation %d -> %d, %d steps, last loss policy %.4f value %.4f l2 %.4f",
              latest.row.generation, generation, c.steps, r.last.policy, r.last.value, r.last.l2);
  if (aux) std::printf(" ownership %.4f score %.4f", r.last.ownership, r.last.score);
  std::printf("\n");
  return 0;
}

template <Game S>
int gate_phase(selfplay::Store& store, const ZeroConfig& c, const S& start) {
  LoadedModel best = best_or_new(store, c, start);
  LoadedModel cand = *newest_usable(store, start, false);
  if (cand.row.id == best.row.id || cand.row.generation < best.row.generation) {
    std::printf("gate: the newest usable generation (%d) is already the best\n",
                best.row.generation);
    return 0;
  }
  nn::InferenceNet inf_c(*cand.net.net, 1), inf_b(*best.net.net, 1);
  auto qc = std::make_shared<BatchQueue<nn::InferenceNet>>(
      inf_c, BatchingConfig{1, std::chrono::microseconds(0), false});
  auto qb = std::make_shared<BatchQueue<nn::InferenceNet>>(
      inf_b, BatchingConfig{1, std::chrono::microseconds(0), false});
  selfplay::GateResult g{cand.row.id, best.row.id, 0, 0, 0, false};
  if (c.gate_games == 0) {
    // A 20-game gate at 50% is +-22 points of noise: it promoted or kept
    // generations by chance, so a run may accept each one and be measured
    // against fixed references instead.
    g.promoted = true;
    store.add_gate_result(g);
    std::printf("gate: generation %d promoted over %d without games (--gate-games 0)\n",
                cand.row.generation, best.row.generation);
    return 0;
  }
  // The gate plays self-play's search without its root noise.
  const SearchConfig sc = noiseless_search_of(c.search);
  for (int k = 0; k < c.gate_games; ++k) {
    const float r = selfplay::arena_game(
        start, NetEval<S>(qc, true), sc, c.gate_visits, NetEval<S>(qb, true), sc, c.gate_visits, 2,
        k % 2 == 0, static_cast<std::uint64_t>(c.seed) * 31 + static_cast<std::uint64_t>(k));
    (r > 0 ? g.wins : r < 0 ? g.losses : g.draws)++;
  }
  const double score = (g.wins + 0.5 * g.draws) / c.gate_games;
  g.promoted = score >= c.threshold;
  store.add_gate_result(g);
  std::printf("gate: generation %d vs %d: +%d -%d =%d, score %.3f: %s\n", cand.row.generation,
              best.row.generation, g.wins, g.losses, g.draws, score,
              g.promoted ? "promoted" : "kept the best");
  return 0;
}

// The three phases in turn, with a status line after each cycle. The
// stopping point is between phases, so a stopped loop has only whole
// phases behind it (and a killed one only committed work).
template <Game S>
int loop(selfplay::Store& store, const ZeroConfig& c, const S& start) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto hours = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 3600.0;
  };
  const std::int64_t games0 = store.game_count();
  for (int i = 0; i < c.iterations; ++i) {
    std::printf("== iteration %d of %d\n", i + 1, c.iterations);
    selfplay_phase(store, c, start);
    train_phase(store, c, start);
    gate_phase(store, c, start);
    const auto logs = store.training_logs();
    const auto best = store.best_model();
    const double h = hours();
    std::printf(
        "status: %lld games, %lld samples, %.1f games/min this session, best generation %d, "
        "last loss policy %.4f value %.4f, %.2f h\n",
        static_cast<long long>(store.game_count()), static_cast<long long>(store.sample_count()),
        static_cast<double>(store.game_count() - games0) / std::max(1e-9, h * 60.0),
        best ? best->generation : 0, logs.empty() ? 0.0 : logs.back().policy,
        logs.empty() ? 0.0 : logs.back().value, h);
    std::fflush(stdout);
    if (c.hours > 0 && h >= c.hours) {
      std::printf("loop: %.2f of %.2f hours used; stopping\n", h, c.hours);
      break;
    }
  }
  ReportConfig rc;
  rc.db = c.db;
  rc.games = c.report_games;
  rc.visits = c.gate_visits;
  rc.seed = c.seed;
  rc.search = c.search;
  std::printf("report: %s\n", write_report(rc).c_str());
  return 0;
}

// How often a following worker asks the store for a newer net.
constexpr int kFollowPollSeconds = 2;

// `arbor selfplay --follow`: a fleet worker, until it is stopped (any
// signal: only whole games are ever stored). Rounds of up to --games games
// with the newest promoted generation; a newer one (looked for every few
// seconds) ends the round, so each thread plays it from its next game on.
// A store that fails (a server restarting, the network) is reported, and
// the worker opens it again after a back-off of 1, 2, 4 ... 60 s; games
// that were reported stored stay stored.
template <Game S>
int follow(const ZeroConfig& c, const S& start) {
  for (int failures = 0;;) {
    try {
      auto store = open_run(c.db, c.game);
      for (;;) {
        const auto best = store->best_model();
        const std::int64_t playing = best ? best->id : 0;
        std::mutex mutex;
        auto last = std::chrono::steady_clock::now();
        bool newer = false;
        const auto newer_net = [&] {
          std::lock_guard lock(mutex);
          const auto now = std::chrono::steady_clock::now();
          if (!newer && now - last >= std::chrono::seconds(kFollowPollSeconds)) {
            last = now;
            const auto b = store->best_model();
            newer = b && b->id != playing;
          }
          return newer;
        };
        selfplay_phase(*store, c, start, newer_net);
        std::fflush(stdout);
        failures = 0;
      }
    } catch (const selfplay::StoreError& e) {
      const int wait = std::min(60, 1 << std::min(failures++, 6));
      std::fprintf(stderr, "arbor selfplay: store error: %s; trying again in %d s\n", e.what(),
                   wait);
      std::this_thread::sleep_for(std::chrono::seconds(wait));
    }
  }
}

Command make(CLI::App& parent, const char* name, const char* help, int phases) {
  CLI::App* app = add_subcommand(parent, name, help);
  auto cfg = std::make_shared<ZeroConfig>();
  auto opts = std::make_shared<Options>(*app);
  add_common(*opts, *cfg, phases == 2);
  if (phases & 1) add_selfplay(*opts, *cfg);
  if (phases == 1) {
    opts->add("follow", &cfg->follow,
              "Play until stopped, in rounds of --games games, each with the newest promoted "
              "net (a fleet worker); store errors are retried");
    opts->add("worker", &cfg->worker,
              "The worker's name, stored with its games (each machine of a fleet its own)");
  }
  if (phases & 2) add_train(*opts, *cfg);
  if (phases == 2) {  // a store of another pipeline's games has no generation 0 yet
    opts->add("preset", &cfg->preset, "Net preset of generation 0, when the store has none",
              {"tiny", "small", "medium"});
    opts->add("init-model", &cfg->init_model,
              "Weight file copied as generation 0 when the store has none (training goes on "
              "from a shipped net)");
    opts->add("features", &cfg->features,
              "The input feature set of the net trained (Go: alphazero, alphazero-liberties, "
              "alphazero-ladders; Stratego: observation, 32 planes, or observation-flags, 34, "
              "those and the squares a guarded setup can hide each Flag on; gomoku: stones, 4, "
              "or threats, 12, those and where each side makes five, a four, a winning four or an "
              "open three): a net that reads a narrower set is first grown into it (zero weights "
              "on the new planes: the same "
              "play until training moves them)");
  }
  if (phases & 4) add_gate(*opts, *cfg, (phases & 1) == 0);
  if (phases == 7) {
    opts->add("iterations", &cfg->iterations, "Cycles of selfplay, train, gate", 1, 1'000'000);
    opts->add("hours", &cfg->hours,
              "Stop after the cycle that passes this many hours (0: no limit)", 0.0, 1e6);
    opts->add("report-games", &cfg->report_games,
              "Games per pairing in the closing report's strength table (0: none)", 0, 100000);
  }
  return {app, [=] {
            opts->resolve();
            if (opts->print_config_if_requested()) return 0;
            return run_reporting_errors(name_of(*app), [&] {
              if (cfg->follow)
                return with_game<ZeroGames>(cfg->game,
                                            [&](const auto& start) { return follow(*cfg, start); });
              auto store = open_run(*cfg);
              // Training alone also learns from another pipeline's games:
              // Stratego's, whose search is not the Zero loop's.
              if (phases == 2)
                return with_game<TrainGames>(
                    cfg->game, [&](const auto& start) { return train_phase(*store, *cfg, start); });
              return with_game<ZeroGames>(cfg->game, [&](const auto& start) {
                if (phases == 1) return selfplay_phase(*store, *cfg, start);
                if (phases == 2) return train_phase(*store, *cfg, start);
                if (phases == 4) return gate_phase(*store, *cfg, start);
                return loop(*store, *cfg, start);
              });
            });
          }};
}

}  // namespace

Command add_selfplay_command(CLI::App& parent) {
  return make(parent, "selfplay", "Self-play games of the best net, stored as training samples", 1);
}
Command add_train_command(CLI::App& parent) {
  return make(parent, "train",
              "Train the newest net on the store's samples; writes the next generation", 2);
}
Command add_gate_command(CLI::App& parent) {
  return make(parent, "gate", "The newest net against the best; promotes it on a winning score", 4);
}
Command add_loop_command(CLI::App& parent) {
  return make(parent, "loop",
              "The AlphaGo Zero cycle: selfplay, train, gate, resumable from the store", 7);
}

}  // namespace arbor::cli
