#include "cli/alphago/run.h"

namespace arbor::cli::alphago {

std::vector<selfplay::StoredSample> supervised_samples(selfplay::Store& store,
                                                       selfplay::Split split, int limit, Rng& rng) {
  std::vector<std::int64_t> ids;
  for (const std::string& source : {selfplay::kExpertSource, selfplay::kSgfSource}) {
    const auto more = store.sample_ids(source, split);
    ids.insert(ids.end(), more.begin(), more.end());
  }
  if (limit > 0 && static_cast<int>(ids.size()) > limit) {
    // A seeded subset, the same for every evaluation of a run.
    for (int i = 0; i < limit; ++i)
      std::swap(ids[static_cast<std::size_t>(i)],
                ids[static_cast<std::size_t>(i) + rng.uniform(static_cast<std::uint32_t>(
                                                      ids.size() - static_cast<std::size_t>(i)))]);
    ids.resize(static_cast<std::size_t>(limit));
  }
  return store.samples_by_id(ids);
}

void add_train_recipe(Options& o, TrainRecipe& r) {
  o.add("preset", &r.preset, "Net preset of a new net", {"tiny", "small", "medium"});
  o.add("steps", &r.steps, "Training steps", 1, 100'000'000);
  o.add("batch", &r.batch, "Batch size", 1, 65536);
  o.add("optimizer", &r.optimizer, "Optimizer", {"sgd", "adam"});
  o.add("lr", &r.lr, "Learning rate", 1e-8, 10.0);
  o.add("l2", &r.l2, "L2 coefficient", 0.0, 1.0);
  o.add("eval-every", &r.eval_every, "Held-out accuracy every this many steps (0: at the end)", 0,
        100'000'000);
  o.add("eval-positions", &r.eval_positions, "Held-out positions evaluated (0: all)", 0,
        100'000'000);
}

Trained train_supervised(
    selfplay::Store& store, const go::State& start, const Run& run, const TrainRecipe& recipe,
    const std::string& role, selfplay::TrainConfig tc, const DrawSamples& draw,
    const std::vector<selfplay::StoredSample>& held_out,
    const std::function<void(long, const nn::LossTerms&, const selfplay::PolicyAccuracy&)>& round) {
  Trained t;
  // Continue the newest generation, or start one from fresh weights.
  t.latest = newest_of(store, start, role);
  nn::OptimizerConfig oc;
  oc.kind = nn::optimizer_kind(recipe.optimizer);
  oc.lr.base = recipe.lr;
  if (t.latest) {
    t.net = t.latest->net.net.get();
    if (t.latest->net.optimizer && t.latest->net.optimizer->config.kind == oc.kind)
      t.opt.emplace(t.latest->net.restore_optimizer(oc));
  } else {
    t.fresh = std::make_unique<nn::PolicyValueNet<float>>(net_config_of(start, recipe.preset));
    Rng init(static_cast<std::uint64_t>(run.seed));
    t.fresh->init(init);
    t.net = t.fresh.get();
  }
  if (!t.opt) t.opt.emplace(oc, *t.net);
  tc.batch = recipe.batch;
  tc.l2 = recipe.l2;
  Rng rng(static_cast<std::uint64_t>(run.seed) * 7919 + static_cast<std::uint64_t>(t.opt->steps()));
  const int every = recipe.eval_every > 0 ? recipe.eval_every : recipe.steps;
  for (int done = 0; done < recipe.steps;) {
    tc.steps = std::min(every, recipe.steps - done);
    const auto r = selfplay::train_on(start, draw, *t.net, *t.opt, tc, rng, 0);
    t.logs.insert(t.logs.end(), r.logs.begin(), r.logs.end());
    done += tc.steps;
    t.accuracy = selfplay::policy_accuracy(start, held_out, *t.net);
    round(static_cast<long>(t.opt->steps()), r.last, t.accuracy);
    std::fflush(stdout);
  }
  return t;
}

}  // namespace arbor::cli::alphago
