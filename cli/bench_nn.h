// `arbor bench nn`: network forward and training throughput, side by side
// over presets, board sizes and batch sizes in one run.
#pragma once

#include <string>

namespace arbor::cli {

struct NnBenchConfig {
  std::string preset = "small";  // or "all"
  int size = 9;                  // 0: 9, 15 and 19
  int planes = 17;
  std::string batches = "1,8,32,128";
  int train_batch = 256;
  double seconds = 1.0;
  int threads = 1;  // 2: two nets, one per thread, measured together
  // k > 0: each figure also for the same net with global pooling every k
  // blocks, on the next line, so that its cost is read side by side.
  int global_pool = 0;
  std::int64_t seed = 1;
};

int run_nn_bench(const NnBenchConfig& config);

}  // namespace arbor::cli
