// Net-backed players at the board, the tree kept between moves: Arbor-Zero
// (PUCT with a trained policy-value net, --engine zero --model FILE) and
// AlphaGo-style search (--engine alphago), for `arbor play` and `arbor duel`.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "cli/options.h"
#include "cli/players.h"
#include "cli/zero_run.h"
#include "engine/batching_evaluator.h"
#include "engine/mixed_evaluator.h"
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

// PUCT with a net-backed evaluator, the tree kept between moves.
template <Game S, class E>
class PuctPlayer : public Player<S> {
 public:
  Action choose(const S& state) override { return choose(state, settings_.seconds); }

  // The move within a time budget of the caller's (a protocol's clock) as
  // well as the settings' own playout limit; 0 seconds: no time limit.
  Action choose(const S& state, double seconds) {
    if (!synced_ || !(mcts_->root_state().hash() == state.hash())) mcts_->set_root(state);
    SearchLimits limits;
    limits.playouts = settings_.playouts;
    limits.seconds = seconds;
    last_ = mcts_->search(limits);
    synced_ = true;
    return last_.best_action();
  }

  void observe(const S& before, Action action) override {
    if (synced_ && mcts_->root_state().hash() == before.hash()) {
      mcts_->advance(action);
    } else {
      synced_ = false;
    }
  }

  std::string describe_last() const override {
    if (last_.children.empty()) return {};
    const ChildInfo& best = last_.children.front();
    return std::to_string(best.visits) + " of " + std::to_string(last_.playouts) +
           " visits, value " + std::to_string(static_cast<int>(50.0f * (best.q + 1.0f))) + "%";
  }

 protected:
  explicit PuctPlayer(const EngineSettings& e) : settings_(e) {}
  // Called by the derived constructor once its nets are loaded.
  void start(E evaluator) {
    SearchConfig c = search_config_of(settings_);
    c.rule = SelectionRule::kPuct;
    c.expand_visits = 0;
    mcts_ = std::make_unique<Mcts<S, E>>(c, std::move(evaluator));
  }
  // The derived class owns the nets; the search goes first.
  void stop() { mcts_.reset(); }

 private:
  EngineSettings settings_;
  std::unique_ptr<Mcts<S, E>> mcts_;
  SearchSummary last_;
  bool synced_ = false;
};

template <Game S>
class ZeroPlayer final : public PuctPlayer<S, BatchingEvaluator<S, nn::InferenceNet>> {
 public:
  ZeroPlayer(const EngineSettings& e, const S& example)
      : PuctPlayer<S, BatchingEvaluator<S, nn::InferenceNet>>(e),
        net_(model_of(e), example, "model") {
    this->start(net_.evaluator());
  }
  ~ZeroPlayer() override { this->stop(); }

 private:
  static const std::string& model_of(const EngineSettings& e) {
    if (e.model.empty()) throw ConfigError("model: --engine zero needs a weight file (--model)");
    return e.model;
  }
  LoadedNetForSearch<S> net_;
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

template <Game S>
class AlphaGoPlayer final : public PuctPlayer<S, AlphaGoLeaf<S>> {
 public:
  AlphaGoPlayer(const EngineSettings& e, const S& example)
      : PuctPlayer<S, AlphaGoLeaf<S>>(e), nets_(e, example) {
    this->start(nets_.leaf());
  }
  ~AlphaGoPlayer() override { this->stop(); }

 private:
  AlphaGoNets<S> nets_;
};

// The board size a Go net was trained for. Throws ConfigError.
inline int go_size_of_net(const std::string& path, const std::string& flag) {
  try {
    return nn::load_net(path).net->config().height;
  } catch (const nn::NnError& err) {
    throw ConfigError(flag + ": " + err.what());
  }
}

}  // namespace arbor::cli
