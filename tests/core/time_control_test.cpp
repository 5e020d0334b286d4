// The clock as a referee keeps it, and budgets that never lose on time.
#include "core/time_control.h"

#include <gtest/gtest.h>

namespace arbor {
namespace {

TEST(TimeControl, CanadianPeriodsResetAfterTheirStones) {
  TimeSettings s{10.0, Overtime::kCanadian, 30.0, 5, 0, false};
  Clock c = start_clock(s);
  EXPECT_TRUE(charge(s, c, 8.0));
  EXPECT_FALSE(c.in_overtime);
  EXPECT_TRUE(charge(s, c, 3.0));  // 2 s of main time, then 1 s of the period
  EXPECT_TRUE(c.in_overtime);
  EXPECT_DOUBLE_EQ(c.period_left, 29.0);
  EXPECT_EQ(c.stones_left, 4);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(charge(s, c, 1.0));
  EXPECT_DOUBLE_EQ(c.period_left, 30.0);  // five stones played: a fresh period
  EXPECT_EQ(c.stones_left, 5);
  EXPECT_FALSE(charge(s, c, 31.0));
}

TEST(TimeControl, JapanesePeriodsAreLostOnlyWhenUsedUp) {
  TimeSettings s{0.0, Overtime::kJapanese, 10.0, 0, 3, false};
  Clock c = start_clock(s);
  EXPECT_TRUE(c.in_overtime);
  EXPECT_TRUE(charge(s, c, 9.9));
  EXPECT_EQ(c.periods_left, 3);
  EXPECT_TRUE(charge(s, c, 15.0));
  EXPECT_EQ(c.periods_left, 2);
  EXPECT_FALSE(charge(s, c, 25.0));
}

TEST(TimeControl, AbsoluteTimeRunsOut) {
  TimeSettings s{5.0, Overtime::kNone, 0.0, 0, 0, false};
  Clock c = start_clock(s);
  EXPECT_TRUE(charge(s, c, 4.0));
  EXPECT_FALSE(charge(s, c, 1.5));
}

// A whole game's budgets, charged as spent in full plus the lag the budget
// keeps back: the clock must never fall.
void play_out(const TimeSettings& s, int moves, int points) {
  SCOPED_TRACE(::testing::Message() << "main " << s.main_time << " period " << s.period_time);
  Clock c = start_clock(s);
  TimeManagerConfig cfg;
  double total = 0;
  for (int m = 0; m < moves; ++m) {
    const double b = move_budget(s, c, 2 * m, points, cfg);
    ASSERT_GE(b, 0.0) << "move " << m;
    total += b;
    ASSERT_TRUE(charge(s, c, b + cfg.lag * 0.9))
        << "lost on time at move " << m << " budget " << b << " main " << c.main_left << " period "
        << c.period_left << " stones " << c.stones_left;
  }
  EXPECT_GT(total, 0.0);
}

TEST(TimeControl, BudgetsNeverLoseOnTime) {
  // As many moves as the move cap allows one player (3 x points plies).
  play_out({60.0, Overtime::kNone, 0, 0, 0, false}, 121, 81);
  play_out({10.0, Overtime::kNone, 0, 0, 0, false}, 121, 81);
  play_out({60.0, Overtime::kCanadian, 20.0, 10, 0, false}, 121, 81);
  play_out({0.0, Overtime::kCanadian, 10.0, 25, 0, false}, 121, 81);
  play_out({30.0, Overtime::kJapanese, 5.0, 0, 3, false}, 541, 361);
  play_out({600.0, Overtime::kNone, 0, 0, 0, false}, 541, 361);
}

TEST(TimeControl, MainTimeIsSpreadOverTheGame) {
  TimeSettings s{300.0, Overtime::kNone, 0, 0, 0, false};
  const Clock c = start_clock(s);
  const double first = move_budget(s, c, 0, 81);
  // A third of 81 points is 27 moves; the lag of the 122 moves the cap still
  // allows is kept back.
  EXPECT_NEAR(first, (300.0 - 0.05 * 122) / 27.0, 1e-9);
  EXPECT_LT(move_budget(s, c, 0, 361), first);
}

}  // namespace
}  // namespace arbor
