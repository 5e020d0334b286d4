// `arbor gomocup` (also run as `pbrain-arbor`): the Gomocup brain, with UCT
// and the threat-aware rollouts choosing the moves (or a trained net's
// PUCT, --engine zero), the tree kept between moves, and the manager's time
// and memory limits obeyed.
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "arbor_version.h"
#include "cli/command.h"
#include "cli/engine_options.h"
#include "cli/players.h"
#include "cli/zero_player.h"
#include "engine/mcts.h"
#include "gtp/gomocup.h"

namespace arbor::cli {
namespace {

struct GomocupConfig {
  EngineSettings engine;
  GomocupConfig() {
    engine.playouts = 0;  // the manager's clock decides
    engine.seconds = 0;
  }
};

// The tree may take half of the manager's memory limit (the rest is the
// process, the board copies and slack), and at most our own cap.
std::size_t tree_memory_cap(const EngineSettings& e, const gomocup::MoveBudget& budget) {
  std::size_t cap = static_cast<std::size_t>(e.max_memory_mb) << 20;
  if (budget.max_memory > 0)
    cap = std::clamp<std::size_t>(budget.max_memory / 2, std::size_t{8} << 20, cap);
  return cap;
}

class UctBrainEngine {
 public:
  explicit UctBrainEngine(const GomocupConfig& cfg) : cfg_(cfg) {}

  Action choose(const gomoku::State& state, const gomocup::MoveBudget& budget) {
    if (cfg_.engine.engine == "random") return random_.choose(state);
    const std::size_t cap = tree_memory_cap(cfg_.engine, budget);
    if (!mcts_ || cap != cap_ || !(mcts_->root_state().rules() == state.rules())) {
      SearchConfig sc = search_config_of(cfg_.engine);
      sc.max_memory = cap;
      mcts_ = std::make_unique<Mcts<gomoku::State, RolloutEvaluator>>(sc, RolloutEvaluator{});
      mcts_->set_root(state);
      cap_ = cap;
    } else {
      sync(state);
    }
    // A playout or time limit of our own applies too, but never beyond the
    // manager's clock.
    SearchLimits limits;
    limits.playouts = cfg_.engine.playouts;
    limits.seconds =
        cfg_.engine.seconds > 0 ? std::min(cfg_.engine.seconds, budget.seconds) : budget.seconds;
    const SearchSummary s = mcts_->search(limits);
    const Action a = s.best_action();
    mcts_->advance(a);
    return a;
  }

 private:
  // Moves the tree's root to `state` along the moves played since, or
  // starts afresh when the game is not a continuation (BOARD, TAKEBACK).
  void sync(const gomoku::State& state) {
    const auto& have = mcts_->root_state().history();
    const auto& want = state.history();
    bool prefix = have.size() <= want.size();
    for (std::size_t i = 0; prefix && i < have.size(); ++i) prefix = have[i] == want[i];
    if (!prefix) {
      mcts_->set_root(state);
      return;
    }
    for (std::size_t i = have.size(); i < want.size(); ++i) mcts_->advance(want[i]);
  }

  GomocupConfig cfg_;
  RandomPlayer<gomoku::State> random_{static_cast<std::uint64_t>(cfg_.engine.seed)};
  std::unique_ptr<Mcts<gomoku::State, RolloutEvaluator>> mcts_;
  std::size_t cap_ = 0;
};

// Arbor-Zero as the brain: PUCT with a trained gomoku net, which plays
// the board it was trained on only (another START gets ERROR from the
// net's check, and the brain goes on).
class ZeroBrainEngine {
 public:
  explicit ZeroBrainEngine(const GomocupConfig& cfg) : cfg_(cfg) {}

  Action choose(const gomoku::State& state, const gomocup::MoveBudget& budget) {
    const auto cap_mb = static_cast<std::int64_t>(tree_memory_cap(cfg_.engine, budget) >> 20);
    if (!player_ || !(rules_ == state.rules()) || cap_mb != cap_mb_) {
      player_.reset();
      EngineSettings e = cfg_.engine;
      e.max_memory_mb = cap_mb;
      player_ = std::make_unique<ZeroPlayer<gomoku::State>>(e, state);
      rules_ = state.rules();
      cap_mb_ = cap_mb;
      last_.reset();
    }
    // The opponent's reply since our last move keeps the tree.
    if (last_ && state.history().size() == last_->history().size() + 1) {
      const Action reply = state.history().back();
      if (last_->is_legal(reply)) player_->observe(*last_, reply);
    }
    const double seconds =
        cfg_.engine.seconds > 0 ? std::min(cfg_.engine.seconds, budget.seconds) : budget.seconds;
    const Action a = player_->choose(state, seconds);
    player_->observe(state, a);
    last_ = state;
    last_->apply(a);
    return a;
  }

 private:
  GomocupConfig cfg_;
  std::unique_ptr<ZeroPlayer<gomoku::State>> player_;
  gomoku::Rules rules_;
  std::int64_t cap_mb_ = 0;
  std::optional<gomoku::State> last_;
};

}  // namespace

int run_gomocup(const GomocupConfig& cfg, std::istream& in, std::ostream& out) {
  const auto chooser = [](auto engine) -> gomocup::ChooseMove {
    return [engine](const gomoku::State& s, const gomocup::MoveBudget& b) {
      return engine->choose(s, b);
    };
  };
  gomocup::Brain brain(cfg.engine.engine == "zero" ? chooser(std::make_shared<ZeroBrainEngine>(cfg))
                                                   : chooser(std::make_shared<UctBrainEngine>(cfg)),
                       gomocup::About{"Arbor", ARBOR_VERSION, "the Arbor developers", ""});
  std::string line;
  while (!brain.ended() && std::getline(in, line)) {
    for (const std::string& reply : brain.handle(line)) out << reply << '\n';
    out.flush();  // the manager waits for each line
  }
  return 0;
}

Command add_gomocup_command(CLI::App& parent) {
  CLI::App* app = add_subcommand(
      parent, "gomocup", "The Gomocup (piskvork) brain protocol for gomoku on stdin/stdout");
  auto cfg = std::make_shared<GomocupConfig>();
  auto options = std::make_shared<Options>(*app);
  add_engine_options(*options, cfg->engine, "");
  return {app, [cfg, options] {
            options->resolve();
            if (options->print_config_requested()) {
              std::cout << options->to_toml();
              return 0;
            }
            const std::string& e = cfg->engine.engine;
            if (e != "uct" && e != "random" && e != "zero")
              throw ConfigError("engine: the gomoku brain plays uct, random or zero, not " + e);
            if (e == "zero") {
              if (cfg->engine.model.empty())
                throw ConfigError("model: --engine zero needs a weight file (--model)");
              // A missing or damaged file stops the brain now; which board
              // the net plays is checked at START.
              try {
                nn::load_net(cfg->engine.model);
              } catch (const nn::NnError& err) {
                throw ConfigError(std::string("model: ") + err.what());
              }
            }
            std::ios::sync_with_stdio(false);
            return run_gomocup(*cfg, std::cin, std::cout);
          }};
}

}  // namespace arbor::cli
