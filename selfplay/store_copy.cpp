#include "selfplay/store_copy.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "core/sha256.h"

namespace arbor::selfplay {
namespace {

// The net of a model row: the store's copy, else the recorded file if it
// is still the one recorded.
std::optional<std::string> net_of(Store& from, const ModelRow& m) {
  if (auto bytes = from.model_weights(m.id)) return bytes;
  if (!std::filesystem::is_regular_file(m.path)) return std::nullopt;
  std::ifstream in(m.path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  if (sha256_hex(os.str()) != m.sha256) return std::nullopt;
  return os.str();
}

}  // namespace

CopyReport copy_store(Store& from, Store& to,
                      const std::function<void(const CopyReport&)>& progress) {
  if (to.run() || to.game_count() > 0 || !to.all_models().empty())
    throw StoreError(to.location() + ": not empty; a run is copied into an empty store only");
  const std::optional<RunInfo> run = from.run();
  if (!run) throw StoreError(from.location() + ": holds no run to copy");
  to.set_run(*run);

  CopyReport report;
  const std::vector<ModelRow> models = from.all_models();
  std::set<std::string> roles;
  for (const ModelRow& m : models) roles.insert(m.role);
  std::map<std::int64_t, std::vector<TrainingLog>> logs;
  for (const std::string& role : roles)
    for (const TrainingLog& l : from.training_logs(role)) logs[l.model].push_back(l);
  // Ids are the target's own; games and gates name models by them.
  std::map<std::int64_t, std::int64_t> model_id;
  for (const ModelRow& m : models) {
    const std::optional<std::string> net = net_of(from, m);
    if (!net) report.missing_nets.push_back(m.role + " generation " + std::to_string(m.generation));
    model_id[m.id] = to.add_model(m, logs[m.id], net.value_or(std::string()));
    ++report.models;
    report.nets += net ? 1 : 0;
  }

  constexpr int kBatch = 500;
  for (std::int64_t after = 0;;) {
    const auto games = from.games_after(after, kBatch);
    if (games.empty()) break;
    for (const auto& [id, game] : games) {
      GameRecord g = game;
      if (g.model != 0) {
        const auto it = model_id.find(g.model);
        if (it == model_id.end())
          throw StoreError(from.location() + ": game " + std::to_string(id) + " names model " +
                           std::to_string(g.model) + ", which it does not hold");
        g.model = it->second;
      }
      to.add_game(g);
      ++report.games;
      report.samples += static_cast<std::int64_t>(g.samples.size());
      after = id;
    }
    if (progress) progress(report);
  }

  for (GateResult g : from.gate_results()) {
    g.candidate = model_id.at(g.candidate);
    g.best = model_id.at(g.best);
    to.add_gate_result(g);
    ++report.gates;
  }
  return report;
}

}  // namespace arbor::selfplay
