// The controller side of GTP: an engine run as a subprocess (through
// /bin/sh -c, so a command line with arguments works as typed), commands
// written to its stdin and responses read from its stdout with a timeout.
#pragma once

#include <sys/types.h>

#include <stdexcept>
#include <string>

namespace arbor::gtp {

// The engine died, hung past the timeout, or broke the protocol.
class EngineFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class GtpClient {
 public:
  // stderr_path: where the engine's stderr goes ("/dev/null" to drop it).
  explicit GtpClient(const std::string& command_line, const std::string& stderr_path = "/dev/null");
  ~GtpClient();
  GtpClient(const GtpClient&) = delete;
  GtpClient& operator=(const GtpClient&) = delete;

  struct Response {
    bool ok = false;   // '=' rather than '?'
    std::string text;  // without the '=' / '?', the id and the final blank line
  };
  // Throws EngineFailure.
  Response send(const std::string& command, double timeout_seconds);

  const std::string& command_line() const { return command_line_; }

 private:
  std::string read_response(double timeout_seconds);
  void stop();

  std::string command_line_;
  pid_t pid_ = -1;
  int to_engine_ = -1;
  int from_engine_ = -1;
  std::string buffer_;
};

}  // namespace arbor::gtp
