#include <mutex>
#include <type_traits>

#include "selfplay/sqlite.h"
#include "selfplay/store.h"
#include "selfplay/store_rows.h"

namespace arbor::selfplay {
namespace {

using rows::join_moves;
using rows::now_utc;

// Each schema version's statements; migrations run them in order.
const char* const kSchema[] = {
    // version 1
    R"(CREATE TABLE runs (id INTEGER PRIMARY KEY, game TEXT NOT NULL, rules TEXT NOT NULL,
                          config TEXT NOT NULL, created TEXT NOT NULL);
       CREATE TABLE models (id INTEGER PRIMARY KEY, generation INTEGER NOT NULL UNIQUE,
                            path TEXT NOT NULL, sha256 TEXT NOT NULL, created TEXT NOT NULL,
                            metrics TEXT NOT NULL DEFAULT '', promoted INTEGER NOT NULL DEFAULT 0);
       CREATE TABLE games (id INTEGER PRIMARY KEY, model INTEGER NOT NULL, seed INTEGER NOT NULL,
                           worker TEXT NOT NULL, result REAL NOT NULL, length INTEGER NOT NULL,
                           moves TEXT NOT NULL, seconds REAL NOT NULL, samples INTEGER NOT NULL,
                           created TEXT NOT NULL);
       CREATE TABLE samples (id INTEGER PRIMARY KEY, game INTEGER NOT NULL REFERENCES games(id),
                             ply INTEGER NOT NULL, policy BLOB NOT NULL, z REAL NOT NULL,
                             to_move INTEGER NOT NULL, root_value REAL NOT NULL);
       CREATE TABLE training (id INTEGER PRIMARY KEY, model INTEGER NOT NULL, step INTEGER NOT NULL,
                              policy_loss REAL NOT NULL, value_loss REAL NOT NULL, l2 REAL NOT NULL,
                              lr REAL NOT NULL, created TEXT NOT NULL);
       CREATE TABLE gates (id INTEGER PRIMARY KEY, candidate INTEGER NOT NULL, best INTEGER NOT NULL,
                           wins INTEGER NOT NULL, losses INTEGER NOT NULL, draws INTEGER NOT NULL,
                           promoted INTEGER NOT NULL, created TEXT NOT NULL);)",
    // version 2: games know their source; models have roles, each with its
    // own generations (SQLite cannot drop the old UNIQUE, so the table is
    // rebuilt).
    R"(ALTER TABLE games ADD COLUMN source TEXT NOT NULL DEFAULT 'selfplay';
       CREATE INDEX games_by_source ON games (source);
       CREATE INDEX samples_by_game ON samples (game);
       CREATE TABLE models_v2 (id INTEGER PRIMARY KEY, role TEXT NOT NULL DEFAULT 'zero',
                               generation INTEGER NOT NULL, path TEXT NOT NULL,
                               sha256 TEXT NOT NULL, created TEXT NOT NULL,
                               metrics TEXT NOT NULL DEFAULT '',
                               promoted INTEGER NOT NULL DEFAULT 0, UNIQUE (role, generation));
       INSERT INTO models_v2 (id, role, generation, path, sha256, created, metrics, promoted)
         SELECT id, 'zero', generation, path, sha256, created, metrics, promoted FROM models;
       DROP TABLE models;
       ALTER TABLE models_v2 RENAME TO models;)",
    // version 3: which self-play games were played out without resigning
    // (the resign threshold is calibrated on them).
    R"(ALTER TABLE games ADD COLUMN no_resign INTEGER NOT NULL DEFAULT 0;)",
    // version 4: a model's net file itself, where the store keeps it.
    R"(ALTER TABLE models ADD COLUMN weights BLOB;)",
};
static_assert(std::size(kSchema) == kSchemaVersion);

class SqliteStore final : public Store {
 public:
  SqliteStore(const std::string& path, bool create) : db_(path, create) { migrate(); }
  SqliteStore(const std::string& path, Database::ReadOnly) : db_(path, Database::ReadOnly{}) {
    std::string text = "0";
    try {
      Statement get(db_.handle(), "SELECT value FROM meta WHERE key = 'schema_version'");
      if (get.step()) text = get.text(0);
    } catch (const StoreError&) {  // no meta table: not a store, or an empty one
    }
    const int version = rows::schema_version_of(text, db_.path());
    if (version != kSchemaVersion)
      throw StoreError(db_.path() + ": opened read-only, and its schema version " +
                       std::to_string(version) + " is not this build's (" +
                       std::to_string(kSchemaVersion) + "); open it once where it can be written");
  }

  const std::string& location() const override { return db_.path(); }

  std::optional<RunInfo> run() override {
    std::lock_guard lock(mutex_);
    Statement st(db_.handle(), "SELECT game, rules, config FROM runs ORDER BY id LIMIT 1");
    if (!st.step()) return std::nullopt;
    return RunInfo{st.text(0), st.text(1), st.text(2)};
  }

  void set_run(const RunInfo& r) override {
    std::lock_guard lock(mutex_);
    db_.write([&] {
      Statement st(db_.handle(),
                   "INSERT INTO runs (game, rules, config, created) VALUES (?, ?, ?, ?)");
      st.bind(1, r.game).bind(2, r.rules).bind(3, r.config).bind(4, now_utc()).step();
    });
  }

  std::int64_t add_game(const GameRecord& g) override {
    std::lock_guard lock(mutex_);
    std::int64_t id = 0;
    db_.write([&] {
      Statement game(db_.handle(),
                     "INSERT INTO games (model, seed, worker, result, length, moves, seconds, "
                     "samples, created, source, no_resign) "
                     "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
      game.bind(1, g.model)
          .bind(2, static_cast<std::int64_t>(g.seed))
          .bind(3, g.worker)
          .bind(4, static_cast<double>(g.result))
          .bind(5, static_cast<std::int64_t>(g.moves.size()))
          .bind(6, join_moves(g.moves))
          .bind(7, g.seconds)
          .bind(8, static_cast<std::int64_t>(g.samples.size()))
          .bind(9, now_utc())
          .bind(10, g.source)
          .bind(11, static_cast<std::int64_t>(g.no_resign ? 1 : 0))
          .step();
      id = sqlite3_last_insert_rowid(db_.handle());
      Statement sample(db_.handle(),
                       "INSERT INTO samples (game, ply, policy, z, to_move, root_value) VALUES (?, "
                       "?, ?, ?, ?, ?)");
      for (const SampleRecord& s : g.samples) {
        sample.reset();
        sample.bind(1, id)
            .bind(2, static_cast<std::int64_t>(s.ply))
            .bind_blob(3, encode_policy(s.policy))
            .bind(4, static_cast<double>(s.z))
            .bind(5, static_cast<std::int64_t>(s.to_move))
            .bind(6, static_cast<double>(s.root_value))
            .step();
      }
    });
    return id;
  }

  std::int64_t game_count() override {
    std::lock_guard lock(mutex_);
    return scalar("SELECT count(*) FROM games");
  }
  std::int64_t sample_count() override {
    std::lock_guard lock(mutex_);
    return scalar("SELECT count(*) FROM samples");
  }

  std::int64_t game_count(const std::string& source) override {
    std::lock_guard lock(mutex_);
    Statement st(db_.handle(), "SELECT count(*) FROM games WHERE source = ?");
    st.bind(1, source);
    return st.step() ? st.integer(0) : 0;
  }

  std::vector<ResignTrace> no_resign_traces(int limit) override {
    std::lock_guard lock(mutex_);
    std::vector<ResignTrace> out;
    std::vector<std::int64_t> ids;
    {
      Statement games(db_.handle(),
                      "SELECT id, result FROM games WHERE source = ? AND no_resign = 1 ORDER BY id "
                      "DESC LIMIT ?");
      games.bind(1, std::string(kSelfplaySource)).bind(2, static_cast<std::int64_t>(limit));
      while (games.step()) {
        ids.push_back(games.integer(0));
        out.push_back({static_cast<float>(games.real(1)), {}});
      }
    }
    Statement values(db_.handle(),
                     "SELECT to_move, root_value FROM samples WHERE game = ? ORDER BY ply");
    for (std::size_t i = 0; i < ids.size(); ++i) {
      values.reset();
      values.bind(1, ids[i]);
      while (values.step())
        out[i].values.emplace_back(static_cast<int>(values.integer(0)),
                                   static_cast<float>(values.real(1)));
    }
    return out;
  }

  std::vector<std::pair<std::int64_t, GameRecord>> games_after(std::int64_t after,
                                                               int limit) override {
    std::lock_guard lock(mutex_);
    return snapshot([&] {
      std::vector<std::pair<std::int64_t, GameRecord>> out;
      Statement games(db_.handle(),
                      "SELECT id, model, seed, worker, result, moves, seconds, source, no_resign "
                      "FROM games WHERE id > ? ORDER BY id LIMIT ?");
      games.bind(1, after).bind(2, static_cast<std::int64_t>(limit));
      while (games.step()) {
        GameRecord g;
        g.model = games.integer(1);
        g.seed = static_cast<std::uint64_t>(games.integer(2));
        g.worker = games.text(3);
        g.result = static_cast<float>(games.real(4));
        g.moves = rows::split_moves(games.text(5), db_.path());
        g.seconds = games.real(6);
        g.source = games.text(7);
        g.no_resign = games.integer(8) != 0;
        out.emplace_back(games.integer(0), std::move(g));
      }
      if (out.empty()) return out;
      Statement samples(db_.handle(),
                        "SELECT game, ply, policy, z, to_move, root_value FROM samples WHERE game "
                        ">= ? AND game <= ? ORDER BY game, id");
      samples.bind(1, out.front().first).bind(2, out.back().first);
      std::size_t i = 0;
      while (samples.step()) {
        while (i < out.size() && out[i].first < samples.integer(0)) ++i;
        if (i == out.size() || out[i].first != samples.integer(0)) continue;
        out[i].second.samples.push_back(
            {static_cast<int>(samples.integer(1)), decode_policy(samples.blob(2)),
             static_cast<float>(samples.real(3)), static_cast<int>(samples.integer(4)),
             static_cast<float>(samples.real(5))});
      }
      return out;
    });
  }

  bool has_game(const std::string& source, const std::vector<int>& moves) override {
    std::lock_guard lock(mutex_);
    Statement st(db_.handle(), "SELECT 1 FROM games WHERE source = ? AND moves = ? LIMIT 1");
    st.bind(1, source).bind(2, join_moves(moves));
    return st.step();
  }

  std::vector<std::int64_t> sample_ids(const std::string& source, Split split) override {
    std::lock_guard lock(mutex_);
    std::string sql = "SELECT s.id FROM samples s JOIN games g ON g.id = s.game WHERE g.source = ?";
    const std::string every = std::to_string(kHeldOutEvery);
    if (split == Split::kTrain) sql += " AND g.id % " + every + " != 0";
    if (split == Split::kHeldOut) sql += " AND g.id % " + every + " = 0";
    Statement st(db_.handle(), sql + " ORDER BY s.id");
    st.bind(1, source);
    std::vector<std::int64_t> out;
    while (st.step()) out.push_back(st.integer(0));
    return out;
  }

  std::vector<StoredSample> samples_by_id(const std::vector<std::int64_t>& ids) override {
    std::lock_guard lock(mutex_);
    return snapshot([&] {
      std::vector<StoredSample> out;
      Statement st(
          db_.handle(),
          "SELECT s.id, s.ply, s.policy, s.z, g.moves, g.seed, s.root_value FROM samples s "
          "JOIN games g ON "
          "g.id = s.game WHERE s.id = ?");
      for (const std::int64_t id : ids) {
        st.reset();
        st.bind(1, id);
        if (!st.step()) throw StoreError(db_.path() + ": no sample " + std::to_string(id));
        out.push_back(sample_of(st));
      }
      return out;
    });
  }

  std::vector<StoredSample> sample_window(std::int64_t window, int n, Rng& rng) override {
    std::lock_guard lock(mutex_);
    return snapshot([&] {
      std::vector<StoredSample> out;
      const std::int64_t top = scalar("SELECT coalesce(max(id), 0) FROM samples");
      const std::int64_t count = scalar("SELECT count(*) FROM samples");
      if (count == 0) return out;
      const std::int64_t low = scalar_bound("SELECT coalesce(min(id), 0) FROM samples WHERE id > ?",
                                            rows::window_floor(top, window));
      Statement st(
          db_.handle(),
          "SELECT s.id, s.ply, s.policy, s.z, g.moves, g.seed, s.root_value FROM samples s "
          "JOIN games g "
          "ON g.id = s.game "
          "WHERE s.id >= ? ORDER BY s.id LIMIT 1");
      // Ids are dense within a run, so a uniform id is a uniform sample; a
      // gap (none today) would give its successor.
      for (const std::int64_t pick : rows::window_picks(low, top, n, rng)) {
        st.reset();
        st.bind(1, pick);
        if (!st.step()) continue;
        out.push_back(sample_of(st));
      }
      return out;
    });
  }

  std::int64_t add_model(const ModelRow& m, const std::vector<TrainingLog>& logs,
                         const std::string& weights) override {
    std::lock_guard lock(mutex_);
    std::int64_t id = 0;
    db_.write([&] {
      const std::string when = now_utc();
      Statement st(db_.handle(),
                   "INSERT INTO models (generation, path, sha256, created, metrics, promoted, "
                   "role, weights) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
      st.bind(1, static_cast<std::int64_t>(m.generation))
          .bind(2, m.path)
          .bind(3, m.sha256)
          .bind(4, when)
          .bind(5, m.metrics)
          .bind(6, static_cast<std::int64_t>(m.promoted))
          .bind(7, m.role);
      if (weights.empty()) {
        st.bind_null(8);
      } else {
        st.bind_blob(8, weights);
      }
      st.step();
      id = sqlite3_last_insert_rowid(db_.handle());
      Statement log(db_.handle(),
                    "INSERT INTO training (model, step, policy_loss, value_loss, l2, lr, created) "
                    "VALUES (?, ?, ?, ?, ?, ?, ?)");
      for (const TrainingLog& l : logs) {
        log.reset();
        log.bind(1, id).bind(2, static_cast<std::int64_t>(l.step)).bind(3, l.policy);
        log.bind(4, l.value).bind(5, l.l2).bind(6, l.lr).bind(7, when).step();
      }
    });
    return id;
  }

  std::optional<ModelRow> latest_model() override {
    std::lock_guard lock(mutex_);
    return one_model("WHERE role = 'zero' ORDER BY generation DESC LIMIT 1");
  }
  std::optional<ModelRow> best_model() override {
    std::lock_guard lock(mutex_);
    return one_model("WHERE role = 'zero' AND promoted = 1 ORDER BY generation DESC LIMIT 1");
  }
  std::vector<ModelRow> models(const std::string& role) override {
    std::lock_guard lock(mutex_);
    std::vector<ModelRow> out;
    Statement st(db_.handle(),
                 "SELECT id, generation, path, sha256, metrics, promoted, role FROM models WHERE "
                 "role = ? ORDER BY generation");
    st.bind(1, role);
    while (st.step()) out.push_back(model_of(st));
    return out;
  }

  std::optional<std::string> model_weights(std::int64_t model) override {
    std::lock_guard lock(mutex_);
    Statement st(db_.handle(), "SELECT weights FROM models WHERE id = ? AND weights IS NOT NULL");
    st.bind(1, model);
    if (!st.step()) return std::nullopt;
    return st.blob(0);
  }

  std::vector<ModelRow> all_models() override {
    std::lock_guard lock(mutex_);
    std::vector<ModelRow> out;
    Statement st(db_.handle(),
                 "SELECT id, generation, path, sha256, metrics, promoted, role FROM models ORDER "
                 "BY id");
    while (st.step()) out.push_back(model_of(st));
    return out;
  }

  std::vector<TrainingLog> training_logs(const std::string& role) override {
    std::lock_guard lock(mutex_);
    std::vector<TrainingLog> out;
    Statement st(db_.handle(),
                 "SELECT t.model, t.step, t.policy_loss, t.value_loss, t.l2, t.lr FROM training t "
                 "JOIN models m ON m.id = t.model WHERE m.role = ? ORDER BY t.step, t.id");
    st.bind(1, role);
    while (st.step())
      out.push_back({st.integer(0), static_cast<long>(st.integer(1)), st.real(2), st.real(3),
                     st.real(4), st.real(5)});
    return out;
  }

  void add_gate_result(const GateResult& g) override {
    std::lock_guard lock(mutex_);
    db_.write([&] {
      Statement st(db_.handle(),
                   "INSERT INTO gates (candidate, best, wins, losses, draws, promoted, created) "
                   "VALUES (?, ?, ?, ?, ?, ?, ?)");
      st.bind(1, g.candidate).bind(2, g.best).bind(3, static_cast<std::int64_t>(g.wins));
      st.bind(4, static_cast<std::int64_t>(g.losses)).bind(5, static_cast<std::int64_t>(g.draws));
      st.bind(6, static_cast<std::int64_t>(g.promoted)).bind(7, now_utc()).step();
      if (g.promoted) {
        Statement up(db_.handle(), "UPDATE models SET promoted = 1 WHERE id = ?");
        up.bind(1, g.candidate).step();
      }
    });
  }

  std::vector<GateResult> gate_results() override {
    std::lock_guard lock(mutex_);
    std::vector<GateResult> out;
    Statement st(db_.handle(),
                 "SELECT candidate, best, wins, losses, draws, promoted FROM gates ORDER BY id");
    while (st.step())
      out.push_back({st.integer(0), st.integer(1), static_cast<int>(st.integer(2)),
                     static_cast<int>(st.integer(3)), static_cast<int>(st.integer(4)),
                     st.integer(5) != 0});
    return out;
  }

 private:
  // f() inside one read transaction: a consistent snapshot while writers
  // go on.
  template <class F>
  std::invoke_result_t<F> snapshot(F&& f) {
    db_.exec("BEGIN");
    try {
      auto result = f();
      db_.exec("COMMIT");
      return result;
    } catch (...) {
      sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }

  // A row of (id, ply, policy, z, the game's moves, the game's seed, root value).
  StoredSample sample_of(const Statement& st) const {
    StoredSample s;
    s.id = st.integer(0);
    s.policy = decode_policy(st.blob(2));
    s.z = static_cast<float>(st.real(3));
    s.root_value = static_cast<float>(st.real(6));
    s.game_seed = static_cast<std::uint64_t>(st.integer(5));
    rows::split_at_sample(st.text(4), st.integer(1), s.id, db_.path(), s.moves, s.later_moves);
    return s;
  }

  std::int64_t scalar(const char* sql) {
    Statement st(db_.handle(), sql);
    return st.step() ? st.integer(0) : 0;
  }
  std::int64_t scalar_bound(const char* sql, std::int64_t arg) {
    Statement st(db_.handle(), sql);
    st.bind(1, arg);
    return st.step() ? st.integer(0) : 0;
  }
  static ModelRow model_of(const Statement& st) {
    return ModelRow{st.integer(0), static_cast<int>(st.integer(1)),
                    st.text(2),    st.text(3),
                    st.text(4),    st.integer(5) != 0,
                    st.text(6)};
  }
  std::optional<ModelRow> one_model(const std::string& tail) {
    Statement st(
        db_.handle(),
        "SELECT id, generation, path, sha256, metrics, promoted, role FROM models " + tail);
    if (!st.step()) return std::nullopt;
    return model_of(st);
  }

  void migrate() {
    db_.write([&] {
      db_.exec("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
      int version = 0;
      {  // finished before the migrations: an open read would lock their tables
        Statement get(db_.handle(), "SELECT value FROM meta WHERE key = 'schema_version'");
        if (get.step()) version = rows::schema_version_of(get.text(0), db_.path());
      }
      if (version > kSchemaVersion)
        throw StoreError(db_.path() + ": schema version " + std::to_string(version) +
                         " is newer than this build knows (" + std::to_string(kSchemaVersion) +
                         ")");
      for (; version < kSchemaVersion; ++version) db_.exec(kSchema[version]);
      Statement set(db_.handle(),
                    "INSERT OR REPLACE INTO meta (key, value) VALUES ('schema_version', ?)");
      set.bind(1, std::to_string(kSchemaVersion)).step();
    });
  }

  // One connection, so one transaction at a time: callers on several
  // threads (self-play games ending together) take turns here.
  std::mutex mutex_;
  Database db_;
};

}  // namespace

namespace rows {

std::unique_ptr<Store> open_sqlite(const std::string& path, bool create) {
  return std::make_unique<SqliteStore>(path, create);
}

std::unique_ptr<Store> open_sqlite_read_only(const std::string& path) {
  return std::make_unique<SqliteStore>(path, Database::ReadOnly{});
}

}  // namespace rows
}  // namespace arbor::selfplay
