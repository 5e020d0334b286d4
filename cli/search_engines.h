// The engines that search, built in one place for every front end: UCT with
// rollouts (--engine uct), Arbor-Zero (PUCT with a trained policy-value net,
// --engine zero --model FILE) and AlphaGo-style search (--engine alphago:
// the SL policy's priors, the value net and rollouts mixed by lambda).
#pragma once

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "cli/engine_options.h"
#include "cli/options.h"
#include "cli/players.h"
#include "cli/shipped_models.h"
#include "cli/zero_run.h"
#include "engine/batching_evaluator.h"
#include "engine/mixed_evaluator.h"
#include "games/go/state.h"
#include "nn/inference.h"
#include "nn/linear_policy.h"

namespace arbor::cli {

// A weight file loaded for search: checked against the game, with an
// inference net for each search thread and a one-position queue that lends
// them out (so threads evaluate at once). The evaluators it hands out
// share the queue, so a search using them must be destroyed first.
template <Game S>
class LoadedNetForSearch {
 public:
  using Eval = BatchingEvaluator<S, nn::InferenceNet>;

  // Throws ConfigError (naming `flag`) when the file is missing, damaged
  // or for another game.
  LoadedNetForSearch(const std::string& path, const S& example, const std::string& flag,
                     int threads = 1) {
    try {
      loaded_ = nn::load_net(path);
      check_net_for(loaded_, path, example);
    } catch (const nn::NnError& err) {
      throw ConfigError(flag + ": " + err.what());
    }
    std::vector<nn::InferenceNet*> copies;
    for (int i = 0; i < std::max(threads, 1); ++i) {
      infs_.push_back(std::make_unique<nn::InferenceNet>(*loaded_.net, 1));
      copies.push_back(infs_.back().get());
    }
    queue_ = std::make_shared<BatchQueue<nn::InferenceNet>>(
        std::move(copies), BatchingConfig{1, std::chrono::microseconds(0), false});
  }
  Eval evaluator() const { return Eval(queue_, true); }

 private:
  nn::LoadedNet loaded_;
  std::vector<std::unique_ptr<nn::InferenceNet>> infs_;
  std::shared_ptr<BatchQueue<nn::InferenceNet>> queue_;  // destroyed before infs_
};

// AlphaGo-style search: PUCT with priors from the SL policy net (--model),
// leaf values V = (1 - lambda) v + lambda z from the value net
// (--value-model) and a rollout by the fast rollout policy
// (--rollout-model; uniform random playouts without one); the move with
// the most visits.
template <Game S>
using AlphaGoLeaf = MixedEvaluator<
    PriorAndValue<BatchingEvaluator<S, nn::InferenceNet>, BatchingEvaluator<S, nn::InferenceNet>>,
    PolicyRollout<nn::LinearPolicy>>;

// The three files of AlphaGo-style search (AlphaGoSearch::check_files_given
// has seen them named), loaded and checked against the game: the SL policy net, the value net
// (needed unless lambda is 1) and the fast rollout policy (optional: random rollouts without it).
template <Game S>
class AlphaGoNets {
 public:
  AlphaGoNets(const EngineSettings& e, const S& example)
      : lambda_(static_cast<float>(e.lambda)), prior_(e.model, example, "model", e.threads) {
    if (e.lambda < 1.0) value_.emplace(e.value_model, example, "value-model", e.threads);
    if (!e.rollout_model.empty()) {
      try {
        rollout_ = nn::LinearPolicy::load(e.rollout_model, rollout_tag_of(example));
        has_rollout_ = true;
      } catch (const nn::NnError& err) {
        throw ConfigError(std::string("rollout-model: ") + err.what());
      }
    }
  }

  // The leaf evaluator; it points into these nets, which must outlive it.
  AlphaGoLeaf<S> leaf() const {
    using NetEval = BatchingEvaluator<S, nn::InferenceNet>;
    return AlphaGoLeaf<S>{
        {prior_.evaluator(), value_ ? std::optional<NetEval>(value_->evaluator()) : std::nullopt},
        lambda_,
        {has_rollout_ ? &rollout_ : nullptr}};
  }

 private:
  float lambda_;
  LoadedNetForSearch<S> prior_;
  std::optional<LoadedNetForSearch<S>> value_;
  nn::LinearPolicy rollout_;
  bool has_rollout_ = false;
};

// The board size a Go net was trained for. Throws ConfigError.
inline int go_size_of_net(const std::string& path, const std::string& flag) {
  try {
    return nn::load_net(path).net->config().height;
  } catch (const nn::NnError& err) {
    throw ConfigError(flag + ": " + err.what());
  }
}

// Whether the engine `e` names searches with nets (and plays only the board
// they were trained for).
inline bool searches_with_nets(const EngineSettings& e) { return engine_entry(e).uses_nets; }

// What a front end's `make(config, evaluator, keep_alive)` returns: one type
// for every evaluator.
template <class Make>
using SearchMade =
    std::invoke_result_t<Make&, const SearchConfig&, RolloutEvaluator, std::shared_ptr<const void>>;

// The searching engines, an entry each: its name in kEngines, the shipped
// 9x9 nets it plays when not given its own, and how its search is built for
// a game like `example`: `build` hands `make` the search configuration, the
// leaf evaluator and what keeps the evaluator's nets alive.
struct UctSearch {
  static constexpr std::string_view name = "uct";
  static void use_shipped_go9_nets(EngineSettings&) {}
  static void check_files_given(const EngineSettings&) {}
  template <Game S, class Make>
  static SearchMade<Make> build(const EngineSettings& e, const S&, Make& make) {
    return make(search_config_of(e), RolloutEvaluator{}, std::shared_ptr<const void>());
  }
};

// The yardstick tactics are measured by: no move filter, no root solver,
// uniform random playouts (the MCTS-solver still proves terminal wins).
struct PureMctsSearch {
  static constexpr std::string_view name = "pure-mcts";
  static void use_shipped_go9_nets(EngineSettings&) {}
  static void check_files_given(const EngineSettings&) {}
  template <Game S, class Make>
  static SearchMade<Make> build(const EngineSettings& e, const S&, Make& make) {
    SearchConfig config = search_config_of(e);
    config.game_tactics = false;
    return make(config, UniformRolloutEvaluator{}, std::shared_ptr<const void>());
  }
};

// The hand-made gomoku engine: the threat patterns' priors under PUCT, a
// leaf expanded at its first visit, its value by one threat-aware rollout.
struct ThreatsSearch {
  static constexpr std::string_view name = "threats";
  // Rollout values are noisier than a net's: more exploration pays (at 0.2 s
  // a move, 68% for 3 against the nets' 1.5, even between 3 and 6).
  static constexpr float kCPuct = 3.0f;
  static void use_shipped_go9_nets(EngineSettings&) {}
  static void check_files_given(const EngineSettings&) {}
  template <Game S, class Make>
  static SearchMade<Make> build(const EngineSettings& e, const S&, Make& make) {
    SearchConfig config = puct_config_of(e);
    if (!e.c_puct_given) config.c_puct = kCPuct;
    return make(config, HeuristicPriorRolloutEvaluator{}, std::shared_ptr<const void>());
  }
};

struct ZeroSearch {
  static constexpr std::string_view name = "zero";
  static void use_shipped_go9_nets(EngineSettings& e) {
    if (e.model.empty()) e.model = shipped_model("go9-zero.arbnn");
  }
  static void check_files_given(const EngineSettings& e) {
    if (e.model.empty()) throw ConfigError("model: --engine zero needs a weight file (--model)");
  }
  template <Game S, class Make>
  static SearchMade<Make> build(const EngineSettings& e, const S& example, Make& make) {
    check_files_given(e);
    auto net = std::make_shared<LoadedNetForSearch<S>>(e.model, example, "model", e.threads);
    return make(puct_config_of(e), net->evaluator(), std::shared_ptr<const void>(net));
  }
};

struct AlphaGoSearch {
  static constexpr std::string_view name = "alphago";
  static void use_shipped_go9_nets(EngineSettings& e) {
    // The three belong together: a policy given by hand keeps the rest as given.
    if (!e.model.empty()) return;
    const auto fill = [](std::string& field, const char* file) {
      if (field.empty()) field = shipped_model(file);
    };
    fill(e.model, "go9-alphago-sl-policy.arbnn");
    fill(e.value_model, "go9-alphago-value.arbnn");
    fill(e.rollout_model, "go9-alphago-rollout.arblin");
  }
  static void check_files_given(const EngineSettings& e) {
    if (e.model.empty())
      throw ConfigError("model: --engine alphago needs the SL policy net (--model)");
    if (e.lambda < 1.0 && e.value_model.empty())
      throw ConfigError("value-model: --engine alphago with lambda below 1 needs a value net");
  }
  template <Game S, class Make>
  static SearchMade<Make> build(const EngineSettings& e, const S& example, Make& make) {
    check_files_given(e);
    // The AlphaGo pipeline (its rollout features, its nets) is Go's; its
    // entry in kEngines says so to every front end.
    if constexpr (std::is_same_v<S, go::State>) {
      auto nets = std::make_shared<AlphaGoNets<S>>(e, example);
      return make(puct_config_of(e), nets->leaf(), std::shared_ptr<const void>(nets));
    } else {
      (void)example;
      throw ConfigError("engine alphago plays Go only");
    }
  }
};

// The registry of the searching engines: an engine name to its entry.
template <class... Engines>
struct SearchEngineRegistry {
  static_assert((is_engine(Engines::name) && ...), "every search is an engine of kEngines");

  // Builds the search `e` names, for a game like `example`, and returns
  // what `make` returns. Throws ConfigError for an engine that does not
  // search this game, or a net file that is missing, damaged or for
  // another game.
  template <Game S, class Make>
  static SearchMade<Make> build(const EngineSettings& e, const S& example, Make& make) {
    std::optional<SearchMade<Make>> made;
    ((e.engine == Engines::name && (made.emplace(Engines::build(e, example, make)), true)) || ...);
    if (!made) throw ConfigError("engine '" + e.engine + "' does not search this game");
    return std::move(*made);
  }

  static void use_shipped_go9_nets(EngineSettings& e) {
    ((e.engine == Engines::name ? Engines::use_shipped_go9_nets(e) : void()), ...);
  }

  // Throws ConfigError when the weight files `e`'s engine needs are not
  // named (whether they load is known only for a game: see build).
  static void check_files_given(const EngineSettings& e) {
    ((e.engine == Engines::name ? Engines::check_files_given(e) : void()), ...);
  }
};
using SearchEngines =
    SearchEngineRegistry<UctSearch, PureMctsSearch, ThreatsSearch, ZeroSearch, AlphaGoSearch>;

// The search the engine `e` names, built for a game like `example`; see
// SearchEngineRegistry::build. The one place an engine name becomes a search.
template <Game S, class Make>
auto make_search_engine(const EngineSettings& e, const S& example, Make&& make) {
  return SearchEngines::build(e, example, make);
}

// For 9x9 Go: the shipped nets that `e`'s engine needs and was not given
// (zero: go9-zero.arbnn; alphago: the SL policy, the value net and the
// rollout policy). Other engines are left as they are.
inline void use_shipped_go9_nets(EngineSettings& e) { SearchEngines::use_shipped_go9_nets(e); }

// The player at the board for `arbor play` and `arbor duel`.
template <Game S>
std::unique_ptr<Player<S>> make_search_bot(const EngineSettings& e, const S& example) {
  return make_search_engine(
      e, example,
      [&]<class E>(const SearchConfig& config, E evaluator, std::shared_ptr<const void> keep) {
        return std::unique_ptr<Player<S>>(
            std::make_unique<SearchBot<S, E>>(e, config, std::move(evaluator), std::move(keep)));
      });
}

}  // namespace arbor::cli
