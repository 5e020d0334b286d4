// AlphaGo's RL policy: REINFORCE from games against earlier versions of
// itself, starting from the SL policy.
//   arbor rl-policy --db run.sqlite [--iterations N --games G]
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "cli/alphago/run.h"
#include "cli/match_stats.h"
#include "selfplay/policy_games.h"

namespace arbor::cli {
namespace alphago {
namespace {

struct RlPolicyConfig {
  int iterations = 50;
  int games_per_iteration = 32;
  int save_every = 0;  // 0: once, at the end
  int eval_games = 100;
  std::string baseline = "mean";
  std::string optimizer = "sgd";
  double lr = 0.02;
  double l2 = 1e-4;
};

void bind_rl_policy(Options& o, RlPolicyConfig& c) {
  o.add("iterations", &c.iterations, "REINFORCE steps, each on a batch of games", 1, 100'000'000);
  o.add("games", &c.games_per_iteration, "Games per step", 1, 100000);
  o.add("save-every", &c.save_every,
        "Save a generation (and add it to the opponents) every this many steps (0: at the end)", 0,
        100'000'000);
  o.add("eval-games", &c.eval_games, "Games against the SL policy at the end", 0, 1000000);
  o.add("baseline", &c.baseline, "Subtracted from z", {"mean", "none"});
  o.add("optimizer", &c.optimizer, "Optimizer", {"sgd", "adam"});
  o.add("lr", &c.lr, "Learning rate", 1e-8, 10.0);
  o.add("l2", &c.l2, "L2 coefficient", 0.0, 1.0);
}

// Games of two raw policies with colours alternating; the score of the
// first net.
double policy_match(const go::State& start, nn::InferenceNet& a, nn::InferenceNet& b, int games,
                    Rng& rng, int* wins, int* draws) {
  *wins = *draws = 0;
  for (int k = 0; k < games; ++k) {
    const bool a_black = k % 2 == 0;
    nn::InferenceNet* const nets[2] = {a_black ? &a : &b, a_black ? &b : &a};
    const selfplay::PolicyGame g = selfplay::play_policy_game(start, nets, rng, 1000);
    const float r = g.returns[a_black ? 0 : 1];
    if (r > 0) ++*wins;
    if (r == 0) ++*draws;
  }
  return (*wins + 0.5 * *draws) / std::max(1, games);
}

// AlphaGo's RL policy: REINFORCE from games of the current policy against
// a randomly chosen earlier one (the SL policy and every saved generation),
// starting from the SL policy; z the game's result, a mean baseline.
int rl_policy(selfplay::Store& store, const Run& run, const RlPolicyConfig& c) {
  const go::State start = start_of(run);
  std::optional<LoadedModel> sl = newest_of(store, start, "sl-policy");
  if (!sl) throw selfplay::StoreError("the store has no SL policy net (run sl-train first)");
  std::optional<LoadedModel> current = newest_of(store, start, "rl-policy");
  nn::PolicyValueNet<float>& net = current ? *current->net.net : *sl->net.net;
  std::vector<std::string> pool{sl->row.path};
  for (const auto& row : store.models("rl-policy")) pool.push_back(row.path);
  std::map<std::string, std::unique_ptr<nn::InferenceNet>> opponents;
  const auto opponent = [&](const std::string& path) -> nn::InferenceNet& {
    auto& slot = opponents[path];
    if (!slot) slot = std::make_unique<nn::InferenceNet>(*nn::load_net(path).net, 1);
    return *slot;
  };
  nn::OptimizerConfig oc;
  oc.kind = nn::optimizer_kind(c.optimizer);
  oc.lr.base = c.lr;
  nn::Optimizer opt(oc, net);
  Rng rng(static_cast<std::uint64_t>(run.seed) * 7919 +
          static_cast<std::uint64_t>(store.models("rl-policy").size()));
  const int save_every = c.save_every > 0 ? c.save_every : c.iterations;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<selfplay::TrainingLog> logs;
  std::string last_path;
  for (int it = 1; it <= c.iterations; ++it) {
    nn::InferenceNet me(net, 1);
    const std::string& against = pool[rng.uniform(static_cast<std::uint32_t>(pool.size()))];
    nn::InferenceNet& other = opponent(against);
    std::vector<selfplay::PolicyGame> games;
    std::vector<int> seat;
    double mean_z = 0;
    for (int k = 0; k < c.games_per_iteration; ++k) {
      const int my_seat = k % 2;
      nn::InferenceNet* const nets[2] = {my_seat == 0 ? &me : &other, my_seat == 0 ? &other : &me};
      games.push_back(selfplay::play_policy_game(start, nets, rng, 1000));
      seat.push_back(my_seat);
      mean_z += games.back().returns[static_cast<std::size_t>(my_seat)];
    }
    mean_z /= c.games_per_iteration;
    nn::TrainingBatch batch;
    selfplay::reinforce_batch(start, games, seat,
                              c.baseline == "mean" ? static_cast<float>(mean_z) : 0.0f,
                              net.config(), batch);
    if (batch.size == 0) continue;
    const nn::StepReport r = nn::train_step(net, opt, batch, c.l2);
    logs.push_back({0, opt.steps(), r.loss.policy, mean_z, r.loss.l2, r.learning_rate});
    if (it % 10 == 0 || it == c.iterations)
      std::printf("rl-policy: iteration %d, score %.3f against %s, %d positions\n", it,
                  0.5 * (mean_z + 1.0), std::filesystem::path(against).filename().c_str(),
                  batch.size);
    if (it % save_every == 0 || it == c.iterations) {
      const int generation = next_generation(store, "rl-policy");
      std::ostringstream metrics;
      metrics << "iterations=" << it << " games_per_iteration=" << c.games_per_iteration;
      last_path = write_model(store, net, &opt, generation, run.db, start, false, metrics.str(),
                              logs, "rl-policy")
                      .path;
      logs.clear();
      pool.push_back(last_path);
    }
    std::fflush(stdout);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The yardstick: the new policy against the SL policy it started from.
  // (From its file: when the run starts from the SL policy, `net` is it.)
  nn::InferenceNet me(net, 1);
  int wins = 0, draws = 0;
  Rng eval_rng(static_cast<std::uint64_t>(run.seed) + 99);
  const double score =
      policy_match(start, me, opponent(sl->row.path), c.eval_games, eval_rng, &wins, &draws);
  const auto [lo, hi] = wilson(score * c.eval_games, c.eval_games);
  std::printf(
      "rl-policy: %s after %d iterations (%.1f s); against the SL policy %.1f%% of %d games "
      "[%.1f%%, %.1f%%] (+%d =%d)\n",
      last_path.c_str(), c.iterations, seconds, 100.0 * score, c.eval_games, 100.0 * lo, 100.0 * hi,
      wins, draws);
  return 0;
}

}  // namespace
}  // namespace alphago

Command add_rl_policy_command(CLI::App& parent) {
  return alphago::command(
      parent, "rl-policy",
      "AlphaGo's RL policy: REINFORCE from games against earlier versions of itself",
      alphago::bind_rl_policy, alphago::rl_policy);
}

}  // namespace arbor::cli
