// The fast board against the naive reference, move by move, over thousands
// of seeded random games: the legality of every point, the stones, the
// captures, the Zobrist key and the area score must agree after every move.
#include <gtest/gtest.h>

#include "games/go/state.h"
#include "tests/support/naive_go.h"

namespace arbor {
namespace {

struct Plan {
  int size;
  int games;
};

// 10,000 games in all in the Release build; a tenth under the sanitizers.
#ifdef NDEBUG
constexpr int kScale = 1;
#else
constexpr int kScale = 10;
#endif

class Differential : public ::testing::TestWithParam<Plan> {};

std::uint64_t naive_hash(const go::State& s, const testing::NaiveGo& naive) {
  std::uint64_t h = 0;
  for (int r = 0; r < naive.size(); ++r)
    for (int c = 0; c < naive.size(); ++c)
      if (naive.at(r, c) != '.')
        h ^= go::Board::stone_key(s.board().point(r, c),
                                  naive.at(r, c) == 'X' ? go::kBlack : go::kWhite);
  return h;
}

TEST_P(Differential, FastBoardAgreesWithNaiveReference) {
  const Plan plan = GetParam();
  const int games = std::max(1, plan.games / kScale);
  long long moves = 0, captures = 0;
  for (int g = 0; g < games; ++g) {
    Rng rng(static_cast<std::uint64_t>(plan.size * 100000 + g));
    go::Rules rules = go::default_rules(plan.size);
    rules.allow_suicide = g % 10 == 9;  // a tenth of the games under Tromp-Taylor's suicide rule
    go::State s(plan.size, rules);
    testing::NaiveGo naive(plan.size, rules.allow_suicide);
    ActionList actions;
    while (!s.is_terminal()) {
      const go::Color me = s.color_to_move();
      const char mine = me == go::kBlack ? 'X' : 'O';
      for (int r = 0; r < plan.size; ++r)
        for (int c = 0; c < plan.size; ++c)
          ASSERT_EQ(s.is_legal_move(me, s.board().point(r, c)), naive.is_legal(r, c, mine))
              << "game " << g << " ply " << s.ply() << " point " << r << "," << c << "\n"
              << s.to_string();
      s.legal_actions(actions);
      const Action a = actions[rng.uniform(static_cast<std::uint32_t>(actions.size()))];
      s.apply(a);
      if (a != s.pass_action()) naive.play(a / plan.size, a % plan.size, mine);
      ++moves;
      for (int r = 0; r < plan.size; ++r)
        for (int c = 0; c < plan.size; ++c)
          ASSERT_EQ(".XO"[s.board().at(s.board().point(r, c))], naive.at(r, c));
      ASSERT_EQ(s.board().captures(go::kBlack), naive.captured_by('X'));
      ASSERT_EQ(s.board().captures(go::kWhite), naive.captured_by('O'));
      ASSERT_EQ(s.board().stones_hash(), naive_hash(s, naive));
      ASSERT_EQ(s.hash(), s.compute_hash());
      ASSERT_EQ(s.board().area_score(), naive.area_score());
    }
    ASSERT_TRUE(s.board().is_consistent());
    captures += s.board().captures(go::kBlack) + s.board().captures(go::kWhite);
  }
  // The games must exercise what is being compared.
  EXPECT_GT(captures, moves / 20) << "too few captures for a meaningful comparison";
  RecordProperty("games", games);
}

INSTANTIATE_TEST_SUITE_P(Sizes, Differential,
                         ::testing::Values(Plan{5, 8500}, Plan{9, 1400}, Plan{13, 80},
                                           Plan{19, 20}),
                         [](const auto& param_info) {
                           return "size" + std::to_string(param_info.param.size);
                         });

}  // namespace
}  // namespace arbor
