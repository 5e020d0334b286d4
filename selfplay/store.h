// Where a training run lives: the run's game and rules, every self-play game
// with its samples, the model generations, training logs and gate results.
//
// The interface is what workers and the trainer see. Two backends sit
// behind it, chosen by open_store() from the location: a SQLite file (one
// machine; the default) or a PostgreSQL server (postgresql://...: a fleet
// of self-play machines feeding one trainer). Both keep the same schema
// versions and give the same answers, down to the samples a seed draws.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/rng.h"
#include "selfplay/store_error.h"

namespace arbor::selfplay {

inline constexpr int kSchemaVersion = 4;

// Where a game came from: Zero self-play, an expert engine (AlphaGo's
// supervised data), an imported SGF collection, or another pipeline's
// self-play; training and evaluation choose their data by it.
inline const std::string kSelfplaySource = "selfplay";
inline const std::string kExpertSource = "expert";
inline const std::string kSgfSource = "sgf";
inline const std::string kValueSource = "value";  // one position a game, for the value net
// Stratego-lite games of the information-set searchers (`arbor match --game
// stratego --store`): the searcher's root visits and the outcome.
inline const std::string kStrategoSource = "stratego";

// Supervised data is split by game, never by position (the positions of one
// game are correlated): every tenth game by id is held out.
inline constexpr int kHeldOutEvery = 10;
enum class Split { kAll, kTrain, kHeldOut };

struct RunInfo {
  std::string game;    // "tictactoe", "go", ...
  std::string rules;   // e.g. "size=9 komi=7"
  std::string config;  // the self-play configuration as TOML, for the record
};

struct SampleRecord {
  int ply = 0;                                // the position after `ply` moves of the game
  std::vector<std::pair<int, float>> policy;  // sparse visit-count distribution
  float z = 0;                                // outcome for the player to move
  int to_move = 0;
  float root_value = 0;  // the search's value, the mover's view
};

struct GameRecord {
  std::int64_t model = 0;  // 0: no net (uniform priors)
  std::uint64_t seed = 0;
  std::string worker;
  float result = 0;  // for the first player: +1 win, 0 draw, -1 loss
  std::vector<int> moves;
  double seconds = 0;
  std::vector<SampleRecord> samples;
  std::string source = kSelfplaySource;
  bool no_resign = false;  // a self-play game played out to measure false resigns
};

// A no-resign game as the resign calibration sees it: its result and the
// root value of every stored move for the player to move, in ply order.
struct ResignTrace {
  float result = 0;                           // for the first player
  std::vector<std::pair<int, float>> values;  // (player to move, root value for that player)
};

// A sample read back for training: the game's moves up to the sample's ply
// recreate the position.
struct StoredSample {
  std::int64_t id = 0;
  std::vector<int> moves;
  // The rest of the game after the sample's position, to its last move: the
  // final position gives the targets of a net's aux heads.
  std::vector<int> later_moves;
  std::vector<std::pair<int, float>> policy;
  float z = 0;
  float root_value = 0;  // the search's value at the sample, the mover's view
  // The game's seed: where a game's start is dealt rather than fixed (a
  // Stratego game's armies), the start it was played from.
  std::uint64_t game_seed = 0;
};

struct ModelRow {
  std::int64_t id = 0;
  int generation = 0;
  std::string path, sha256, metrics;
  bool promoted = false;
  // "zero" for the Zero loop's generations; the AlphaGo pipeline's nets
  // ("sl-policy", "rollout", ...) keep their own generation counts.
  std::string role = "zero";
};

struct TrainingLog {
  std::int64_t model = 0;  // the model these steps produced (set by add_model)
  long step = 0;           // the optimizer's step count, cumulative over generations
  double policy = 0, value = 0, l2 = 0, lr = 0;
};

struct GateResult {
  std::int64_t candidate = 0, best = 0;
  int wins = 0, losses = 0, draws = 0;
  bool promoted = false;
};

// Implementations are safe to call from several threads.
class Store {
 public:
  virtual ~Store() = default;

  // Where the store is, as it was opened (a file path or a postgresql:// URI).
  virtual const std::string& location() const = 0;

  // The run's identity: written once, then checked on every open.
  virtual std::optional<RunInfo> run() = 0;
  virtual void set_run(const RunInfo& run) = 0;

  // The game row and all its samples in one transaction: a game is either
  // stored whole or not at all. Returns the game's id.
  virtual std::int64_t add_game(const GameRecord& game) = 0;
  virtual std::int64_t game_count() = 0;
  virtual std::int64_t sample_count() = 0;
  // n samples drawn uniformly (with replacement) from the newest `window`.
  virtual std::vector<StoredSample> sample_window(std::int64_t window, int n, Rng& rng) = 0;

  // Games and samples of one source (e.g. kExpertSource), for supervised
  // training: the ids of a split, then the samples themselves.
  virtual std::int64_t game_count(const std::string& source) = 0;
  virtual bool has_game(const std::string& source, const std::vector<int>& moves) = 0;
  virtual std::vector<std::int64_t> sample_ids(const std::string& source, Split split) = 0;
  virtual std::vector<StoredSample> samples_by_id(const std::vector<std::int64_t>& ids) = 0;
  // Up to `limit` games with ids above `after`, in id order, each whole
  // with its samples (a run copied between stores, game by game).
  virtual std::vector<std::pair<std::int64_t, GameRecord>> games_after(std::int64_t after,
                                                                       int limit) = 0;
  // The newest `limit` self-play games played without resigning.
  virtual std::vector<ResignTrace> no_resign_traces(int limit) = 0;

  // A new generation and the training log that produced it, in one
  // transaction: a trainer killed before the commit leaves neither. With
  // `weights` (the net file's bytes) the store keeps the net itself, as a
  // server's store does: its workers share no file system with the trainer.
  virtual std::int64_t add_model(const ModelRow& model, const std::vector<TrainingLog>& logs,
                                 const std::string& weights) = 0;
  std::int64_t add_model(const ModelRow& model, const std::vector<TrainingLog>& logs = {}) {
    return add_model(model, logs, {});
  }
  // The Zero loop's generations (role "zero").
  virtual std::optional<ModelRow> latest_model() = 0;
  virtual std::optional<ModelRow> best_model() = 0;
  std::vector<ModelRow> models() { return models("zero"); }
  // Any role's, by generation.
  virtual std::vector<ModelRow> models(const std::string& role) = 0;
  // Every role's, in the order they were added.
  virtual std::vector<ModelRow> all_models() = 0;
  // The bytes of a model's net file if the store keeps them.
  virtual std::optional<std::string> model_weights(std::int64_t model) = 0;
  // A role's (the Zero loop's by default), in step order.
  virtual std::vector<TrainingLog> training_logs(const std::string& role) = 0;
  std::vector<TrainingLog> training_logs() { return training_logs("zero"); }
  virtual void add_gate_result(const GateResult& gate) = 0;  // promotes the candidate if so
  virtual std::vector<GateResult> gate_results() = 0;        // in the order played
};

// "run.sqlite" (any path): the SQLite backend; "postgresql://user@host/db"
// (or postgres://): the PostgreSQL backend, on a database that exists (the
// PG* environment variables and the password file fill in what the URI
// leaves out; a password in it is refused). Creates the file (if `create`;
// a server's database is never created) and the schema, migrates an older
// schema, refuses a newer one.
std::unique_ptr<Store> open_store(const std::string& location, bool create = true);
// For readers that change nothing (`arbor report`): works on a store the
// user may not write to; every write through it fails. The schema must be
// this build's, since it cannot be migrated.
std::unique_ptr<Store> open_store_read_only(const std::string& location);
bool is_postgres_location(const std::string& location);
// A short name for the run a location holds: the file's stem ("run" for
// runs/run.sqlite), the database's name on a server.
std::string store_name(const std::string& location);

// Sparse policies as blobs: u16 action, f32 probability, little-endian.
std::string encode_policy(const std::vector<std::pair<int, float>>& policy);
std::vector<std::pair<int, float>> decode_policy(const std::string& blob);

}  // namespace arbor::selfplay
