// `arbor gtp`: the GTP engine, with UCT (rollouts), Arbor-Zero (PUCT with a
// net) or AlphaGo-style search (two nets and a rollout policy) choosing the
// moves.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "arbor_version.h"
#include "cli/command.h"
#include "cli/engine_options.h"
#include "cli/players.h"
#include "cli/zero_player.h"
#include "engine/mcts.h"
#include "gtp/gtp_engine.h"

namespace arbor::cli {

namespace {

// Visits a move of the default Zero player when --playouts is not given.
constexpr int kDefaultZeroVisits = 800;

struct GtpCommandConfig {
  EngineSettings engine;
  double resign_winrate = 0.05;  // resign below this win rate (0: never)
  int ownership_playouts = 400;
  GtpCommandConfig() {
    engine.playouts = 10000;
    engine.expand_visits = 8;
  }
};

// A search at the GTP board with any evaluator. `nets` (may be null) holds
// what the evaluator points into and outlives the search; `net_size` is
// the one board size the nets play (0: any).
template <class E>
class SearchGoPlayer final : public gtp::GoPlayer {
 public:
  SearchGoPlayer(const GtpCommandConfig& cfg, const SearchConfig& search, E evaluator,
                 std::shared_ptr<const void> nets = nullptr, int net_size = 0)
      : cfg_(cfg),
        nets_(std::move(nets)),
        net_size_(net_size),
        mcts_(search, std::move(evaluator)) {}

  bool plays_size(int size) const override { return net_size_ == 0 || size == net_size_; }

  go::Point genmove(
      const go::State& position, go::Color color, const gtp::ThinkLimits& limits, bool* resign,
      const std::function<bool(const std::vector<gtp::MoveInfo>&)>* analysis) override {
    go::State state = position;
    state.set_to_move(color);
    state.resume();  // asked to move after two passes: the game goes on
    sync(state);
    SearchLimits slice;
    slice.stop_when_proven = !limits.until_stopped;
    double budget = cfg_.engine.seconds;
    if (!limits.time.unlimited)
      budget = move_budget(limits.time, limits.clock, state.ply(), state.size() * state.size());
    const auto start = std::chrono::steady_clock::now();
    int done = 0;
    while (true) {
      // Analysis runs in slices of a tenth of a second so the caller can
      // report and stop; a plain genmove searches in one go.
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (analysis == nullptr) {
        slice.seconds = budget;
        slice.playouts = cfg_.engine.playouts;
      } else {
        slice.seconds = limits.until_stopped
                            ? 0.1
                            : std::max(0.0, std::min(0.1, budget > 0 ? budget - elapsed : 0.1));
        slice.playouts = 0;
      }
      const SearchSummary s = mcts_.search(slice);
      done += s.playouts;
      if (analysis != nullptr && !(*analysis)(infos(state, s))) break;
      if (analysis == nullptr || limits.until_stopped) {
        if (analysis == nullptr) break;
        continue;
      }
      const double now =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if ((budget > 0 && now >= budget) ||
          (cfg_.engine.playouts > 0 && done >= cfg_.engine.playouts) || s.root_proven != 0)
        break;
    }
    const SearchSummary s = mcts_.summary();
    if (s.children.empty()) return go::kNoPoint;
    const ChildInfo& best = s.children.front();
    *resign = cfg_.resign_winrate > 0 && best.visits >= 100 &&
              0.5f * (best.q + 1.0f) < cfg_.resign_winrate && best.proven <= 0;
    // One line a move for the front end's log: what this move's search did.
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr,
                 "arbor gtp: %d visits in %.2f s (%.0f visits/s); %s with %d visits, win rate "
                 "%.1f%%; %u nodes\n",
                 done, seconds, done / std::max(seconds, 1e-9),
                 state.action_to_string(best.action).c_str(), best.visits, 50.0 * (best.q + 1.0),
                 s.nodes);
    return state.point_of(best.action);
  }

  void reset() override { synced_ = false; }

 private:
  // Keeps the tree when the new position follows the searched one by the
  // moves played since (our own and the opponent's); otherwise starts anew.
  void sync(const go::State& state) {
    const go::State& root = mcts_.root_state();
    bool reuse = synced_ && root.size() == state.size() &&
                 root.moves().size() <= state.moves().size() && root.setup() == state.setup() &&
                 root.rules() == state.rules();
    for (std::size_t i = 0; reuse && i < root.moves().size(); ++i)
      reuse = root.moves()[i] == state.moves()[i];
    if (reuse) {
      for (std::size_t i = root.moves().size(); reuse && i < state.moves().size(); ++i) {
        const go::Move m = state.moves()[i];
        const go::State& at = mcts_.root_state();
        reuse = at.color_to_move() == m.color && at.is_legal(at.action_of(m.point));
        if (reuse) mcts_.advance(at.action_of(m.point));
      }
      reuse = reuse && mcts_.root_state().hash() == state.hash();
    }
    if (!reuse) mcts_.set_root(state);
    synced_ = true;
  }

  static std::vector<gtp::MoveInfo> infos(const go::State& state, const SearchSummary& s) {
    std::vector<gtp::MoveInfo> out;
    for (std::size_t i = 0; i < s.children.size() && i < 20; ++i) {
      const ChildInfo& c = s.children[i];
      if (c.visits == 0) break;
      gtp::MoveInfo m;
      m.point = state.point_of(c.action);
      m.visits = c.visits;
      m.winrate = 0.5f * (c.q + 1.0f);
      m.prior = c.prior;
      m.lcb = 0.5f * (c.lcb + 1.0f);
      if (i == 0) {
        for (Action a : s.pv) m.pv.push_back(state.point_of(a));  // pass maps to kNoPoint
      } else {
        m.pv.push_back(m.point);
      }
      out.push_back(m);
    }
    return out;
  }

  GtpCommandConfig cfg_;
  std::shared_ptr<const void> nets_;  // declared before the search: destroyed after it
  int net_size_;
  Mcts<go::State, E> mcts_;
  bool synced_ = false;
};

// Uniform random moves that never fill a single-point eye of one's own
// (the playout policy): a baseline opponent.
class RandomGoPlayer final : public gtp::GoPlayer {
 public:
  explicit RandomGoPlayer(std::uint64_t seed) : rng_(seed) {}
  go::Point genmove(
      const go::State& state, go::Color color, const gtp::ThinkLimits&, bool* resign,
      const std::function<bool(const std::vector<gtp::MoveInfo>&)>* analysis) override {
    *resign = false;
    const go::Point p = state.board().random_move(color, rng_);
    if (analysis != nullptr) (*analysis)({});
    return state.is_legal_move(color, p) ? p : go::kNoPoint;  // superko is the board's blind spot
  }

 private:
  Rng rng_;
};

// What `arbor gtp` plays when no --engine is given: Arbor-Zero with the
// shipped 9x9 net on 9x9 boards and UCT with rollouts on the others, so a
// GUI can still change the board size.
class DefaultGoPlayer final : public gtp::GoPlayer {
 public:
  DefaultGoPlayer(std::unique_ptr<gtp::GoPlayer> zero, int zero_size,
                  std::unique_ptr<gtp::GoPlayer> uct)
      : zero_(std::move(zero)), zero_size_(zero_size), uct_(std::move(uct)) {}
  go::Point genmove(
      const go::State& state, go::Color color, const gtp::ThinkLimits& limits, bool* resign,
      const std::function<bool(const std::vector<gtp::MoveInfo>&)>* analysis) override {
    gtp::GoPlayer& p = state.size() == zero_size_ ? *zero_ : *uct_;
    return p.genmove(state, color, limits, resign, analysis);
  }
  void reset() override {
    zero_->reset();
    uct_->reset();
  }

 private:
  std::unique_ptr<gtp::GoPlayer> zero_;
  int zero_size_;
  std::unique_ptr<gtp::GoPlayer> uct_;
};

SearchConfig puct_config_of(const EngineSettings& e) {
  SearchConfig c = search_config_of(e);
  c.rule = SelectionRule::kPuct;
  c.expand_visits = 0;
  return c;
}

std::unique_ptr<gtp::GoPlayer> make_go_player(const GtpCommandConfig& cfg) {
  const EngineSettings& e = cfg.engine;
  if (e.engine == "random")
    return std::make_unique<RandomGoPlayer>(static_cast<std::uint64_t>(e.seed));
  if (e.engine == "uct")
    return std::make_unique<SearchGoPlayer<RolloutEvaluator>>(cfg, search_config_of(e),
                                                              RolloutEvaluator{});
  if (e.engine == "zero") {
    if (e.model.empty()) throw ConfigError("model: --engine zero needs a weight file (--model)");
    const int size = go_size_of_net(e.model, "model");
    auto net = std::make_shared<LoadedNetForSearch<go::State>>(e.model, go::State(size), "model");
    return std::make_unique<SearchGoPlayer<BatchingEvaluator<go::State, nn::InferenceNet>>>(
        cfg, puct_config_of(e), net->evaluator(), net, size);
  }
  if (e.engine == "alphago") {
    if (e.model.empty())
      throw ConfigError("model: --engine alphago needs the SL policy net (--model)");
    const int size = go_size_of_net(e.model, "model");
    auto nets = std::make_shared<AlphaGoNets<go::State>>(e, go::State(size));
    return std::make_unique<SearchGoPlayer<AlphaGoLeaf<go::State>>>(cfg, puct_config_of(e),
                                                                    nets->leaf(), nets, size);
  }
  throw ConfigError("engine '" + e.engine + "' does not play Go");
}

// The shipped 9x9 Go net: in $ARBOR_MODELS_DIR, else in the source tree's
// models/ (where a built tree finds it). Empty when there is none.
std::string default_go_net() {
  const char* env = std::getenv("ARBOR_MODELS_DIR");
  const std::filesystem::path path =
      std::filesystem::path(env != nullptr ? env : ARBOR_MODELS_DIR) / "go9-zero.arbnn";
  return std::filesystem::is_regular_file(path) ? path.string() : std::string();
}

// Without --engine: Arbor-Zero with --model, or else with the shipped net
// when it is there (with kDefaultZeroVisits a move unless --playouts is
// given), on the net's board size; plain UCT on other sizes, or everywhere
// when there is no net.
std::unique_ptr<gtp::GoPlayer> make_default_go_player(GtpCommandConfig cfg, bool playouts_given) {
  const std::string net = cfg.engine.model.empty() ? default_go_net() : cfg.engine.model;
  if (net.empty()) return make_go_player(cfg);
  GtpCommandConfig zero = cfg;
  zero.engine.engine = "zero";
  zero.engine.model = net;
  if (!playouts_given) zero.engine.playouts = kDefaultZeroVisits;
  std::fprintf(stderr, "arbor gtp: Arbor-Zero with %s on 9x9, UCT with rollouts on other sizes\n",
               net.c_str());
  return std::make_unique<DefaultGoPlayer>(make_go_player(zero), go_size_of_net(net, "model"),
                                           make_go_player(cfg));
}

}  // namespace

Command add_gtp_command(CLI::App& parent) {
  CLI::App* app = add_subcommand(
      parent, "gtp",
      "Speak GTP v2 on stdin/stdout (for GUIs, match tools, servers). Without --engine: "
      "Arbor-Zero with --model or else the shipped net models/go9-zero.arbnn on 9x9 (800 visits "
      "a move unless --playouts) and UCT on other sizes (UCT everywhere if there is no net)");
  auto cfg = std::make_shared<GtpCommandConfig>();
  auto options = std::make_shared<Options>(*app);
  add_engine_options(*options, cfg->engine, "");
  options->add("resign-winrate", &cfg->resign_winrate, "Resign below this win rate (0: never)", 0.0,
               0.5);
  options->add("ownership-playouts", &cfg->ownership_playouts,
               "Playouts behind final_score/final_status_list", 1, 1'000'000);
  return {app, [cfg, options] {
            options->resolve();
            check_engine_settings(*options, cfg->engine, "");
            if (options->print_config_requested()) {
              std::cout << options->to_toml();
              return 0;
            }
            gtp::GtpConfig g;
            g.version = ARBOR_VERSION;
            g.ownership_playouts = cfg->ownership_playouts;
            g.seed = static_cast<std::uint64_t>(cfg->engine.seed);
            gtp::GtpEngine engine(options->given("engine")
                                      ? make_go_player(*cfg)
                                      : make_default_go_player(*cfg, options->given("playouts")),
                                  g);
            engine.run(std::cin, std::cout);
            return 0;
          }};
}

}  // namespace arbor::cli
