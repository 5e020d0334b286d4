// The Stratego-lite bots. Each sees only its observation (a bot is handed
// nothing else), so none can cheat by looking at hidden ranks:
//   random  - a uniform legal move;
//   greedy  - takes known weaker pieces, keeps clear of known stronger ones;
//   pimc    - determinized UCT over dealt states;
//   ismcts  - single-observer information-set MCTS;
//   isnet   - IS-PUCT: the same tree with a policy-value net's priors and
//             values (model=FILE) in place of random expansion and rollouts;
//   net     - that net's policy alone: its most probable legal move.
// Apart from them, the oracle (UCT seeing the true state) measures how much
// the hidden ranks are worth.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "cli/options.h"
#include "cli/players.h"
#include "cli/search_engines.h"
#include "core/random_argmax.h"
#include "engine/is_puct.h"
#include "engine/ismcts.h"
#include "engine/mixed_evaluator.h"
#include "games/stratego/belief.h"
#include "games/stratego/state.h"

namespace arbor::cli {

// The searchers' exploration when none is given: SO-ISMCTS's is its best
// against PIMC in 400-game matches (0.3-0.8 all beat sqrt 2 by 5-10 points).
inline constexpr double kPimcExploration = 1.41421356, kIsmctsExploration = 0.4;
// IS-PUCT's c_puct when none is given: its best against PIMC at 25 ms a
// move (400 games each with the shipped net: 1.0 scored 66.9%, 0.5-0.7
// 61-62%, 1.5 64.2%, 2.5-4 63-64%).
inline constexpr double kIsPuctExploration = 1.0;

struct StrategoBotSettings {
  std::string kind = "ismcts";
  int playouts = 1000;            // iterations of a search
  double seconds = 0;             // above 0: a search's time a move instead
  int determinizations = 8;       // PIMC
  int rollout_depth = 20;         // plies before the material value
  bool informed_rollouts = true;  // the game's capture-first playout moves, or uniform ones
  double c_uct = 0;     // UCB1 exploration on values in [0, 1] (isnet: c_puct); 0: the bot's own
  std::string model{};  // isnet and net: the weight file
  // isnet: a leaf's value mixes the net's v with a cut-off rollout's z by
  // lambda, as AlphaGo did: (1 - lambda) v + lambda z; 0: the net alone.
  double lambda = 0;
  // isnet: an untried move's value below its parent's (for the player
  // choosing), and the deals a node of the opponent's is evaluated on
  // before the tree grows below it (engine/is_puct.h).
  double fpu_reduction = kIsPuctFpuReduction;
  int opponent_deals = 1;
  bool sighted_opponent = false;  // SO-ISMCTS: the tree's opponent chooses by its moving piece
  // Self-play's exploration (ismcts, isnet): in the game's first
  // `explore_plies` plies the move is drawn in proportion to the root
  // visits, not the most visited; isnet mixes Dirichlet noise into its root
  // priors by `root_noise`.
  int explore_plies = 0;
  double root_noise = 0;
  // PIMC and SO-ISMCTS: deal the Bomb and Flag by how long each piece has
  // stood still (games/stratego/belief.h), with this strength; 0: by the
  // counts alone.
  double stillness = 0;
  // PIMC, SO-ISMCTS and isnet: deal every hidden rank by a conduct belief
  // learned from games (`arbor belief-train`), this table; empty: none.
  std::string belief{};
  // How the game's setups are drawn, which both sides know: the searchers
  // deal only armies such a setup can have placed.
  stratego::State::Setups setups = stratego::State::Setups::kUniform;
  std::uint64_t seed = 1;
};

// The leaf values of the searchers: cut-off rollouts, then material.
inline CutoffRolloutEvaluator<stratego::State> rollouts(const StrategoBotSettings& s) {
  return {s.rollout_depth, s.informed_rollouts};
}

// The UCT that PIMC runs on each deal.
inline SearchConfig uct_config(const StrategoBotSettings& s) {
  SearchConfig c;
  c.rule = SelectionRule::kUcb1;
  c.c_uct = static_cast<float>(s.c_uct > 0 ? s.c_uct : kPimcExploration);
  c.max_memory = std::size_t{64} << 20;
  return c;
}

// The searchers' move: the most visited, or in a game's first
// `explore_plies` plies one drawn in proportion to the visits.
inline Action searched_move(Action most_visited, const std::vector<std::pair<Action, int>>& visits,
                            int ply, int explore_plies, Rng& rng) {
  if (ply >= explore_plies) return most_visited;
  long total = 0;
  for (const auto& [a, n] : visits) total += n;
  if (total <= 0) return most_visited;
  long pick = static_cast<long>(rng.uniform(static_cast<std::uint32_t>(total)));
  for (const auto& [a, n] : visits)
    if ((pick -= n) < 0) return a;
  return most_visited;
}

// The deals a searcher draws from its observation: by the stillness
// belief, or by a learned conduct belief when the settings name one.
class StrategoDeals {
 public:
  explicit StrategoDeals(const StrategoBotSettings& s)
      : setups_(s.setups), stillness_(s.stillness) {
    if (s.belief.empty()) return;
    try {
      conduct_ = stratego::ConductBelief::load(s.belief);
    } catch (const std::runtime_error& e) {
      throw ConfigError("bot " + s.kind + ": belief: " + e.what());
    }
  }
  // Once a turn, before the search.
  void observe(const stratego::Observation& obs) {
    if (conduct_)
      conduct_->observe(obs, setups_);
    else
      stillness_.observe(obs);
  }
  stratego::State deal(const stratego::Observation& obs, Rng& rng) const {
    return conduct_ ? conduct_->deal(obs, rng) : stillness_.deal(obs, rng, setups_);
  }

 private:
  stratego::State::Setups setups_;
  stratego::StillnessBelief stillness_;
  std::optional<stratego::ConductBelief> conduct_;
};

class StrategoBot {
 public:
  virtual ~StrategoBot() = default;
  virtual Action choose(const stratego::Observation& obs) = 0;
  // The root visits of the last choice's search (a net's policy target);
  // empty for a bot that does not search one tree.
  virtual std::vector<std::pair<Action, int>> last_visits() const { return {}; }
  // That search's value of the position for the bot, in [-1, 1] (a value
  // target's other half); 0 for a bot that does not search one tree.
  virtual double last_root_value() const { return 0; }
};

class RandomStrategoBot final : public StrategoBot {
 public:
  explicit RandomStrategoBot(std::uint64_t seed) : rng_(seed) {}
  Action choose(const stratego::Observation& obs) override {
    // Legal moves depend on positions only, which the observation holds.
    const stratego::State s = stratego::State::deal(obs, rng_);
    ActionList moves;
    s.legal_actions(moves);
    return moves[rng_.uniform(static_cast<std::uint32_t>(moves.size()))];
  }

 private:
  Rng rng_;
};

// One ply of expectation over the belief: an attack is worth its average
// result over dealt states (taking the Flag most of all), other moves a
// little for going forward, and a move next to a known stronger enemy
// loses the mover's value; ties at random.
class GreedyStrategoBot final : public StrategoBot {
 public:
  explicit GreedyStrategoBot(std::uint64_t seed) : rng_(seed) {}
  Action choose(const stratego::Observation& obs) override {
    using namespace stratego;
    std::vector<State> deals;
    for (int k = 0; k < 16; ++k) deals.push_back(State::deal(obs, rng_));
    ActionList moves;
    deals[0].legal_actions(moves);
    RandomArgmax best(rng_);
    Action pick = moves[0];
    for (Action a : moves) {
      const int from = a / kCells, to = a % kCells;
      const Rank mine = obs.cells[static_cast<std::size_t>(from)].rank;
      double score = 0;
      if (obs.cells[static_cast<std::size_t>(to)].owner >= 0) {
        for (const State& d : deals) {
          const Rank theirs = d.at(to).rank;
          const int o = combat(mine, theirs);
          score += (theirs == kFlag ? 100.0
                    : o > 0         ? piece_value(theirs)
                    : o < 0         ? -piece_value(mine)
                                    : piece_value(theirs) - piece_value(mine)) /
                   static_cast<double>(deals.size());
        }
      }
      // Otherwise forward, towards the enemy's pieces (and its Flag).
      const int ahead = (to / kSize - from / kSize) * (obs.player == 0 ? 1 : -1);
      score += 0.1 * ahead;
      // Squares next to a known stronger enemy are to be avoided.
      for (int dir = 0; dir < 4; ++dir) {
        const int r = to / kSize + (dir == 0) - (dir == 1),
                  c = to % kSize + (dir == 2) - (dir == 3);
        if (r < 0 || r >= kSize || c < 0 || c >= kSize) continue;
        const Piece& n = obs.cells[static_cast<std::size_t>(r * kSize + c)];
        if (n.owner == 1 - obs.player && n.rank != kNoRank && n.rank != kBomb && n.rank != kFlag &&
            combat(n.rank, mine) > 0)
          score -= piece_value(mine);
      }
      if (best.offer(score)) pick = a;
    }
    return pick;
  }

 private:
  Rng rng_;
};

class PimcStrategoBot final : public StrategoBot {
 public:
  explicit PimcStrategoBot(const StrategoBotSettings& s) : s_(s), rng_(s.seed), deals_(s) {}
  Action choose(const stratego::Observation& obs) override {
    deals_.observe(obs);
    const Deal<stratego::State> deal = [&obs, this](Rng& r) { return deals_.deal(obs, r); };
    return pimc_search<stratego::State>(deal, s_.determinizations, s_.playouts, uct_config(s_),
                                        rollouts(s_), rng_, s_.seconds);
  }

 private:
  StrategoBotSettings s_;
  Rng rng_;
  StrategoDeals deals_;
};

class IsmctsStrategoBot final : public StrategoBot {
 public:
  explicit IsmctsStrategoBot(const StrategoBotSettings& s)
      : s_(s),
        rng_(s.seed),
        search_(rollouts(s), s.c_uct > 0 ? s.c_uct : kIsmctsExploration, s.sighted_opponent),
        deals_(s) {}
  Action choose(const stratego::Observation& obs) override {
    deals_.observe(obs);
    const Deal<stratego::State> deal = [&obs, this](Rng& r) { return deals_.deal(obs, r); };
    const Action best = search_.search(deal, s_.playouts, rng_, s_.seconds);
    return searched_move(best, search_.root_visits(), obs.ply, s_.explore_plies, rng_);
  }
  std::vector<std::pair<Action, int>> last_visits() const override { return search_.root_visits(); }
  double last_root_value() const override { return search_.root_value(); }

 private:
  StrategoBotSettings s_;
  Rng rng_;
  SoIsmcts<stratego::State, CutoffRolloutEvaluator<stratego::State>> search_;
  StrategoDeals deals_;
};

// A cut-off rollout as the leaf mix's rollout (engine/mixed_evaluator.h).
struct StrategoRollout {
  CutoffRolloutEvaluator<stratego::State> playout;
  Returns operator()(const stratego::State& s, Rng& rng) const { return playout.rollout(s, rng); }
};

// The learned bots: a policy-value net on the mover's observation planes
// (stratego::State::encode), searched by IS-PUCT over the same deals as
// SO-ISMCTS, or its policy alone.
class NetStrategoBot final : public StrategoBot {
 public:
  NetStrategoBot(const StrategoBotSettings& s, bool search)
      : s_(s),
        rng_(s.seed),
        net_(std::make_unique<LoadedNetForSearch<stratego::State>>(s.model, stratego::State{},
                                                                   "bot " + s.kind + ": model")),
        search_(Leaf{net_->evaluator(), static_cast<float>(s.lambda), StrategoRollout{rollouts(s)}},
                s.c_uct > 0 ? s.c_uct : kIsPuctExploration, s.fpu_reduction),
        searches_(search),
        deals_(s) {
    search_.set_root_noise(static_cast<float>(s.root_noise));
    search_.set_opponent_deals(s.opponent_deals);
  }
  Action choose(const stratego::Observation& obs) override {
    deals_.observe(obs);
    player_ = obs.player;
    const Deal<stratego::State> deal = [&obs, this](Rng& r) { return deals_.deal(obs, r); };
    if (searches_) {
      const Action best = search_.search(deal, s_.playouts, rng_, s_.seconds);
      return searched_move(best, search_.root_visits(), obs.ply, s_.explore_plies, rng_);
    }
    // The planes are the mover's observation: any deal gives the same.
    const stratego::State s = deal(rng_);
    ActionList moves;
    s.legal_actions(moves);
    std::vector<float> priors(moves.size());
    auto evaluator = net_->evaluator();
    evaluator.evaluate(s, moves, priors, rng_);
    return moves[static_cast<std::size_t>(std::max_element(priors.begin(), priors.end()) -
                                          priors.begin())];
  }
  std::vector<std::pair<Action, int>> last_visits() const override {
    if (!searches_) return {};
    return search_.root_visits();
  }
  double last_root_value() const override { return searches_ ? search_.root_value(player_) : 0.0; }

 private:
  using Leaf = MixedEvaluator<LoadedNetForSearch<stratego::State>::Eval, StrategoRollout>;
  StrategoBotSettings s_;
  Rng rng_;
  std::unique_ptr<LoadedNetForSearch<stratego::State>> net_;  // outlives the search's evaluator
  IsPuct<stratego::State, Leaf> search_;
  bool searches_;
  int player_ = 0;  // the last choice's mover
  StrategoDeals deals_;
};

// Not a player: UCT on the true state, the opponent's hidden ranks in
// sight. What it scores against a bot is what the hidden information is
// worth to these searches there: the ceiling for the fair bots, which see
// less and search no better. So it is handed the state, and only
// `arbor match` seats it.
class OracleStrategoBot {
 public:
  explicit OracleStrategoBot(const StrategoBotSettings& s) : s_(s), rng_(s.seed) {}
  Action choose(const stratego::State& truth) {
    // One deal, and it is the truth: plain UCT with PIMC's settings.
    const Deal<stratego::State> deal = [&truth](Rng&) { return truth; };
    return pimc_search<stratego::State>(deal, 1, s_.playouts, uct_config(s_), rollouts(s_), rng_,
                                        s_.seconds);
  }

 private:
  StrategoBotSettings s_;
  Rng rng_;
};

// Throws ConfigError for an unknown kind.
inline std::unique_ptr<StrategoBot> make_stratego_bot(const StrategoBotSettings& s) {
  if (s.kind == "random") return std::make_unique<RandomStrategoBot>(s.seed);
  if (s.kind == "greedy") return std::make_unique<GreedyStrategoBot>(s.seed);
  if (s.kind == "pimc") return std::make_unique<PimcStrategoBot>(s);
  if (s.kind == "ismcts" || s.kind == "uct") return std::make_unique<IsmctsStrategoBot>(s);
  if (s.kind == "isnet" || s.kind == "net") {
    if (s.model.empty())
      throw ConfigError("bot " + s.kind + ": a net needs its weight file (model=FILE)");
    return std::make_unique<NetStrategoBot>(s, s.kind == "isnet");
  }
  if (s.kind == "oracle")
    throw ConfigError("the oracle sees the hidden ranks: only `arbor match` seats it");
  throw ConfigError("no Stratego bot '" + s.kind + "' (random, greedy, pimc, ismcts, isnet, net)");
}

// A bot as a Player, for `arbor play` and `arbor duel`: it is given the
// state, and passes on only the mover's observation.
class StrategoPlayer final : public Player<stratego::State> {
 public:
  explicit StrategoPlayer(const StrategoBotSettings& s) : bot_(make_stratego_bot(s)) {}
  Action choose(const stratego::State& state) override {
    return bot_->choose(state.observation(state.to_move()));
  }

 private:
  std::unique_ptr<StrategoBot> bot_;
};

}  // namespace arbor::cli
