// What the Zero-cycle commands (selfplay, train, gate, loop, report) share:
// the tag that ties a weight file to a game's encoding, and loading a run's
// model generations with their checks.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "cli/game_choice.h"
#include "cli/options.h"
#include "core/sha256.h"
#include "games/game.h"
#include "games/go/move_features.h"
#include "nn/net_config.h"
#include "nn/weight_file.h"
#include "selfplay/store.h"

namespace arbor::cli {

// The games of the Zero cycle (a net over planes, self-play, a run's store).
using ZeroGames = Games<tictactoe::State, go::State, gomoku::State>;

template <Game S>
std::string tag_of(const S& s) {
  const PlaneShape p = s.plane_shape();
  std::ostringstream os;
  os << S::kName << " " << p.planes << "x" << p.height << "x" << p.width << " " << s.num_actions();
  return os.str();
}

// What a fast rollout policy's weights mean (Go's move features on one
// board size), checked when its file is loaded.
template <Game S>
std::string rollout_tag_of(const S& s) {
  const PlaneShape p = s.plane_shape();
  std::ostringstream os;
  os << S::kName << " " << p.height << "x" << p.width << " rollout features v1 ("
     << go::move_feature::kCount << ")";
  return os.str();
}

// Absolute, so that the paths the store records do not depend on the
// directory a command was started in.
inline std::string models_dir(const std::string& db) {
  const std::filesystem::path p = std::filesystem::absolute(db);
  return (p.parent_path() / (p.stem().string() + "-models")).string();
}

// An exclusive lock on the run (a file beside its nets) for as long as
// the object lives: what one process checks and then writes, no other
// process does in between.
class RunLock {
 public:
  explicit RunLock(const std::string& db) {
    const std::string dir = models_dir(db);
    std::filesystem::create_directories(dir);
    const std::string path = (std::filesystem::path(dir) / ".lock").string();
    fd_ = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ < 0 || ::flock(fd_, LOCK_EX) != 0) {
      const std::string why = std::strerror(errno);
      if (fd_ >= 0) ::close(fd_);
      throw selfplay::StoreError(path + ": cannot lock the run: " + why);
    }
  }
  ~RunLock() { ::close(fd_); }
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

inline std::string file_digest(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return sha256_hex(ss.str());
}

// The run's store, checked against (or recording) the game and rules.
inline std::unique_ptr<selfplay::Store> open_run(const std::string& db, const GameChoice& game) {
  if (db.empty()) throw ConfigError("db: a store file is required");
  // The commands keep a run's nets in files beside its store: a server's
  // store needs the nets in the store itself first.
  if (selfplay::is_postgres_location(db))
    throw ConfigError("db: " + db + ": the commands do not run on a PostgreSQL store yet");
  auto store = selfplay::open_store(db);
  const std::string rules = rules_text(game);
  const auto run = store->run();
  if (!run) {
    store->set_run({game.game, rules, ""});
  } else if (run->game != game.game || run->rules != rules) {
    throw ConfigError("db: " + db + " is a run of '" + run->game + " " + run->rules + "', not '" +
                      game.game + " " + rules + "'");
  }
  return store;
}

// A preset's net for the game's planes and actions.
template <Game S>
nn::NetConfig net_config_of(const S& start, const std::string& preset) {
  nn::NetConfig nc;
  const PlaneShape p = start.plane_shape();
  nc.input_planes = p.planes;
  nc.height = p.height;
  nc.width = p.width;
  nc.num_actions = start.num_actions();
  return nn::with_preset(nc, preset);
}

// Saves a generation of a role's net beside the store (gen-0003.arbnn for
// the Zero loop, sl-policy-0003.arbnn, ...) and records it with the
// training log that produced it.
template <Game S>
selfplay::ModelRow write_model(selfplay::Store& store, const nn::PolicyValueNet<float>& net,
                               const nn::Optimizer* opt, int generation, const std::string& db,
                               const S& start, bool promoted, const std::string& metrics,
                               const std::vector<selfplay::TrainingLog>& logs = {},
                               const std::string& role = "zero") {
  const std::string dir = models_dir(db);
  std::filesystem::create_directories(dir);
  char name[64];
  std::snprintf(name, sizeof name, "%s-%04d.arbnn", role == "zero" ? "gen" : role.c_str(),
                generation);
  const std::string path = (std::filesystem::path(dir) / name).string();
  nn::save_net(path, net, tag_of(start), opt);
  selfplay::ModelRow row{0, generation, path, file_digest(path), metrics, promoted, role};
  row.id = store.add_model(row, logs);
  return row;
}

inline int next_generation(selfplay::Store& store, const std::string& role = "zero") {
  const auto rows = store.models(role);
  return rows.empty() ? 0 : rows.back().generation + 1;
}

// f()'s exit code, with the errors of a run's store and nets reported as
// "arbor NAME: error: ..." and exit code 1. Configuration errors pass
// through (exit code 2).
template <class F>
int run_reporting_errors(const std::string& name, F&& f) {
  try {
    return f();
  } catch (const selfplay::StoreError& e) {
    std::fprintf(stderr, "arbor %s: error: %s\n", name.c_str(), e.what());
  } catch (const nn::NnError& e) {
    std::fprintf(stderr, "arbor %s: error: %s\n", name.c_str(), e.what());
  }
  return 1;
}

struct LoadedModel {
  selfplay::ModelRow row;
  nn::LoadedNet net;
};

// Loads a model row's file, refusing one that changed since it was
// recorded, is damaged, or is for another game.
template <Game S>
LoadedModel load_model(const selfplay::ModelRow& row, const S& start) {
  if (file_digest(row.path) != row.sha256)
    throw nn::NnError(row.path + ": the file differs from the one recorded for generation " +
                      std::to_string(row.generation) + " (sha256 mismatch)");
  nn::LoadedNet net = nn::load_net(row.path);
  const PlaneShape p = start.plane_shape();
  nn::check_compatible(net, row.path, p.planes, p.height, p.width, start.num_actions(),
                       tag_of(start));
  return {row, std::move(net)};
}

// The newest model (promoted ones only if asked) whose file loads: a
// truncated, corrupt, altered or foreign file is reported and passed over,
// and the run goes on with the generation before it.
template <Game S>
std::optional<LoadedModel> newest_usable(selfplay::Store& store, const S& start, bool promoted_only,
                                         const std::string& role = "zero") {
  auto rows = store.models(role);
  for (auto it = rows.rbegin(); it != rows.rend(); ++it) {
    if (promoted_only && !it->promoted) continue;
    try {
      return load_model(*it, start);
    } catch (const nn::NnError& e) {
      std::fprintf(stderr, "arbor: warning: generation %d is unusable: %s\n", it->generation,
                   e.what());
    }
  }
  return std::nullopt;
}

}  // namespace arbor::cli
