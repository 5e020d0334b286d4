#include "core/check.h"

#include <cstdio>
#include <cstdlib>

namespace arbor::detail {

void check_failed(const char* file, int line, const char* expr, const std::string& detail) {
  std::fprintf(stderr, "%s:%d: check failed: %s %s\n", file, line, expr, detail.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace arbor::detail
