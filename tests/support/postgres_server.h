// A throwaway PostgreSQL server for the store's tests: initdb into a fresh
// directory, the server on a Unix socket in that directory with TCP off,
// stopped and removed when the test binary ends, and killed with it if the
// binary dies first. initdb refuses to run as root, so as root the server
// runs as the unprivileged `nobody`.
#pragma once

#include <sys/types.h>

#include <string>

#include "tests/support/process.h"

namespace arbor::testing {

class PostgresServer {
 public:
  // Throws std::runtime_error saying why the server could not start (no
  // server binaries, initdb's or the server's own words).
  // `durable`: the server flushes its log to disk at every commit, as a
  // real one does (fsync on; for benchmarks). Tests do without.
  explicit PostgresServer(bool durable = false);
  ~PostgresServer();
  PostgresServer(const PostgresServer&) = delete;
  PostgresServer& operator=(const PostgresServer&) = delete;

  // A new, empty database on the server; returns its postgresql:// URI.
  std::string new_database();
  // The URI of database `name`.
  std::string location(const std::string& name) const;

  // Stops the server (fast shutdown: clients are disconnected) and starts
  // it again on the same data, for the tests of a server that goes away.
  void stop();
  void start();

 private:
  TempDir dir_;
  bool durable_ = false;
  std::string bindir_;
  pid_t pid_ = -1;
  int databases_ = 0;
};

// The test binary's one server, started at its first use.
PostgresServer& postgres_server();

}  // namespace arbor::testing
