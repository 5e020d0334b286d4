// AlphaGo's value net and its data: one position a game (SL moves, one
// random move, the RL policy to the end), z regressed on them.
//   arbor value-games --db run.sqlite --games N
//   arbor value-train --db run.sqlite --steps S [--rollouts R]
#include <chrono>
#include <cstdio>
#include <sstream>

#include "cli/alphago/run.h"
#include "engine/rollout.h"
#include "nn/linear_policy.h"
#include "selfplay/policy_games.h"

namespace arbor::cli {
namespace alphago {
namespace {

struct ValueGamesConfig {
  int games = 10;
};

void bind_value_games(Options& o, ValueGamesConfig& c) {
  o.add("games", &c.games, "Games to add (one position each)", 1, 10'000'000);
}

struct ValueTrainConfig : TrainRecipe {
  int rollouts = 32;  // per held-out position, for the rollout-only estimate
};

void bind_value_train(Options& o, ValueTrainConfig& c) {
  add_train_recipe(o, c);
  o.add("rollouts", &c.rollouts,
        "Rollouts of the fast rollout policy per held-out position, for the rollout-only "
        "estimate the value net is set against (0: none)",
        0, 1'000'000);
}

// AlphaGo's value-net data, one position per game so that the positions
// are not correlated: the SL policy plays a random number U of moves, one
// uniformly random legal move follows, and the RL policy plays both sides
// to the end; the position after the random move is stored with z.
int value_games(selfplay::Store& store, const Run& run, const ValueGamesConfig& c) {
  const go::State start = start_of(run);
  std::optional<LoadedModel> sl = newest_of(store, start, "sl-policy");
  std::optional<LoadedModel> rl = newest_of(store, start, "rl-policy");
  if (!sl || !rl)
    throw selfplay::StoreError(
        "the value net's games need the SL and the RL policy (run "
        "sl-train and rl-policy first)");
  nn::InferenceNet sl_net(*sl->net.net, 1), rl_net(*rl->net.net, 1);
  const std::int64_t done = store.game_count(selfplay::kValueSource);
  const int area = run.size * run.size;
  int stored = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t k = done; k < done + c.games; ++k) {
    const std::uint64_t seed =
        static_cast<std::uint64_t>(run.seed) * 1'000'003ULL + static_cast<std::uint64_t>(k);
    Rng rng(seed);
    // A game that ends before its sampled position is played again.
    for (int attempt = 0; attempt < 100; ++attempt) {
      const int u = static_cast<int>(rng.uniform(static_cast<std::uint32_t>(area)));
      go::State s = start;
      std::vector<int> moves;
      while (!s.is_terminal() && static_cast<int>(moves.size()) < u) {
        const Action a = selfplay::sample_policy_move(s, sl_net, rng);
        s.apply(a);
        moves.push_back(a);
      }
      if (s.is_terminal()) continue;
      ActionList legal;
      selfplay::policy_candidates(s, legal);
      const Action random_move = legal[rng.uniform(static_cast<std::uint32_t>(legal.size()))];
      s.apply(random_move);
      moves.push_back(random_move);
      if (s.is_terminal()) continue;
      const int ply = static_cast<int>(moves.size());
      while (!s.is_terminal()) {
        const Action a = selfplay::sample_policy_move(s, rl_net, rng);
        s.apply(a);
        moves.push_back(a);
      }
      const Returns r = s.returns();
      selfplay::GameRecord g;
      g.source = selfplay::kValueSource;
      g.worker = "sl " + sl->row.path + " / rl " + rl->row.path;
      g.seed = seed;
      g.result = r[0];
      g.moves = moves;
      selfplay::SampleRecord sample;
      sample.ply = ply;
      sample.to_move = ply % 2;
      sample.z = r[static_cast<std::size_t>(ply % 2)];
      sample.policy = {{moves[static_cast<std::size_t>(ply)], 1.0f}};
      g.samples.push_back(sample);
      store.add_game(g);
      ++stored;
      break;
    }
  }
  std::printf("value-games: %d games (one position each) in %.1f s; the store has %lld\n", stored,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              static_cast<long long>(store.game_count(selfplay::kValueSource)));
  return 0;
}

// The store's newest fast rollout policy that loads for this board, or
// nullopt (a damaged file is skipped with a warning).
std::optional<nn::LinearPolicy> newest_rollout_policy(selfplay::Store& store,
                                                      const go::State& start) {
  const auto rows = store.models("rollout");
  for (auto it = rows.rbegin(); it != rows.rend(); ++it) {
    try {
      return nn::LinearPolicy::load(it->path, rollout_tag_of(start));
    } catch (const nn::NnError& e) {
      std::fprintf(stderr, "arbor: warning: rollout generation %d is unusable: %s\n",
                   it->generation, e.what());
    }
  }
  return std::nullopt;
}

// AlphaGo's value net: z regressed on the value positions (the policy loss
// off), its held-out mean squared error against predicting the training
// positions' mean z for every position and against the mean result of
// rollouts from each position (AlphaGo's comparison).
int value_train(selfplay::Store& store, const Run& run, const ValueTrainConfig& c) {
  const go::State start = start_of(run);
  const std::string role = "value";
  const std::vector<std::int64_t> train_ids =
      store.sample_ids(selfplay::kValueSource, selfplay::Split::kTrain);
  if (train_ids.empty())
    throw selfplay::StoreError("the store holds no value positions (run value-games first)");
  const auto train_samples = store.samples_by_id(train_ids);
  double mean = 0;
  for (const auto& t : train_samples) mean += t.z;
  mean /= static_cast<double>(train_samples.size());
  const auto held_out =
      store.samples_by_id(store.sample_ids(selfplay::kValueSource, selfplay::Split::kHeldOut));
  double mean_mse = 0;
  for (const auto& h : held_out) mean_mse += (h.z - mean) * (h.z - mean);
  if (!held_out.empty()) mean_mse /= static_cast<double>(held_out.size());

  selfplay::TrainConfig tc;
  tc.policy_weight = 0.0f;
  const auto draw = [&](int n, Rng& r) {
    std::vector<selfplay::StoredSample> pick;
    for (int i = 0; i < n; ++i)
      pick.push_back(train_samples[r.uniform(static_cast<std::uint32_t>(train_samples.size()))]);
    return pick;
  };
  Trained t = train_supervised(
      store, start, run, c, role, tc, draw, held_out,
      [](long step, const nn::LossTerms& last, const selfplay::PolicyAccuracy& acc) {
        std::printf("value-train: step %ld, value loss %.4f, held-out MSE %.4f\n", step, last.value,
                    acc.value_mse);
      });
  const selfplay::PolicyAccuracy& acc = t.accuracy;
  std::ostringstream metrics;
  metrics << "mse=" << acc.value_mse << " mean_mse=" << mean_mse << " held_out=" << held_out.size()
          << " train_positions=" << train_samples.size();
  std::string against_rollouts;
  if (c.rollouts > 0 && !held_out.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::optional<nn::LinearPolicy> policy = newest_rollout_policy(store, start);
    const auto seed = static_cast<std::uint64_t>(run.seed);
    const double mse =
        policy ? selfplay::rollout_value_mse(
                     start, held_out, PolicyRollout<nn::LinearPolicy>{&*policy}, c.rollouts, seed)
               : selfplay::rollout_value_mse(start, held_out, RandomRollout{}, c.rollouts, seed);
    metrics << " rollout_mse=" << mse << " rollouts=" << c.rollouts;
    char text[200];
    std::snprintf(
        text, sizeof text, ", %.4f for the mean of %d rollouts %s (%.1f s)", mse, c.rollouts,
        policy ? "of the fast rollout policy" : "of uniform random play (no rollout policy yet)",
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    against_rollouts = text;
  }
  const std::string path = write_model(store, *t.net, &*t.opt, next_generation(store, role), run.db,
                                       start, false, metrics.str(), t.logs, role)
                               .path;
  std::printf(
      "value-train: %s; held-out MSE %.4f against %.4f for the training mean (%.3f)%s, over %zu "
      "positions (%zu trained on)\n",
      path.c_str(), acc.value_mse, mean_mse, mean, against_rollouts.c_str(), held_out.size(),
      train_samples.size());
  return 0;
}

}  // namespace
}  // namespace alphago

Command add_value_games_command(CLI::App& parent) {
  return alphago::command(
      parent, "value-games",
      "The value net's data: SL moves, one random move, RL to the end; one position a game",
      alphago::bind_value_games, alphago::value_games);
}

Command add_value_train_command(CLI::App& parent) {
  return alphago::command(parent, "value-train",
                          "Train the value net on the value positions; reports held-out MSE",
                          alphago::bind_value_train, alphago::value_train);
}

}  // namespace arbor::cli
