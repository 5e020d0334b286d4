#include "gtp/gtp_client.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <thread>

namespace arbor::gtp {

namespace {
// A dead engine must not kill the controller with SIGPIPE.
struct IgnoreSigpipe {
  IgnoreSigpipe() { std::signal(SIGPIPE, SIG_IGN); }
} ignore_sigpipe;
}  // namespace

GtpClient::GtpClient(const std::string& command_line, const std::string& stderr_path)
    : command_line_(command_line) {
  int in_pipe[2], out_pipe[2];
  if (pipe(in_pipe) != 0) throw EngineFailure("pipe: " + std::string(std::strerror(errno)));
  if (pipe(out_pipe) != 0) {
    close(in_pipe[0]);
    close(in_pipe[1]);
    throw EngineFailure("pipe: " + std::string(std::strerror(errno)));
  }
  pid_ = fork();
  if (pid_ < 0) throw EngineFailure("fork: " + std::string(std::strerror(errno)));
  if (pid_ == 0) {
    dup2(in_pipe[0], 0);
    dup2(out_pipe[1], 1);
    const int err = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (err >= 0) dup2(err, 2);
    close(in_pipe[0]);
    close(in_pipe[1]);
    close(out_pipe[0]);
    close(out_pipe[1]);
    execl("/bin/sh", "sh", "-c", command_line.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(in_pipe[0]);
  close(out_pipe[1]);
  to_engine_ = in_pipe[1];
  from_engine_ = out_pipe[0];
}

GtpClient::~GtpClient() { stop(); }

void GtpClient::stop() {
  if (pid_ <= 0) return;
  if (to_engine_ >= 0) {
    const char quit[] = "quit\n";
    [[maybe_unused]] const auto n = write(to_engine_, quit, sizeof quit - 1);
    close(to_engine_);
    to_engine_ = -1;
  }
  // A moment to leave on its own, then it is stopped.
  for (int i = 0; i < 50; ++i) {
    if (waitpid(pid_, nullptr, WNOHANG) == pid_) {
      pid_ = -1;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  if (from_engine_ >= 0) close(from_engine_);
  from_engine_ = -1;
}

GtpClient::Response GtpClient::send(const std::string& command, double timeout_seconds) {
  if (pid_ <= 0 || to_engine_ < 0) throw EngineFailure("the engine is not running");
  const std::string line = command + "\n";
  std::size_t written = 0;
  while (written < line.size()) {
    const ssize_t n = write(to_engine_, line.data() + written, line.size() - written);
    if (n <= 0) throw EngineFailure("the engine stopped reading (it died?)");
    written += static_cast<std::size_t>(n);
  }
  std::string raw = read_response(timeout_seconds);
  Response r;
  const std::size_t start = raw.find_first_of("=?");
  if (start == std::string::npos)
    throw EngineFailure("malformed response to '" + command + "': " + raw);
  r.ok = raw[start] == '=';
  std::size_t i = start + 1;
  while (i < raw.size() && std::isdigit(static_cast<unsigned char>(raw[i]))) ++i;
  r.text = raw.substr(i);
  while (!r.text.empty() && (r.text.front() == ' ')) r.text.erase(0, 1);
  while (!r.text.empty() &&
         (r.text.back() == '\n' || r.text.back() == '\r' || r.text.back() == ' '))
    r.text.pop_back();
  return r;
}

std::string GtpClient::read_response(double timeout_seconds) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds);
  while (true) {
    // A response ends with an empty line; lines before the first '=' or '?'
    // (stray output) are skipped.
    for (std::size_t pos = 0;;) {
      std::size_t end = buffer_.find("\n\n", pos);
      const std::size_t crlf = buffer_.find("\r\n\r\n", pos);
      std::size_t skip = 2;
      if (crlf != std::string::npos && (end == std::string::npos || crlf < end))
        end = crlf, skip = 4;
      if (end == std::string::npos) break;
      std::string block = buffer_.substr(0, end);
      buffer_.erase(0, end + skip);
      const std::size_t first = block.find_first_not_of("\r\n");
      if (first != std::string::npos && (block[first] == '=' || block[first] == '?'))
        return block.substr(first);
      pos = 0;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0)
      throw EngineFailure("no answer within " + std::to_string(timeout_seconds) + " s");
    pollfd p{from_engine_, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (ready < 0 && errno != EINTR)
      throw EngineFailure("poll: " + std::string(std::strerror(errno)));
    if (ready <= 0) continue;
    char chunk[4096];
    const ssize_t n = read(from_engine_, chunk, sizeof chunk);
    if (n <= 0) throw EngineFailure("the engine closed its output (it died?)");
    buffer_.append(chunk, static_cast<std::size_t>(n));
    if (buffer_.size() > (64u << 20))
      throw EngineFailure("the engine sent more than 64 MB without ending a response");
  }
}

}  // namespace arbor::gtp
