// What the AlphaGo pipeline's commands share: the run they work on (its
// store, board size and seed), the Go position they start from, the
// supervised samples and nets they read back, the training loop of the SL
// policy and the value net, and the command wrapper that binds a
// command's options and runs it on the store.
//
// The pipeline, one command a file beside this one:
//   expert-games, import-sgf  the expert data (expert_data.cpp)
//   sl-train                  the SL policy net (sl_train.cpp)
//   rollout-train             the fast rollout policy (rollout_train.cpp)
//   rl-policy                 the RL policy by REINFORCE (rl_policy.cpp)
//   value-games, value-train  the value net's data and the net (value_net.cpp)
#pragma once

#include <algorithm>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/options.h"
#include "cli/zero_run.h"
#include "gtp/gtp_client.h"
#include "nn/optimizer.h"
#include "selfplay/trainer.h"

namespace arbor::cli::alphago {

// The run every command works on.
struct Run {
  std::string db;
  int size = 9;
  std::int64_t seed = 1;
};

inline GameChoice go_of(const Run& r) { return GameChoice{"go", r.size}; }
inline go::State start_of(const Run& r) { return go::State{r.size}; }

// The newest usable generation of a role, or nullopt.
inline std::optional<LoadedModel> newest_of(selfplay::Store& store, const go::State& start,
                                            const std::string& role) {
  return newest_usable(store, start, false, role);
}

// The expert and SGF samples of a split; at most `limit` of them (0: all),
// a seeded subset.
std::vector<selfplay::StoredSample> supervised_samples(selfplay::Store& store,
                                                       selfplay::Split split, int limit, Rng& rng);

// How the SL policy net and the value net are trained.
struct TrainRecipe {
  std::string preset = "small";
  int steps = 1000;
  int batch = 128;
  std::string optimizer = "sgd";
  double lr = 0.02;
  double l2 = 1e-4;
  int eval_every = 0;  // 0: at the end only
  int eval_positions = 5000;
};
void add_train_recipe(Options& o, TrainRecipe& r);

// What a supervised training run leaves: the net (the role's newest
// generation continued, or fresh weights), its optimizer, the steps'
// logs and the last held-out evaluation.
struct Trained {
  std::optional<LoadedModel> latest;
  std::unique_ptr<nn::PolicyValueNet<float>> fresh;
  nn::PolicyValueNet<float>* net = nullptr;
  std::optional<nn::Optimizer> opt;
  std::vector<selfplay::TrainingLog> logs;
  selfplay::PolicyAccuracy accuracy;
};

// Draws a batch of training samples: (count, rng) -> samples.
using DrawSamples = std::function<std::vector<selfplay::StoredSample>(int, Rng&)>;

// The training loop of sl-train and value-train: continues `role`'s newest
// generation (or a fresh `recipe.preset` net) for `recipe.steps` steps of
// `tc` (its batch and l2 from the recipe), evaluating on `held_out` every
// `recipe.eval_every` steps and at the end; `round(step, last losses,
// accuracy)` reports each evaluation.
Trained train_supervised(
    selfplay::Store& store, const go::State& start, const Run& run, const TrainRecipe& recipe,
    const std::string& role, selfplay::TrainConfig tc, const DrawSamples& draw,
    const std::vector<selfplay::StoredSample>& held_out,
    const std::function<void(long, const nn::LossTerms&, const selfplay::PolicyAccuracy&)>& round);

// A pipeline command: binds the run's options and `bind`'s, then runs
// `run` on the run's store (created if missing), with clear errors for a
// bad store or a failing GTP engine.
template <class Config>
Command command(CLI::App& parent, const char* name, const char* help,
                void (*bind)(Options&, Config&),
                int (*run)(selfplay::Store&, const Run&, const Config&)) {
  CLI::App* app = add_subcommand(parent, name, help);
  auto run_cfg = std::make_shared<Run>();
  auto cfg = std::make_shared<Config>();
  auto o = std::make_shared<Options>(*app);
  o->add("db", &run_cfg->db, "The run's SQLite store (created if missing)");
  o->add("size", &run_cfg->size, "Go board size", go::kMinSize, go::kMaxSize);
  o->add("seed", &run_cfg->seed, "Seed", 0, std::numeric_limits<std::int64_t>::max());
  bind(*o, *cfg);
  return {app, [=] {
            o->resolve();
            if (o->print_config_if_requested()) return 0;
            return run_reporting_errors(name_of(*app), [&] {
              try {
                auto store = open_run(run_cfg->db, go_of(*run_cfg));
                return run(*store, *run_cfg, *cfg);
              } catch (const gtp::EngineFailure& e) {
                std::fprintf(stderr, "arbor %s: error: %s\n", name_of(*app).c_str(), e.what());
                return 1;
              }
            });
          }};
}

}  // namespace arbor::cli::alphago
