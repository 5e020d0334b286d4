#include "cli/engine_options.h"

#include <vector>

namespace arbor::cli {

void add_engine_options(Options& options, EngineSettings& e, const std::string& prefix) {
  std::vector<std::string> names;
  std::string help = "Engine (";
  for (const EngineEntry& entry : kEngines) {
    names.emplace_back(entry.name);
    help += std::string(names.size() > 1 ? "; " : "") + entry.name + ": " + entry.summary;
  }
  options.add(prefix + "engine", &e.engine, help + ")", names);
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

const EngineEntry& engine_entry(const EngineSettings& e) {
  const EngineEntry* entry = find_engine(e.engine);
  if (entry == nullptr) throw ConfigError("engine: no engine is called '" + e.engine + "'");
  return *entry;
}

void check_plays(const EngineSettings& e, std::string_view game) {
  const EngineEntry& entry = engine_entry(e);
  if (!plays(entry, game))
    throw ConfigError("engine " + e.engine + " does not play " + std::string(game) +
                      " (it plays: " + entry.games + ")");
}

std::string engine_listing() {
  std::string out;
  for (const EngineEntry& entry : kEngines)
    out += std::string("  ") + entry.name + ": " + entry.summary + "\n";
  return out;
}

void note_given_options(const Options& options, EngineSettings& e, const std::string& prefix) {
  e.c_uct_given = options.given(prefix + "c-uct");
  e.c_puct_given = options.given(prefix + "c-puct");
}

void check_engine_settings(const Options& options, EngineSettings& e, const std::string& prefix) {
  note_given_options(options, e, prefix);
  if (e.engine != "random" && e.playouts == 0 && e.seconds == 0.0)
    throw ConfigError(prefix + "playouts and " + prefix +
                      "seconds are both 0: the search would never stop");
  if (e.root == "gumbel" && e.playouts == 0)
    throw ConfigError(prefix + "root gumbel needs " + prefix +
                      "playouts: sequential halving spends a budget it knows in advance");
}

}  // namespace arbor::cli
