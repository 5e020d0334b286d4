#include "tests/support/postgres_server.h"

#include <fcntl.h>
#include <grp.h>
#include <libpq-fe.h>
#include <pwd.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace arbor::testing {

namespace {

// pg_config --bindir: where Debian keeps initdb and postgres (out of PATH,
// in /usr/lib/postgresql/N/bin).
std::string pg_config_bindir() {
  std::unique_ptr<FILE, decltype(&pclose)> pipe(popen("pg_config --bindir 2>/dev/null", "r"),
                                                &pclose);
  if (!pipe) return "";
  char buf[512] = {};
  std::string out = fgets(buf, sizeof buf, pipe.get()) ? buf : "";
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

std::string server_bindir() {
  namespace fs = std::filesystem;
  const std::string configured = pg_config_bindir();
  std::vector<std::string> candidates{configured};
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/usr/lib/postgresql", ec))
    candidates.push_back((e.path() / "bin").string());
  for (const std::string& dir : candidates)
    if (!dir.empty() && access((dir + "/initdb").c_str(), X_OK) == 0 &&
        access((dir + "/postgres").c_str(), X_OK) == 0)
      return dir;
  throw std::runtime_error(
      "no PostgreSQL server binaries (initdb, postgres) under pg_config --bindir ('" + configured +
      "') or /usr/lib/postgresql/*/bin: apt-get install postgresql (scripts/setup does)");
}

// The account the server runs as: ourselves, or `nobody` when we are root.
struct Account {
  bool drop = false;
  uid_t uid = 0;
  gid_t gid = 0;
};

Account server_account() {
  Account a;
  if (geteuid() != 0) return a;
  const passwd* nobody = getpwnam("nobody");
  if (nobody == nullptr)
    throw std::runtime_error(
        "the tests run as root, initdb refuses root, and there is no `nobody` account to run "
        "the PostgreSQL server as");
  a.drop = true;
  a.uid = nobody->pw_uid;
  a.gid = nobody->pw_gid;
  return a;
}

// Forks a child that becomes `account`, sends its output to `log` and runs
// argv; with `die_with_parent`, the child gets SIGQUIT (the server's
// immediate shutdown) if this process dies.
pid_t spawn_as(const Account& account, const std::vector<std::string>& argv, const std::string& log,
               bool die_with_parent) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid > 0) return pid;
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
  }
  if (account.drop &&
      (setgroups(0, nullptr) != 0 || setgid(account.gid) != 0 || setuid(account.uid) != 0))
    _exit(126);
  // After the change of user: changing credentials clears the death signal.
  if (die_with_parent && (prctl(PR_SET_PDEATHSIG, SIGQUIT) != 0 || getppid() != parent)) _exit(125);
  execv(args[0], args.data());
  _exit(127);
}

}  // namespace

PostgresServer::PostgresServer(bool durable) : durable_(durable), bindir_(server_bindir()) {
  const Account account = server_account();
  if (account.drop) {
    // The server's user must own its directory; root may still read it.
    if (chown(dir_.path().c_str(), account.uid, account.gid) != 0)
      throw std::runtime_error("cannot give " + dir_.path() + " to the server's account");
  }
  const std::string log = dir_.file("initdb.log");
  const pid_t init = spawn_as(account,
                              {bindir_ + "/initdb", "-D", dir_.file("data"), "-U", "arbor",
                               "--auth=trust", "-E", "UTF8", "--no-sync", "--no-instructions"},
                              log, false);
  int status = 0;
  waitpid(init, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("initdb failed (status " + std::to_string(status) +
                             "): " + read_file(log));
  start();
}

void PostgresServer::start() {
  const Account account = server_account();
  const std::string log = dir_.file("server.log");
  pid_ = spawn_as(
      account,
      {bindir_ + "/postgres", "-D", dir_.file("data"), "-k", dir_.path(), "-c",
       "listen_addresses=", "-c", durable_ ? "fsync=on" : "fsync=off", "-c", "max_connections=100"},
      log, true);
  const std::string ping = "host=" + dir_.path() + " dbname=postgres user=arbor";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (PQping(ping.c_str()) != PQPING_OK) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      throw std::runtime_error("the PostgreSQL server stopped while starting: " + read_file(log));
    }
    if (std::chrono::steady_clock::now() > deadline) {
      stop();
      throw std::runtime_error("the PostgreSQL server did not answer within 60 s: " +
                               read_file(log));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void PostgresServer::stop() {
  if (pid_ <= 0) return;
  kill(pid_, SIGINT);  // fast shutdown
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
}

PostgresServer::~PostgresServer() { stop(); }

std::string PostgresServer::location(const std::string& name) const {
  return "postgresql:///" + name + "?host=" + dir_.path() + "&user=arbor";
}

std::string PostgresServer::new_database() {
  std::string name = "t";  // (one + at a time: GCC 12 warns on "t" + to_string)
  name += std::to_string(++databases_);
  std::unique_ptr<PGconn, decltype(&PQfinish)> conn(PQconnectdb(location("postgres").c_str()),
                                                    &PQfinish);
  if (PQstatus(conn.get()) != CONNECTION_OK)
    throw std::runtime_error("cannot connect to the test server: " +
                             std::string(PQerrorMessage(conn.get())));
  std::unique_ptr<PGresult, decltype(&PQclear)> r(
      PQexec(conn.get(), ("CREATE DATABASE " + name).c_str()), &PQclear);
  if (PQresultStatus(r.get()) != PGRES_COMMAND_OK)
    throw std::runtime_error("CREATE DATABASE " + name + ": " +
                             std::string(PQerrorMessage(conn.get())));
  return location(name);
}

PostgresServer& postgres_server() {
  static PostgresServer server;
  return server;
}

}  // namespace arbor::testing
