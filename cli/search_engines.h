// The engines that search, built in one place for every front end: UCT with
// rollouts (--engine uct), Arbor-Zero (PUCT with a trained policy-value net,
// --engine zero --model FILE) and AlphaGo-style search (--engine alphago:
// the SL policy's priors, the value net and rollouts mixed by lambda).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <type_traits>

#include "cli/options.h"
#include "cli/players.h"
#include "cli/zero_run.h"
#include "engine/batching_evaluator.h"
#include "engine/mixed_evaluator.h"
#include "games/go/state.h"
#include "nn/inference.h"
#include "nn/linear_policy.h"

namespace arbor::cli {

// A weight file loaded for search: checked against the game, with its
// inference net and a one-position queue. The evaluators it hands out
// share the queue, so a search using them must be destroyed first.
template <Game S>
class LoadedNetForSearch {
 public:
  using Eval = BatchingEvaluator<S, nn::InferenceNet>;

  // Throws ConfigError (naming `flag`) when the file is missing, damaged
  // or for another game.
  LoadedNetForSearch(const std::string& path, const S& example, const std::string& flag) {
    try {
      loaded_ = nn::load_net(path);
      const PlaneShape p = example.plane_shape();
      nn::check_compatible(loaded_, path, p.planes, p.height, p.width, example.num_actions(),
                           tag_of(example));
    } catch (const nn::NnError& err) {
      throw ConfigError(flag + ": " + err.what());
    }
    inf_ = std::make_unique<nn::InferenceNet>(*loaded_.net, 1);
    queue_ = std::make_shared<BatchQueue<nn::InferenceNet>>(
        *inf_, BatchingConfig{1, std::chrono::microseconds(0), false});
  }
  Eval evaluator() const { return Eval(queue_, true); }

 private:
  nn::LoadedNet loaded_;
  std::unique_ptr<nn::InferenceNet> inf_;
  std::shared_ptr<BatchQueue<nn::InferenceNet>> queue_;  // destroyed before inf_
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

// The three files of AlphaGo-style search, loaded and checked against the
// game: the SL policy net, the value net (needed unless lambda is 1) and
// the fast rollout policy (optional: random rollouts without it).
template <Game S>
class AlphaGoNets {
 public:
  AlphaGoNets(const EngineSettings& e, const S& example)
      : lambda_(static_cast<float>(e.lambda)), prior_(checked(e), example, "model") {
    if (e.lambda < 1.0) value_.emplace(e.value_model, example, "value-model");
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
  static const std::string& checked(const EngineSettings& e) {
    if (e.model.empty())
      throw ConfigError("model: --engine alphago needs the SL policy net (--model)");
    if (e.lambda < 1.0 && e.value_model.empty())
      throw ConfigError("value-model: --engine alphago with lambda below 1 needs a value net");
    return e.model;
  }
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
inline bool searches_with_nets(const EngineSettings& e) {
  return e.engine == "zero" || e.engine == "alphago";
}

// Builds the search the engine `e` names, for a game like `example`, and
// hands its parts to `make(config, evaluator, keep_alive)` (keep_alive
// holds the nets the evaluator points into); returns what `make` returns,
// which must be one type for every evaluator. The one place an engine name
// becomes a search. Throws ConfigError for an engine that does not search
// this game, or a net file that is missing, damaged or for another game.
template <Game S, class Make>
auto make_search_engine(const EngineSettings& e, const S& example, Make&& make) {
  if (e.engine == "zero") {
    if (e.model.empty()) throw ConfigError("model: --engine zero needs a weight file (--model)");
    auto net = std::make_shared<LoadedNetForSearch<S>>(e.model, example, "model");
    return make(puct_config_of(e), net->evaluator(), std::shared_ptr<const void>(net));
  }
  if (e.engine == "alphago") {
    // The AlphaGo pipeline (its rollout features, its nets) is Go's.
    if constexpr (std::is_same_v<S, go::State>) {
      auto nets = std::make_shared<AlphaGoNets<S>>(e, example);
      return make(puct_config_of(e), nets->leaf(), std::shared_ptr<const void>(nets));
    } else {
      throw ConfigError("engine alphago plays Go only");
    }
  }
  if (e.engine != "uct") throw ConfigError("engine '" + e.engine + "' does not search this game");
  return make(search_config_of(e), RolloutEvaluator{}, std::shared_ptr<const void>());
}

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
