// `arbor gtp`: the GTP engine, with UCT (rollouts), Arbor-Zero (PUCT with a
// net) or AlphaGo-style search (two nets and a rollout policy) choosing the
// moves.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "arbor_version.h"
#include "cli/command.h"
#include "cli/engine_options.h"
#include "cli/players.h"
#include "cli/search_engines.h"
#include "cli/shipped_models.h"
#include "engine/search_player.h"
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

// A search at the GTP board with any evaluator; `net_size` is the one board
// size its nets play (0: any).
template <class E>
class SearchGoPlayer final : public gtp::GoPlayer {
 public:
  SearchGoPlayer(const GtpCommandConfig& cfg, const SearchConfig& search, E evaluator,
                 std::shared_ptr<const void> nets, int net_size)
      : cfg_(cfg), net_size_(net_size), search_(search, std::move(evaluator), std::move(nets)) {}

  bool plays_size(int size) const override { return net_size_ == 0 || size == net_size_; }

  go::Point genmove(
      const go::State& position, go::Color color, const gtp::ThinkLimits& limits, bool* resign,
      const std::function<bool(const std::vector<gtp::MoveInfo>&)>* analysis) override {
    // The budget is the whole command's: following the tree to the new
    // position (freeing what the moves since cut off) is charged to it.
    const auto received = std::chrono::steady_clock::now();
    go::State state = position;
    state.set_to_move(color);
    // Asked to move after two passes, the game goes on (cleanup). After one
    // pass it must not: our pass then ends the game, and the search has to
    // see that end (the board's count) at once, or it passes a game that
    // the count loses, with dead stones left in its area.
    if (state.passes() >= 2) state.resume();
    sync(state);
    SearchLimits move;
    move.stop_when_proven = !limits.until_stopped;
    move.playouts = cfg_.engine.playouts;
    double budget = cfg_.engine.seconds;  // 0: no time limit
    if (!limits.time.unlimited)
      budget = move_budget(limits.time, limits.clock, state.ply(), state.size() * state.size());
    if (budget > 0 || !limits.time.unlimited)
      move.seconds = search_seconds_for(
          budget -
          std::chrono::duration<double>(std::chrono::steady_clock::now() - received).count());
    const SearchSummary& s =
        analysis == nullptr
            ? search_.search(move)
            : search_.search(
                  move,
                  [&](const SearchSummary& slice) { return (*analysis)(infos(state, slice)); },
                  limits.until_stopped);
    if (s.children.empty()) return go::kNoPoint;
    *resign = search_.wants_resign(cfg_.resign_winrate);
    // One line a move for the front end's log: what this move's search did.
    std::fprintf(stderr, "arbor gtp: %s\n", search_.report().c_str());
    return state.point_of(s.best_action());
  }

  void reset() override { search_.forget(); }

 private:
  // Keeps the tree when the new position follows the searched one by the
  // moves played since (our own and the opponent's); otherwise starts anew.
  void sync(const go::State& state) {
    const go::State& root = search_.root_state();
    bool follows = root.size() == state.size() && root.moves().size() <= state.moves().size() &&
                   root.setup() == state.setup() && root.rules() == state.rules();
    for (std::size_t i = 0; follows && i < root.moves().size(); ++i)
      follows = root.moves()[i] == state.moves()[i];
    // The moves since must alternate from the side to move at the root.
    std::vector<Action> played;
    go::Color to_move = root.color_to_move();
    for (std::size_t i = root.moves().size(); follows && i < state.moves().size(); ++i) {
      const go::Move m = state.moves()[i];
      follows = m.color == to_move;
      played.push_back(root.action_of(m.point));
      to_move = go::opponent(to_move);
    }
    if (follows) {
      search_.follow(state, played);
    } else {
      search_.restart(state);
    }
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
  int net_size_;
  SearchPlayer<go::State, E> search_;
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

// The player `cfg.engine` names; zero and alphago without their nets play
// the shipped 9x9 ones.
std::unique_ptr<gtp::GoPlayer> make_go_player(GtpCommandConfig cfg) {
  use_shipped_go9_nets(cfg.engine);
  const EngineSettings& e = cfg.engine;
  if (e.engine == "random")
    return std::make_unique<RandomGoPlayer>(static_cast<std::uint64_t>(e.seed));
  check_plays(e, go::State::kName);
  // A net plays the board it was trained for; UCT any board.
  int net_size = 0;
  if (searches_with_nets(e) && !e.model.empty()) net_size = go_size_of_net(e.model, "model");
  return make_search_engine(
      e, go::State(net_size == 0 ? 9 : net_size),
      [&]<class E>(const SearchConfig& config, E evaluator, std::shared_ptr<const void> nets) {
        return std::unique_ptr<gtp::GoPlayer>(std::make_unique<SearchGoPlayer<E>>(
            cfg, config, std::move(evaluator), std::move(nets), net_size));
      });
}

// Without --engine: Arbor-Zero with --model, or else with the shipped net
// when it is there (with kDefaultZeroVisits a move unless --playouts is
// given), on the net's board size; plain UCT on other sizes, or everywhere
// when there is no net.
std::unique_ptr<gtp::GoPlayer> make_default_go_player(GtpCommandConfig cfg, bool playouts_given) {
  const std::string net =
      cfg.engine.model.empty() ? shipped_model("go9-zero.arbnn") : cfg.engine.model;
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
            if (options->print_config_if_requested()) return 0;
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
