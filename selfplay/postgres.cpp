#include "selfplay/postgres.h"

#include <charconv>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <thread>

namespace arbor::selfplay {

namespace {

// libpq's messages end with a newline (sometimes several lines); one line
// reads better inside ours.
std::string one_line(const char* message) {
  std::string s = message ? message : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  std::string out;
  for (const char c : s) {
    const char d = c == '\n' || c == '\t' ? ' ' : c;
    if (d != ' ' || (!out.empty() && out.back() != ' ')) out += d;
  }
  return out;
}

bool has_password(const std::string& location) {
  char* error = nullptr;
  PQconninfoOption* options = PQconninfoParse(location.c_str(), &error);
  if (options == nullptr) {
    const std::string why = one_line(error);
    PQfreemem(error);
    throw StoreError(location + ": not a PostgreSQL location: " + why);
  }
  bool found = false;
  for (PQconninfoOption* o = options; o->keyword != nullptr; ++o)
    if (std::strcmp(o->keyword, "password") == 0 && o->val != nullptr && *o->val != '\0')
      found = true;
  PQconninfoFree(options);
  return found;
}

std::string option_of(const std::string& location, const char* keyword) {
  char* error = nullptr;
  PQconninfoOption* options = PQconninfoParse(location.c_str(), &error);
  if (options == nullptr) {
    PQfreemem(error);
    return "";
  }
  std::string value;
  for (PQconninfoOption* o = options; o->keyword != nullptr; ++o)
    if (std::strcmp(o->keyword, keyword) == 0 && o->val != nullptr) value = o->val;
  PQconninfoFree(options);
  return value;
}

}  // namespace

std::string pg_database_name(const std::string& location) {
  for (const std::string& name :
       {option_of(location, "dbname"),
        std::string(getenv("PGDATABASE") ? getenv("PGDATABASE") : ""), option_of(location, "user"),
        std::string(getenv("PGUSER") ? getenv("PGUSER") : "")})
    if (!name.empty()) return name;
  const char* user = getenv("USER");
  return user && *user ? user : "arbor";
}

PgParam::PgParam(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  value.assign(buf, ec == std::errc() ? end : buf);
}

std::string PgResult::text(int row, int col) const {
  return std::string(PQgetvalue(r_.get(), row, col),
                     static_cast<std::size_t>(PQgetlength(r_.get(), row, col)));
}

std::int64_t PgResult::integer(int row, int col) const {
  const char* s = PQgetvalue(r_.get(), row, col);
  std::int64_t v = 0;
  std::from_chars(s, s + PQgetlength(r_.get(), row, col), v);
  return v;
}

double PgResult::real(int row, int col) const {
  const char* s = PQgetvalue(r_.get(), row, col);
  double v = 0;
  std::from_chars(s, s + PQgetlength(r_.get(), row, col), v);
  return v;
}

std::string PgResult::bytes(int row, int col) const {
  std::size_t n = 0;
  unsigned char* raw =
      PQunescapeBytea(reinterpret_cast<const unsigned char*>(PQgetvalue(r_.get(), row, col)), &n);
  if (raw == nullptr) throw StoreError("out of memory reading a bytea column");
  std::string out(reinterpret_cast<const char*>(raw), n);
  PQfreemem(raw);
  return out;
}

PgConnection::PgConnection(const std::string& location) : location_(location) {
  if (has_password(location))
    throw StoreError(location_ +
                     ": a password in the location would show in the process list; put it in "
                     "~/.pgpass (or the file PGPASSFILE names) or in PGPASSWORD");
  conn_ = PQconnectdb(location.c_str());
  if (conn_ == nullptr) throw StoreError(location_ + ": cannot connect: out of memory");
  if (PQstatus(conn_) != CONNECTION_OK) {
    const std::string why = one_line(PQerrorMessage(conn_));
    PQfinish(conn_);
    conn_ = nullptr;
    throw StoreError(location_ + ": cannot connect to the PostgreSQL server: " + why);
  }
  // The store's own notices (IF NOT EXISTS and the like) are not the
  // user's business.
  exec("SET client_min_messages = warning");
}

PgConnection::~PgConnection() {
  if (conn_ != nullptr) PQfinish(conn_);
}

void PgConnection::fail(const std::string& what, PGresult* r) {
  const char* state = r ? PQresultErrorField(r, PG_DIAG_SQLSTATE) : nullptr;
  transient_ = state && (std::strcmp(state, "40001") == 0 || std::strcmp(state, "40P01") == 0);
  std::string why = one_line(r ? PQresultErrorMessage(r) : PQerrorMessage(conn_));
  if (why.empty()) why = one_line(PQerrorMessage(conn_));
  if (PQstatus(conn_) == CONNECTION_BAD) why += " (the connection to the server is lost)";
  if (r) PQclear(r);
  throw StoreError(location_ + ": " + what + ": " + why);
}

void PgConnection::exec(std::string_view sql) {
  const std::string text(sql);
  PGresult* r = PQexec(conn_, text.c_str());
  const ExecStatusType status = r ? PQresultStatus(r) : PGRES_FATAL_ERROR;
  if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK)
    fail("'" + text.substr(0, 60) + "' failed", r);
  PQclear(r);
}

PgResult PgConnection::query(const std::string& sql, const std::vector<PgParam>& params) {
  std::vector<const char*> values;
  std::vector<int> lengths, formats;
  for (const PgParam& p : params) {
    values.push_back(p.is_null ? nullptr : p.value.data());
    lengths.push_back(static_cast<int>(p.value.size()));
    formats.push_back(p.binary ? 1 : 0);
  }
  PGresult* r = PQexecParams(conn_, sql.c_str(), static_cast<int>(params.size()), nullptr,
                             values.data(), lengths.data(), formats.data(), 0);
  const ExecStatusType status = r ? PQresultStatus(r) : PGRES_FATAL_ERROR;
  if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK)
    fail("'" + sql.substr(0, 60) + "' failed", r);
  return PgResult(r);
}

void PgConnection::rollback() noexcept {
  if (PGresult* r = PQexec(conn_, "ROLLBACK")) PQclear(r);
}

void PgConnection::backoff(int attempt) const {
  std::this_thread::sleep_for(std::chrono::milliseconds(1 + (1 << std::min(attempt, 8))));
}

}  // namespace arbor::selfplay
