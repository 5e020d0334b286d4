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
#include <memory>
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
#include "selfplay/postgres.h"
#include "selfplay/store.h"

namespace arbor::cli {

// The games of the Zero cycle (a net over planes, self-play, a run's store).
using ZeroGames = Games<tictactoe::State, go::State, gomoku::State>;
// `arbor train` also trains Stratego's nets, on games its searchers played
// (`arbor match --game stratego --db`).
using TrainGames = Games<tictactoe::State, go::State, gomoku::State, stratego::State>;

// Stratego's stored games are played on guarded setups, the armies dealt
// from the game's seed (`arbor match` deals them so).
inline stratego::State stratego_game_start(std::uint64_t game_seed) {
  Rng rng(game_seed);
  return stratego::State::random(rng, stratego::State::Setups::kGuarded);
}

// What a net's planes mean: the game, the planes (the feature set, for a
// game of several), the board and the actions ("go 17x9x9 82").
template <Game S>
std::string tag_of(const S& s, int planes) {
  const PlaneShape p = s.plane_shape();
  std::ostringstream os;
  os << S::kName << " " << planes << "x" << p.height << "x" << p.width << " " << s.num_actions();
  return os.str();
}
template <Game S>
std::string tag_of(const S& s) {
  return tag_of(s, s.plane_shape().planes);
}

// Throws NnError unless the net reads one of s's game's feature sets on its
// board and answers its actions (nn::check_compatible, which names what
// differs; a net of a set the game does not encode is told the state's).
template <Game S>
void check_net_for(const nn::LoadedNet& net, const std::string& source, const S& s) {
  const int planes = net.net->config().input_planes;
  const PlaneShape p = s.plane_shape();
  const int expected = encodes_planes(s, planes) ? planes : p.planes;
  nn::check_compatible(net, source, expected, p.height, p.width, s.num_actions(),
                       tag_of(s, expected));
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

// Where a run's nets are written and, on a server's run, where a worker
// keeps the nets it fetched: beside a SQLite store (runs/go9-models for
// runs/go9.sqlite), or in the current directory for a server's
// (go9-models for postgresql://host/go9). Absolute, so that the paths the
// store records do not depend on the directory a command was started in.
inline std::string models_dir(const std::string& db) {
  const std::string name = selfplay::store_name(db) + "-models";
  if (selfplay::is_postgres_location(db)) return (std::filesystem::current_path() / name).string();
  return (std::filesystem::absolute(db).parent_path() / name).string();
}

// An exclusive lock on the run for as long as the object lives: what one
// process checks and then writes, no other process does in between. A file
// beside a SQLite run's nets; an advisory lock on a server's run, held by a
// connection of its own (the server drops it if the process dies).
class RunLock {
 public:
  explicit RunLock(const std::string& db) {
    if (selfplay::is_postgres_location(db)) {
      server_ = std::make_unique<selfplay::PgConnection>(db);
      server_->query("SELECT pg_advisory_lock($1)", {kServerRunLock});
      return;
    }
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
  ~RunLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  static constexpr std::int64_t kServerRunLock = 0x52756e4c6f636b;  // "RunLock"
  int fd_ = -1;
  std::unique_ptr<selfplay::PgConnection> server_;
};

inline std::string file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline std::string file_digest(const std::string& path) { return sha256_hex(file_bytes(path)); }

// The run's store, checked against (or recording) the game and rules.
inline std::unique_ptr<selfplay::Store> open_run(const std::string& db, const GameChoice& game) {
  if (db.empty())
    throw ConfigError("db: a store (a SQLite file or a postgresql:// URI) is required");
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
  nn::save_net(path, net, tag_of(start, net.config().input_planes), opt);
  const std::string bytes = file_bytes(path);
  selfplay::ModelRow row{0, generation, path, sha256_hex(bytes), metrics, promoted, role};
  // A server's workers share no file system with the trainer: the net
  // travels in the store.
  const bool keep = selfplay::is_postgres_location(store.location());
  row.id = store.add_model(row, logs, keep ? bytes : std::string());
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

// A model row's net file, here: the recorded path if the file there is
// the one recorded (the machine that wrote it), else the copy fetched from
// the store into this machine's models_dir, checked against the recorded
// SHA-256 before it is kept.
inline std::string model_file(selfplay::Store& store, const selfplay::ModelRow& row) {
  const auto recorded = [&](const std::string& path) {
    return std::filesystem::is_regular_file(path) && file_digest(path) == row.sha256;
  };
  if (recorded(row.path)) return row.path;
  const std::string name = std::filesystem::path(row.path).filename().string();
  const std::string cached = (std::filesystem::path(models_dir(store.location())) / name).string();
  if (cached != row.path && recorded(cached)) return cached;
  const std::optional<std::string> bytes = store.model_weights(row.id);
  if (!bytes)
    throw nn::NnError(row.path + ": " +
                      (std::filesystem::exists(row.path)
                           ? "the file differs from the one recorded for generation " +
                                 std::to_string(row.generation) + " (sha256 mismatch)"
                           : "no such file, and the store keeps no copy of generation " +
                                 std::to_string(row.generation)));
  if (sha256_hex(*bytes) != row.sha256)
    throw nn::NnError(store.location() + ": the net stored for generation " +
                      std::to_string(row.generation) +
                      " is damaged (its sha256 differs from the one recorded)");
  // Written aside and renamed: a reader never sees half a file.
  std::filesystem::create_directories(models_dir(store.location()));
  const std::string part = cached + ".part" + std::to_string(::getpid());
  {
    std::ofstream out(part, std::ios::binary | std::ios::trunc);
    out.write(bytes->data(), static_cast<std::streamsize>(bytes->size()));
    if (!out.flush()) throw nn::NnError(part + ": cannot write the net fetched from the store");
  }
  std::filesystem::rename(part, cached);
  return cached;
}

// Loads a model row's net, refusing one that changed since it was
// recorded, is damaged, or is for another game.
template <Game S>
LoadedModel load_model(selfplay::Store& store, const selfplay::ModelRow& row, const S& start) {
  const std::string path = model_file(store, row);
  nn::LoadedNet net = nn::load_net(path);
  check_net_for(net, path, start);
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
      return load_model(store, *it, start);
    } catch (const nn::NnError& e) {
      std::fprintf(stderr, "arbor: warning: generation %d is unusable: %s\n", it->generation,
                   e.what());
    }
  }
  return std::nullopt;
}

}  // namespace arbor::cli
