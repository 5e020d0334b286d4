// A thin RAII layer over libpq: a connection to a PostgreSQL server,
// queries with parameters, and write transactions that are retried when
// the server reports a serialization failure or a deadlock.
#pragma once

#include <libpq-fe.h>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "selfplay/store_error.h"

namespace arbor::selfplay {

// One query parameter, sent as text (numbers, text, arrays) or, for bytea,
// as raw bytes.
struct PgParam {
  std::string value;
  bool binary = false;
  bool is_null = false;

  PgParam(std::int64_t v) : value(std::to_string(v)) {}
  PgParam(int v) : value(std::to_string(v)) {}
  PgParam(double v);  // the shortest text that reads back exactly
  PgParam(std::string v) : value(std::move(v)) {}
  PgParam(const char* v) : value(v) {}
  static PgParam null() {
    PgParam p("");
    p.is_null = true;
    return p;
  }
  static PgParam bytes(std::string v) {
    PgParam p(std::move(v));
    p.binary = true;
    return p;
  }
};

// The database a location names (its dbname, else PGDATABASE's, else the
// user's name, as libpq chooses).
std::string pg_database_name(const std::string& location);

// A query's rows, read as text.
class PgResult {
 public:
  explicit PgResult(PGresult* r) : r_(r, &PQclear) {}
  int rows() const { return PQntuples(r_.get()); }
  bool is_null(int row, int col) const { return PQgetisnull(r_.get(), row, col) != 0; }
  std::string text(int row, int col) const;
  std::int64_t integer(int row, int col) const;
  double real(int row, int col) const;
  std::string bytes(int row, int col) const;  // a bytea column, unescaped

 private:
  std::unique_ptr<PGresult, decltype(&PQclear)> r_;
};

// "postgresql://user@host/db" or any libpq connection string; the PG*
// environment variables and the password file fill in what it leaves out.
// A password written in the location itself is refused: it would show in
// the process list and the shell history.
class PgConnection {
 public:
  explicit PgConnection(const std::string& location);
  ~PgConnection();
  PgConnection(const PgConnection&) = delete;
  PgConnection& operator=(const PgConnection&) = delete;

  // For messages: the location as given (it holds no password).
  const std::string& location() const { return location_; }

  // One or more statements without parameters.
  void exec(std::string_view sql);
  PgResult query(const std::string& sql, const std::vector<PgParam>& params = {});

  // Runs `body` inside BEGIN ... COMMIT; a serialization failure or a
  // deadlock retries the whole transaction (with back-off), any other
  // exception rolls back and propagates: nothing is half-written.
  template <class F>
  void write(F&& body);
  // `body` inside one REPEATABLE READ, READ ONLY transaction: a consistent
  // snapshot while writers go on.
  template <class F>
  auto snapshot(F&& body);

 private:
  // Whether the last failed query was a serialization failure or a
  // deadlock (SQLSTATE 40001, 40P01): worth running the transaction again.
  bool last_failure_is_transient() const { return transient_; }
  void rollback() noexcept;
  [[noreturn]] void fail(const std::string& what, PGresult* r);
  void backoff(int attempt) const;

  PGconn* conn_ = nullptr;
  std::string location_;
  bool transient_ = false;
};

template <class F>
void PgConnection::write(F&& body) {
  for (int attempt = 0;; ++attempt) {
    exec("BEGIN");
    transient_ = false;  // only this attempt's failure may call for another
    try {
      body();
      exec("COMMIT");
      return;
    } catch (const StoreError&) {
      rollback();
      if (!last_failure_is_transient() || attempt >= 20) throw;
    } catch (...) {
      rollback();
      throw;
    }
    backoff(attempt);
  }
}

template <class F>
auto PgConnection::snapshot(F&& body) {
  exec("BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY");
  try {
    auto result = body();
    exec("COMMIT");
    return result;
  } catch (...) {
    rollback();
    throw;
  }
}

}  // namespace arbor::selfplay
