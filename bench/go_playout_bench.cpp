// Light playouts from the empty board, one thread, no tree.
#include <benchmark/benchmark.h>

#include "games/go/state.h"

namespace {

void BM_GoPlayout(benchmark::State& st) {
  const int size = static_cast<int>(st.range(0));
  const arbor::go::Board empty(size);
  arbor::Rng rng(1);
  long score = 0;
  for (auto _ : st) {
    arbor::go::Board b = empty;
    score += b.playout(arbor::go::kBlack, rng, 3 * size * size);
  }
  benchmark::DoNotOptimize(score);
  st.SetItemsProcessed(st.iterations());
  st.counters["playouts/s"] =
      benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GoPlayout)->Arg(9)->Arg(13)->Arg(19);

// What a search pays per playout on top: the state copy and one move.
void BM_GoStateCopyAndPlayout(benchmark::State& st) {
  arbor::go::State root(9);
  arbor::Rng rng(1);
  long score = 0;
  for (auto _ : st) {
    arbor::go::State s = root;
    score += static_cast<long>(s.playout(rng)[0]);
  }
  benchmark::DoNotOptimize(score);
  st.counters["playouts/s"] =
      benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GoStateCopyAndPlayout);

}  // namespace
