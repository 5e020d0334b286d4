#include "cli/engine_options.h"

namespace arbor::cli {

void add_engine_options(Options& options, EngineSettings& e, const std::string& prefix) {
  options.add(prefix + "engine", &e.engine,
              "Engine (zero: PUCT with --model; alphago: PUCT with the SL policy --model, "
              "--value-model, --rollout-model mixed by --lambda; greedy, pimc, ismcts: Stratego "
              "only)",
              {"uct", "random", "zero", "alphago", "greedy", "pimc", "ismcts"});
  options.add(prefix + "model", &e.model,
              "Weight file of the zero engine (alphago: of the SL policy net)");
  options.add(prefix + "value-model", &e.value_model, "alphago: weight file of the value net");
  options.add(prefix + "rollout-model", &e.rollout_model,
              "alphago: the fast rollout policy (rollout-train's .arblin; none: random rollouts)");
  options.add(prefix + "lambda", &e.lambda,
              "alphago: leaf value = (1 - lambda) * value net + lambda * rollout", 0.0, 1.0);
  options.add(prefix + "playouts", &e.playouts, "Playouts per move (0: no limit)", 0, 100'000'000);
  options.add(prefix + "seconds", &e.seconds, "Seconds per move (0: no limit)", 0.0, 86400.0);
  add_search_options(options, e, prefix);
}

void check_engine_settings(const Options& options, EngineSettings& e, const std::string& prefix) {
  e.c_uct_given = options.given(prefix + "c-uct");
  if (e.engine != "random" && e.playouts == 0 && e.seconds == 0.0)
    throw ConfigError(prefix + "playouts and " + prefix +
                      "seconds are both 0: the search would never stop");
}

}  // namespace arbor::cli
