// The players that `arbor play` and `arbor duel` put at the board: uniform
// random, and a search (cli/search_engines.h builds the one an engine
// setting names).
#pragma once

#include <memory>
#include <string>

#include "cli/search_options.h"
#include "engine/search_player.h"

namespace arbor::cli {

// What picks and limits an engine, besides the knobs of its search.
struct EngineSettings : SearchOptions {
  std::string engine = "uct";  // uct | random | zero | alphago (Stratego: its bots)
  int playouts = 10000;        // per move; 0: no playout limit
  double seconds = 0.0;        // per move; 0: no time limit
  bool c_uct_given = false;    // set by the user: the Stratego bots otherwise keep their own
  bool c_puct_given = false;   // set by the user: the threats engine otherwise keeps its own
  std::string model;           // zero: the weight file; alphago: the SL policy net
  std::string value_model;     // alphago: the value net
  std::string rollout_model;   // alphago: the fast rollout policy
  double lambda = 0.5;         // alphago: the rollout's share of a leaf's value
};

// The search configuration of an engine: UCB1 for UCT with rollouts, PUCT
// for the engines whose evaluator gives priors (zero, alphago), which
// expand a leaf at its first visit: one evaluation gives its value and
// the priors of its children.
inline SearchConfig search_config_of(const EngineSettings& e) {
  return search_config_of(e, SelectionRule::kUcb1);
}
inline SearchConfig puct_config_of(const EngineSettings& e) {
  SearchConfig c = search_config_of(e, SelectionRule::kPuct);
  c.expand_visits = 0;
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

// A search at the board (UCT, Arbor-Zero, AlphaGo-style: the evaluator
// says which): the settings' playout and time limits, the tree kept
// between moves.
template <Game S, class E>
class SearchBot final : public Player<S> {
 public:
  SearchBot(const EngineSettings& e, const SearchConfig& config, E evaluator,
            std::shared_ptr<const void> keep_alive)
      : settings_(e), search_(config, std::move(evaluator), std::move(keep_alive)) {}

  Action choose(const S& state) override {
    search_.sync(state);
    SearchLimits limits;
    limits.playouts = settings_.playouts;
    limits.seconds = settings_.seconds;
    return search_.search(limits).best_action();
  }
  void observe(const S& before, Action action) override { search_.observe(before, action); }
  std::string describe_last() const override { return search_.describe(); }

 private:
  EngineSettings settings_;
  SearchPlayer<S, E> search_;
};

}  // namespace arbor::cli
