// What a net evaluation pays to encode a 9x9 position, per feature set, side
// by side: the AlphaZero planes, those and liberties, and the ladder reads.
// The positions are 40 random moves into seeded games (chains in atari and
// with two liberties are common there, so the ladder reader has work).
#include <benchmark/benchmark.h>

#include <vector>

#include "games/go/state.h"

namespace {

std::vector<arbor::go::State> midgame_positions(int count) {
  std::vector<arbor::go::State> out;
  arbor::Rng rng(7);
  while (static_cast<int>(out.size()) < count) {
    arbor::go::State s(9);
    for (int ply = 0; ply < 40 && !s.is_terminal(); ++ply) {
      const arbor::go::Point p = s.board().random_move(s.color_to_move(), rng);
      if (!s.is_legal_move(s.color_to_move(), p)) break;
      s.play(s.color_to_move(), p);
    }
    out.push_back(s);
  }
  return out;
}

void BM_GoEncode(benchmark::State& st) {
  const int planes = static_cast<int>(st.range(0));
  const auto positions = midgame_positions(64);
  std::vector<float> out(static_cast<std::size_t>(planes) * 81);
  std::size_t i = 0;
  for (auto _ : st) {
    positions[i++ % positions.size()].encode_as(planes, out);
    benchmark::DoNotOptimize(out.data());
  }
  st.counters["positions/s"] =
      benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GoEncode)->Arg(17)->Arg(24)->Arg(26);

}  // namespace
