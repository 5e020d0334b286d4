// Runs a program as a user would, feeding stdin and capturing both output
// streams and the exit code. Used by the tests of the `arbor` binary.
#pragma once

#include <string>
#include <vector>

namespace arbor::testing {

struct ProcessResult {
  int exit_code = -1;  // 128 + signal when killed by one
  std::string out;
  std::string err;
};

ProcessResult run_process(const std::vector<std::string>& argv, const std::string& input = "");

// A whole file's bytes ("" if it cannot be read).
std::string read_file(const std::string& path);

// A fresh directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace arbor::testing
