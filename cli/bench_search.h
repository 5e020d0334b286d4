// The fixed search workload behind `arbor bench`: a few positions, one
// thread, fixed seeds and playouts. The total node count is the signature;
// a change that alters search behaviour changes it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace arbor::cli {

struct BenchLine {
  std::string name;
  int playouts = 0;
  std::uint32_t nodes = 0;
  double seconds = 0.0;
  std::string best;
};

struct BenchResult {
  std::vector<BenchLine> lines;
  std::uint64_t signature = 0;
};

BenchResult run_search_bench();

// What run_search_bench() gives in every build (Release and the sanitizer
// builds alike since -ffp-contract=off). Change it only in a commit that
// says why the search changed.
inline constexpr std::uint64_t kBenchSignature = 539405;

}  // namespace arbor::cli
