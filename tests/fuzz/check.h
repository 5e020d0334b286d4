// What a fuzz target asserts beyond "no crash": a broken invariant aborts
// with its reason, which both libFuzzer and the corpus replay report.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace arbor::fuzz {

[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz invariant broken: %s\n", what.c_str());
  std::abort();
}

inline void require(bool ok, const std::string& what) {
  if (!ok) fail(what);
}

}  // namespace arbor::fuzz
