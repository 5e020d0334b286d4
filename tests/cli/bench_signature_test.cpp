// The bench signature is a fingerprint of search behaviour: it must be the
// same on every run, equal to the pinned value, and a cleared search must
// repeat a fresh one.
#include <gtest/gtest.h>

#include "cli/bench_search.h"
#include "engine/mcts.h"
#include "games/go/state.h"

namespace arbor {
namespace {

TEST(BenchSignature, SameOnEveryRun) {
  const auto a = cli::run_search_bench();
  const auto b = cli::run_search_bench();
  ASSERT_EQ(a.lines.size(), b.lines.size());
  for (std::size_t i = 0; i < a.lines.size(); ++i) {
    EXPECT_EQ(a.lines[i].nodes, b.lines[i].nodes) << a.lines[i].name;
    EXPECT_EQ(a.lines[i].best, b.lines[i].best) << a.lines[i].name;
  }
  EXPECT_EQ(a.signature, b.signature);
}

TEST(BenchSignature, EqualsThePinnedValue) {
  // Pinned, as a chess engine pins its bench node count: a commit that
  // changes how the search behaves changes this value, and says why in its
  // message. scripts/test checks `arbor bench` against the same number.
  // Every build: the sanitizer build (-Og) once grew another tree on the
  // empty 9x9 board, as the optimised build contracted the search's
  // multiply-adds into FMAs; with contraction off both grow the same.
  EXPECT_EQ(cli::run_search_bench().signature, cli::kBenchSignature);
}

TEST(BenchSignature, ClearedSearchRepeatsAFreshOne) {
  SearchConfig config;
  config.seed = 17;
  Mcts<go::State, RolloutEvaluator> used(config, RolloutEvaluator{});
  used.set_root(go::State(9));
  used.search(3000);
  go::State other(9);
  other.apply(*other.parse_action("E5"));
  used.advance(*other.parse_action("E5"));
  used.search(1000);
  used.clear(go::State(9));
  const auto again = used.search(3000);
  Mcts<go::State, RolloutEvaluator> fresh(config, RolloutEvaluator{});
  fresh.set_root(go::State(9));
  const auto first = fresh.search(3000);
  EXPECT_EQ(again.nodes, first.nodes);
  ASSERT_EQ(again.children.size(), first.children.size());
  for (std::size_t i = 0; i < first.children.size(); ++i) {
    EXPECT_EQ(again.children[i].action, first.children[i].action);
    EXPECT_EQ(again.children[i].visits, first.children[i].visits);
  }
}

}  // namespace
}  // namespace arbor
