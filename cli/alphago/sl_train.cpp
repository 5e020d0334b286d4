// AlphaGo's SL policy net: trained to predict the expert's move on the
// expert and SGF samples, its top-1 accuracy reported on the held-out
// games (every kHeldOutEvery-th game by id).
//   arbor sl-train --db run.sqlite --steps S --batch B
#include <chrono>
#include <cstdio>
#include <sstream>

#include "cli/alphago/run.h"

namespace arbor::cli {
namespace alphago {
namespace {

void bind_sl_train(Options& o, TrainRecipe& c) { add_train_recipe(o, c); }

int sl_train(selfplay::Store& store, const Run& run, const TrainRecipe& c) {
  const go::State start = start_of(run);
  const std::string role = "sl-policy";
  std::vector<std::int64_t> train_ids;
  for (const std::string& source : {selfplay::kExpertSource, selfplay::kSgfSource}) {
    const auto more = store.sample_ids(source, selfplay::Split::kTrain);
    train_ids.insert(train_ids.end(), more.begin(), more.end());
  }
  if (train_ids.empty())
    throw selfplay::StoreError(
        "the store holds no expert positions (run expert-games or "
        "import-sgf first)");
  Rng eval_rng(static_cast<std::uint64_t>(run.seed) + 17);
  const auto held_out =
      supervised_samples(store, selfplay::Split::kHeldOut, c.eval_positions, eval_rng);
  if (held_out.empty())
    std::fprintf(stderr,
                 "arbor sl-train: warning: no held-out positions yet (every %dth game by id is "
                 "held out); the accuracy below is of none\n",
                 selfplay::kHeldOutEvery);
  selfplay::TrainConfig tc;
  tc.value_weight = 0.0f;  // AlphaGo's SL net is a policy; its value head is left alone
  const auto draw = [&](int n, Rng& r) {
    std::vector<std::int64_t> pick(static_cast<std::size_t>(n));
    for (auto& id : pick) id = train_ids[r.uniform(static_cast<std::uint32_t>(train_ids.size()))];
    return store.samples_by_id(pick);
  };
  const auto t0 = std::chrono::steady_clock::now();
  Trained t = train_supervised(
      store, start, run, c, role, tc, draw, held_out,
      [](long step, const nn::LossTerms& last, const selfplay::PolicyAccuracy& acc) {
        std::printf(
            "sl-train: step %ld, policy loss %.4f, held-out top-1 %.1f%% of %lld positions "
            "(uniform over the legal moves: %.1f%%)\n",
            step, last.policy, 100.0 * acc.top1, static_cast<long long>(acc.positions),
            100.0 * acc.uniform_top1);
      });
  const selfplay::PolicyAccuracy& acc = t.accuracy;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int generation = next_generation(store, role);
  std::ostringstream metrics;
  metrics << "top1=" << acc.top1 << " uniform_top1=" << acc.uniform_top1
          << " held_out=" << acc.positions << " train_positions=" << train_ids.size();
  const std::string path = write_model(store, *t.net, &*t.opt, generation, run.db, start, false,
                                       metrics.str(), t.logs, role)
                               .path;
  std::printf(
      "sl-train: %s (generation %d), %d steps in %.1f s (%.0f samples/s); held-out top-1 "
      "%.1f%% against uniform's %.1f%%\n",
      path.c_str(), generation, c.steps, seconds, c.steps * c.batch / std::max(seconds, 1e-9),
      100.0 * acc.top1, 100.0 * acc.uniform_top1);
  return 0;
}

}  // namespace
}  // namespace alphago

Command add_sl_train_command(CLI::App& parent) {
  return alphago::command(
      parent, "sl-train",
      "Train the SL policy net on the expert data; reports held-out top-1 accuracy",
      alphago::bind_sl_train, alphago::sl_train);
}

}  // namespace arbor::cli
