// The built-in players that `arbor play` and `arbor duel` put at the board:
// uniform random, and UCT with rollouts (tree reuse between moves).
#pragma once

#include <memory>
#include <string>

#include "engine/mcts.h"

namespace arbor::cli {

struct EngineSettings {
  std::string engine = "uct";  // uct | random
  int playouts = 10000;        // per move; 0: no playout limit
  double seconds = 0.0;        // per move; 0: no time limit
  int threads = 1;
  double c_uct = 1.4142135623730951;
  bool c_uct_given = false;  // set by the user: the Stratego bots otherwise keep their own
  int expand_visits = 1;
  std::int64_t max_memory_mb = 1024;
  std::int64_t seed = 1;
  std::string model;          // zero: the weight file; alphago: the SL policy net
  std::string value_model;    // alphago: the value net
  std::string rollout_model;  // alphago: the fast rollout policy
  double lambda = 0.5;        // alphago: the rollout's share of a leaf's value
};

// The search configuration an engine's settings describe (UCT, rollouts).
inline SearchConfig search_config_of(const EngineSettings& e) {
  SearchConfig c;
  c.rule = SelectionRule::kUcb1;
  c.c_uct = static_cast<float>(e.c_uct);
  c.expand_visits = e.expand_visits;
  c.threads = e.threads;
  c.max_memory = static_cast<std::size_t>(e.max_memory_mb) << 20;
  c.seed = static_cast<std::uint64_t>(e.seed);
  return c;
}

template <Game S>
class Player {
 public:
  virtual ~Player() = default;
  // The move for `state` (which is not terminal).
  virtual Action choose(const S& state) = 0;
  // A move was played (by either side); engines may keep their tree.
  virtual void observe(const S& /*before*/, Action /*action*/) {}
  virtual std::string describe_last() const { return {}; }
};

// Uniform over the legal moves, or over the game's candidate moves where it
// names them (gomoku: the cells within two of a stone).
template <Game S>
class RandomPlayer final : public Player<S> {
 public:
  explicit RandomPlayer(std::uint64_t seed) : rng_(seed) {}
  Action choose(const S& state) override {
    ActionList actions;
    if constexpr (requires { state.candidate_actions(actions); }) {
      state.candidate_actions(actions);
    } else {
      state.legal_actions(actions);
    }
    return actions[rng_.uniform(static_cast<std::uint32_t>(actions.size()))];
  }

 private:
  Rng rng_;
};

template <Game S>
class UctPlayer final : public Player<S> {
 public:
  explicit UctPlayer(const EngineSettings& e)
      : settings_(e), mcts_(search_config_of(e), RolloutEvaluator{}) {}

  Action choose(const S& state) override {
    if (!synced_ || !(mcts_.root_state().hash() == state.hash())) mcts_.set_root(state);
    SearchLimits limits;
    limits.playouts = settings_.playouts;
    limits.seconds = settings_.seconds;
    last_ = mcts_.search(limits);
    synced_ = true;
    return last_.best_action();
  }

  void observe(const S& before, Action action) override {
    if (synced_ && mcts_.root_state().hash() == before.hash()) {
      mcts_.advance(action);
    } else {
      synced_ = false;
    }
  }

  std::string describe_last() const override {
    if (last_.children.empty()) return {};
    const ChildInfo& best = last_.children.front();
    std::string s = std::to_string(best.visits) + " of " + std::to_string(last_.playouts) +
                    " playouts, win rate " +
                    std::to_string(static_cast<int>(50.0f * (best.q + 1.0f))) + "%";
    if (best.proven > 0) s += ", a proven win";
    if (best.proven < 0) s += ", every move loses";
    return s;
  }

 private:
  EngineSettings settings_;
  Mcts<S, RolloutEvaluator> mcts_;
  SearchSummary last_;
  bool synced_ = false;
};

template <Game S>
std::unique_ptr<Player<S>> make_player(const EngineSettings& e) {
  if (e.engine == "random")
    return std::make_unique<RandomPlayer<S>>(static_cast<std::uint64_t>(e.seed));
  return std::make_unique<UctPlayer<S>>(e);
}

}  // namespace arbor::cli
