#include "selfplay/sqlite.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <thread>

namespace arbor::selfplay {

namespace {

// What SQLite's "disk I/O error" was: the failed operation, with the
// system's word for it when SQLite kept the errno.
std::string os_reason(sqlite3* db) {
  if (db == nullptr) return "";
  const int rc = sqlite3_extended_errcode(db);
  if ((rc & 0xff) != SQLITE_IOERR && rc != SQLITE_FULL && rc != SQLITE_CANTOPEN) return "";
  std::string what;
  switch (rc) {
    case SQLITE_IOERR_WRITE:
      what = ": a write to the file failed (a full disk, a file-size limit, a failing device)";
      break;
    case SQLITE_IOERR_FSYNC:
      what = ": flushing the file to disk failed";
      break;
    case SQLITE_IOERR_READ:
    case SQLITE_IOERR_SHORT_READ:
      what = ": a read from the file failed";
      break;
    default:
      break;
  }
  if (const int e = sqlite3_system_errno(db); e != 0)
    what += std::string(" (") + std::strerror(e) + ")";
  return what;
}

}  // namespace

void throw_sqlite(sqlite3* db, const std::string& what) {
  const char* file = db ? sqlite3_db_filename(db, "main") : nullptr;
  std::string msg = std::string(file && *file ? file : "database") + ": " + what;
  if (db) msg += ": " + std::string(sqlite3_errmsg(db)) + os_reason(db);
  throw StoreError(msg);
}

Statement::Statement(sqlite3* db, std::string_view sql) : db_(db) {
  if (sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &stmt_, nullptr) !=
      SQLITE_OK)
    throw_sqlite(db, "cannot prepare '" + std::string(sql.substr(0, 60)) + "'");
}
Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::bind(int i, std::int64_t v) {
  sqlite3_bind_int64(stmt_, i, v);
  return *this;
}
Statement& Statement::bind(int i, double v) {
  sqlite3_bind_double(stmt_, i, v);
  return *this;
}
Statement& Statement::bind(int i, const std::string& v) {
  sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  return *this;
}
Statement& Statement::bind_blob(int i, const std::string& v) {
  sqlite3_bind_blob(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  return *this;
}
Statement& Statement::bind_null(int i) {
  sqlite3_bind_null(stmt_, i);
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  throw_sqlite(db_, "statement failed");
}
void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

std::int64_t Statement::integer(int c) const { return sqlite3_column_int64(stmt_, c); }
double Statement::real(int c) const { return sqlite3_column_double(stmt_, c); }
std::string Statement::text(int c) const {
  const auto* p = sqlite3_column_text(stmt_, c);
  return p ? std::string(reinterpret_cast<const char*>(p),
                         static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c)))
           : std::string();
}
std::string Statement::blob(int c) const {
  const void* p = sqlite3_column_blob(stmt_, c);
  return p ? std::string(static_cast<const char*>(p),
                         static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c)))
           : std::string();
}
bool Statement::is_null(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }

void Database::open(const std::string& name, int flags) {
  if (sqlite3_open_v2(name.c_str(), &db_, flags | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
    const std::string msg =
        path_ + ": cannot open the database: " + (db_ ? sqlite3_errmsg(db_) : "out of memory");
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(msg);
  }
  sqlite3_busy_timeout(db_, 30000);
}

namespace {

// Runs sql, retrying with back-off while SQLite reports BUSY or LOCKED at
// once, without waiting out the busy timeout.
void exec_retrying_busy(sqlite3* db, const char* sql, const std::string& what) {
  for (int attempt = 0;; ++attempt) {
    const int rc = sqlite3_exec(db, sql, nullptr, nullptr, nullptr) & 0xff;
    if (rc == SQLITE_OK) return;
    if ((rc != SQLITE_BUSY && rc != SQLITE_LOCKED) || attempt >= 200) throw_sqlite(db, what);
    std::this_thread::sleep_for(std::chrono::milliseconds(5 + 5 * std::min(attempt, 40)));
  }
}

// A path as a file: URI, with the characters a URI gives meaning escaped.
std::string file_uri(const std::string& path, const char* query) {
  std::string uri = "file:";
  for (const char ch : path) {
    if (ch == '?' || ch == '#' || ch == '%') {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", static_cast<unsigned char>(ch));
      uri += buf;
    } else {
      uri += ch;
    }
  }
  return uri + "?" + query;
}

}  // namespace

Database::Database(const std::string& path, ReadOnly) : path_(path) {
  open(file_uri(path, "mode=ro"), SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
  // The first read of a WAL file opens its index, which fails when the
  // index does not exist and cannot be made (a read-only folder); nobody
  // can be writing such a file, so it is read as immutable.
  const int rc = sqlite3_exec(db_, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, nullptr);
  if (rc == SQLITE_OK) {
    close_if_damaged();
    return;
  }
  const int primary = rc & 0xff;
  if (primary != SQLITE_CANTOPEN && primary != SQLITE_READONLY) {
    const std::string msg = path_ + ": cannot read the database: " + sqlite3_errmsg(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(msg);
  }
  sqlite3_close(db_);
  db_ = nullptr;
  // Immutable reading skips the write-ahead log: if one was left with
  // transactions in it (its last writer killed), they would silently be
  // missing, so that case is an error instead.
  std::error_code ec;
  const auto wal = std::filesystem::file_size(path + "-wal", ec);
  if (!ec && wal > 0)
    throw StoreError(path +
                     ": cannot be read here: its write-ahead log holds transactions that "
                     "only a connection allowed to write to the folder can read (open it once "
                     "where it can be written)");
  open(file_uri(path, "mode=ro&immutable=1"), SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
  close_if_damaged();
}

Database::Database(const std::string& path, bool create) : path_(path) {
  open(path, SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0));
  close_if_damaged();
  try {
    // Processes opening a new file at once (a tournament's first matches,
    // workers of a new run) race to switch it to WAL, and SQLite reports
    // the loser BUSY at once, without the busy timeout.
    exec_retrying_busy(db_, "PRAGMA journal_mode=WAL", "cannot set the journal mode");
    exec("PRAGMA synchronous=NORMAL");
    exec("PRAGMA foreign_keys=ON");
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

void Database::close_if_damaged() {
  // The first line quick_check reports ("ok" for a sound file), or SQLite's
  // error when the check itself cannot run (a file that is no database).
  std::string first;
  const auto keep_first = [](void* out, int columns, char** values, char**) {
    auto& text = *static_cast<std::string*>(out);
    if (text.empty() && columns > 0 && values[0] != nullptr) text = values[0];
    return 0;
  };
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, "PRAGMA quick_check", keep_first, &first, &err) & 0xff;
  if (rc != SQLITE_OK) {
    first = err != nullptr ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
  }
  if (rc == SQLITE_OK && first == "ok") return;
  // Another failure (e.g. locked) does not mean the file is damaged.
  const bool damaged = rc == SQLITE_OK || rc == SQLITE_CORRUPT || rc == SQLITE_NOTADB;
  sqlite3_close(db_);
  db_ = nullptr;
  if (!damaged) throw StoreError(path_ + ": cannot read the database: " + first);
  throw StoreError(path_ + ": the database is damaged (SQLite's quick check: " + first +
                   "); nothing was written to it: restore it from a copy, or salvage what it "
                   "holds with the sqlite3 shell's .recover");
}

Database::~Database() { sqlite3_close(db_); }

void Database::exec(std::string_view sql) {
  char* err = nullptr;
  const std::string s(sql);
  if (sqlite3_exec(db_, s.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg =
        path_ + ": " + (err ? err : "error") + os_reason(db_) + " (in '" + s.substr(0, 60) + "')";
    sqlite3_free(err);
    throw StoreError(msg);
  }
}

void Database::begin_immediate() {
  // The busy timeout covers ordinary waits; the retries cover the cases
  // where SQLite reports BUSY at once (a WAL snapshot that must be dropped).
  exec_retrying_busy(db_, "BEGIN IMMEDIATE", "cannot start a write");
}

}  // namespace arbor::selfplay
