// A thin RAII layer over SQLite's C API: a connection, prepared statements,
// and write transactions that wait out other writers instead of failing.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "selfplay/store_error.h"

namespace arbor::selfplay {

class Statement {
 public:
  Statement(sqlite3* db, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int index, std::int64_t v);
  Statement& bind(int index, double v);
  Statement& bind(int index, const std::string& v);
  Statement& bind_blob(int index, const std::string& v);
  Statement& bind_null(int index);

  // True while a row is available; throws StoreError on failure.
  bool step();
  void reset();

  std::int64_t integer(int column) const;
  double real(int column) const;
  std::string text(int column) const;
  std::string blob(int column) const;
  bool is_null(int column) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

class Database {
 public:
  // Opens (creating if asked) with WAL, synchronous=NORMAL and a busy
  // timeout, so that concurrent writers queue rather than fail. Both
  // constructors refuse a damaged file (PRAGMA quick_check: linear in the
  // file, about 70 ms for 30 MB) before anything reads or writes it:
  // SQLite notices some damage only there, and a write on top of damage it
  // has not noticed can lose what is stored.
  Database(const std::string& path, bool create);
  // Opens for reading only, changing nothing: a store on read-only media or
  // in a folder the user may not write to (where SQLite cannot make the WAL
  // index beside it, the file is read as immutable).
  struct ReadOnly {};
  Database(const std::string& path, ReadOnly);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }
  void exec(std::string_view sql);

  // Runs `body` inside BEGIN IMMEDIATE ... COMMIT; on SQLITE_BUSY the whole
  // transaction is retried (with back-off) instead of surfacing "database
  // is locked". Any exception rolls back: nothing is half-written.
  template <class F>
  void write(F&& body);

 private:
  void begin_immediate();
  void open(const std::string& name, int flags);
  // Closes the connection and throws StoreError when SQLite's quick check
  // finds the file damaged.
  void close_if_damaged();
  sqlite3* db_ = nullptr;
  std::string path_;
};

[[noreturn]] void throw_sqlite(sqlite3* db, const std::string& what);

template <class F>
void Database::write(F&& body) {
  begin_immediate();
  try {
    body();
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

}  // namespace arbor::selfplay
