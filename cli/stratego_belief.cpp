// `arbor belief-train`: the Stratego conduct belief (games/stratego/belief.h)
// learned from a store's games, each replayed from the armies its seed
// dealt; the newest games held out to measure it against the uniform deal.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include "cli/command.h"
#include "cli/options.h"
#include "cli/zero_run.h"
#include "games/stratego/belief.h"
#include "selfplay/store.h"

namespace arbor::cli {
namespace {

struct BeliefTrainConfig {
  std::string db;
  std::string out;
  int holdout = 200;
};

struct HeldOut {
  double learned = 0, uniform = 0, top_learned = 0, top_uniform = 0;
  long pieces = 0;
};

// Each hidden enemy piece at each of its enemy's turns: the log-loss of its
// true rank and whether the most likely rank is it, for both beliefs.
void score_game(const stratego::ConductBelief& learned, const stratego::State& start,
                const std::vector<int>& moves, HeldOut& h) {
  using stratego::State;
  std::array<stratego::ConductBelief, 2> a{learned, learned}, u;
  State s = start;
  for (std::size_t ply = 0; ply < moves.size() && !s.is_terminal(); ++ply) {
    const int me = s.to_move();
    const stratego::Observation o = s.observation(me);
    auto& bl = a[static_cast<std::size_t>(me)];
    auto& bu = u[static_cast<std::size_t>(me)];
    bl.observe(o, State::Setups::kGuarded);
    bu.observe(o, State::Setups::kGuarded);
    const auto pl = bl.marginals(), pu = bu.marginals();
    for (int c = 0; c < stratego::kCells; ++c) {
      const stratego::Piece& seen = o.cells[static_cast<std::size_t>(c)];
      if (seen.owner != 1 - me || seen.rank != stratego::kNoRank) continue;
      const auto r = static_cast<std::size_t>(stratego::rank_index(s.at(c).rank));
      const auto& ml = pl[static_cast<std::size_t>(c)];
      const auto& mu = pu[static_cast<std::size_t>(c)];
      h.learned -= std::log(std::max(ml[r], 1e-12));
      h.uniform -= std::log(std::max(mu[r], 1e-12));
      h.top_learned += std::max_element(ml.begin(), ml.end()) - ml.begin() == static_cast<long>(r);
      h.top_uniform += std::max_element(mu.begin(), mu.end()) - mu.begin() == static_cast<long>(r);
      ++h.pieces;
    }
    if (!s.is_legal(moves[ply])) break;
    s.apply(moves[ply]);
  }
}

int belief_train(const BeliefTrainConfig& cfg) {
  auto store = selfplay::open_store_read_only(cfg.db);
  std::vector<std::pair<std::uint64_t, std::vector<int>>> games;
  std::int64_t after = 0;
  while (true) {
    const auto batch = store->games_after(after, 500);
    if (batch.empty()) break;
    for (const auto& [id, g] : batch) {
      after = id;
      if (g.source == selfplay::kStrategoSource) games.emplace_back(g.seed, g.moves);
    }
  }
  if (static_cast<int>(games.size()) <= cfg.holdout)
    throw ConfigError("belief-train: " + std::to_string(games.size()) +
                      " Stratego games in the store, not more than --holdout " +
                      std::to_string(cfg.holdout));
  const std::size_t fit = games.size() - static_cast<std::size_t>(cfg.holdout);
  stratego::ConductCounts counts;
  for (std::size_t i = 0; i < fit; ++i)
    counts.add_game(stratego_game_start(games[i].first), games[i].second);
  const stratego::ConductBelief belief(counts.likelihoods());
  HeldOut h;
  for (std::size_t i = fit; i < games.size(); ++i)
    score_game(belief, stratego_game_start(games[i].first), games[i].second, h);
  {
    std::ofstream out(cfg.out);
    belief.save(out);
    if (!out) throw ConfigError("out: cannot write " + cfg.out);
  }
  const double n = static_cast<double>(std::max(1L, h.pieces));
  std::printf(
      "belief-train: %zu games fitted (%ld pieces), %d held out (%ld pieces)\n"
      "held out, per hidden piece: log-loss %.4f nats learned, %.4f uniform; most likely rank "
      "right %.1f%% learned, %.1f%% uniform\nwrote %s\n",
      fit, counts.pieces(), cfg.holdout, h.pieces, h.learned / n, h.uniform / n,
      100.0 * h.top_learned / n, 100.0 * h.top_uniform / n, cfg.out.c_str());
  return 0;
}

}  // namespace

Command add_belief_train_command(CLI::App& parent) {
  CLI::App* app = add_subcommand(parent, "belief-train",
                                 "Learn the Stratego conduct belief from a store's games; reports "
                                 "held-out log-loss against the uniform deal");
  auto cfg = std::make_shared<BeliefTrainConfig>();
  auto opts = std::make_shared<Options>(*app);
  opts->add("db", &cfg->db,
            "The store whose Stratego games are learned from (SQLite or postgresql://)");
  opts->add("out", &cfg->out, "The belief table to write");
  opts->add("holdout", &cfg->holdout, "The newest games held out to measure the belief", 1,
            1'000'000);
  return {app, [=] {
            opts->resolve();
            if (opts->print_config_if_requested()) return 0;
            if (cfg->db.empty() || cfg->out.empty())
              throw ConfigError("belief-train: --db and --out are needed");
            return run_reporting_errors("belief-train", [&] { return belief_train(*cfg); });
          }};
}

}  // namespace arbor::cli
