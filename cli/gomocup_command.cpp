// `arbor gomocup` (also run as `pbrain-arbor`): the Gomocup brain. By default
// the shipped net's PUCT on the board it was trained for (15x15 freestyle)
// and elsewhere PUCT on the threat patterns' priors with threat-aware
// rollouts (or as --engine says: threats, UCT, a given net's zero), the
// tree kept between moves, and the manager's time and memory limits obeyed.
#include <cstdio>
#include <iostream>
#include <memory>
#include <vector>

#include "arbor_version.h"
#include "cli/command.h"
#include "cli/engine_options.h"
#include "cli/players.h"
#include "cli/search_engines.h"
#include "cli/shipped_models.h"
#include "engine/search_player.h"
#include "gtp/gomocup.h"

namespace arbor::cli {
namespace {

struct GomocupConfig {
  EngineSettings engine;
  bool engine_given = false;  // --engine named: no shipped net stands in for it
  GomocupConfig() {
    engine.engine = "threats";  // the strongest gomoku engine without a net (README)
    engine.playouts = 0;        // the manager's clock decides
    engine.seconds = 0;
  }
};

// The 15x15 freestyle net in models/ (tools/gomoku_15x15).
constexpr const char* kShippedGomoku15Net = "gomoku15-freestyle.arbnn";

// The shipped net for a board, if one was trained for it (models/).
std::string shipped_net_for(const gomoku::Rules& rules) {
  if (rules == gomoku::Rules{15, 15, false, 0}) return shipped_model(kShippedGomoku15Net);
  return {};
}

// What plays a board: --engine as given; by default the shipped net's
// search where there is one for the board (models/README.md: stronger
// than the threats engine there), the threats engine elsewhere.
EngineSettings settings_for(const GomocupConfig& cfg, const gomoku::Rules& rules) {
  EngineSettings e = cfg.engine;
  if (cfg.engine_given) return e;
  if (const std::string net = shipped_net_for(rules); !net.empty()) {
    e.engine = "zero";
    e.model = net;
  }
  return e;
}

// The tree may take half of the manager's memory limit (the rest is the
// process, the board copies and slack), and at most our own cap.
std::size_t tree_memory_cap(const EngineSettings& e, const gomocup::MoveBudget& budget) {
  std::size_t cap = static_cast<std::size_t>(e.max_memory_mb) << 20;
  if (budget.max_memory > 0)
    cap = std::clamp<std::size_t>(budget.max_memory / 2, std::size_t{8} << 20, cap);
  return cap;
}

// The brain's search (threats, UCT, or Arbor-Zero, which plays the board its net
// was trained on only: another START gets ERROR from the net's check, and
// the brain goes on), the tree kept between moves. A new board's rules or
// memory limit build the search anew.
class BrainEngine {
 public:
  explicit BrainEngine(const GomocupConfig& cfg) : cfg_(cfg) {}

  Action choose(const gomoku::State& state, const gomocup::MoveBudget& budget) {
    if (cfg_.engine.engine == "random") return random_.choose(state);
    const std::size_t cap = tree_memory_cap(cfg_.engine, budget);
    if (!player_ || cap != cap_ || !(rules_ == state.rules())) {
      player_.reset();
      player_ = make_search_engine(
          settings_for(cfg_, state.rules()), state,
          [&]<class E>(SearchConfig config, E evaluator, std::shared_ptr<const void> nets) {
            config.max_memory = cap;
            return std::unique_ptr<Search>(
                std::make_unique<SearchOf<E>>(config, std::move(evaluator), std::move(nets)));
          });
      cap_ = cap;
      rules_ = state.rules();
    }
    // A playout or time limit of our own applies too, but never beyond the
    // manager's clock.
    SearchLimits limits;
    limits.playouts = cfg_.engine.playouts;
    limits.seconds =
        cfg_.engine.seconds > 0 ? std::min(cfg_.engine.seconds, budget.seconds) : budget.seconds;
    return player_->choose(state, limits);
  }

 private:
  struct Search {
    virtual ~Search() = default;
    virtual Action choose(const gomoku::State& state, const SearchLimits& limits) = 0;
  };
  template <class E>
  struct SearchOf final : Search {
    SearchOf(const SearchConfig& config, E evaluator, std::shared_ptr<const void> nets)
        : player(config, std::move(evaluator), std::move(nets)) {}
    Action choose(const gomoku::State& state, const SearchLimits& limits) override {
      follow(state);
      const Action a = player.search(limits).best_action();
      player.observe(state, a);
      return a;
    }
    // The tree walks the moves played since its root, or starts afresh
    // when the game is not a continuation (BOARD, TAKEBACK).
    void follow(const gomoku::State& state) {
      const auto& have = player.root_state().history();
      const auto& want = state.history();
      bool prefix = have.size() <= want.size();
      for (std::size_t i = 0; prefix && i < have.size(); ++i) prefix = have[i] == want[i];
      if (!prefix) {
        player.restart(state);
        return;
      }
      const std::vector<Action> played(want.begin() + static_cast<std::ptrdiff_t>(have.size()),
                                       want.end());
      player.follow(state, played);
    }
    SearchPlayer<gomoku::State, E> player;
  };

  GomocupConfig cfg_;
  RandomPlayer<gomoku::State> random_{static_cast<std::uint64_t>(cfg_.engine.seed)};
  std::unique_ptr<Search> player_;
  std::size_t cap_ = 0;
  gomoku::Rules rules_;
};

}  // namespace

int run_gomocup(const GomocupConfig& cfg, std::istream& in, std::ostream& out) {
  auto engine = std::make_shared<BrainEngine>(cfg);
  gomocup::Brain brain([engine](const gomoku::State& s,
                                const gomocup::MoveBudget& b) { return engine->choose(s, b); },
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
      parent, "gomocup",
      "The Gomocup (piskvork) brain protocol for gomoku on stdin/stdout (without --engine: the "
      "shipped net models/gomoku15-freestyle.arbnn on 15x15 freestyle, the threats engine on "
      "other boards and rules)");
  auto cfg = std::make_shared<GomocupConfig>();
  auto options = std::make_shared<Options>(*app);
  add_engine_options(*options, cfg->engine, "");
  return {app, [cfg, options] {
            options->resolve();
            if (options->print_config_if_requested()) return 0;
            note_given_options(*options, cfg->engine, "");
            cfg->engine_given = options->given("engine");
            check_plays(cfg->engine, gomoku::State::kName);
            SearchEngines::check_files_given(cfg->engine);
            if (searches_with_nets(cfg->engine)) {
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
