// The resign threshold's calibration on no-resign games, checked on
// hand-built games whose false resigns are counted by hand.
#include <gtest/gtest.h>

#include "selfplay/selfplay.h"

namespace arbor::selfplay {
namespace {

// A game won by `winner` (players alternate, Black at ply 0) in which the
// winner's value dips to `winner_low` at its second move, and the loser's
// sinks to `loser_low` at its fourth, later.
ResignTrace game(int winner, float winner_low, float loser_low) {
  ResignTrace t;
  t.result = winner == 0 ? 1.0f : -1.0f;
  for (int ply = 0; ply < 10; ++ply) {
    const int mover = ply % 2;
    float v = mover == winner ? 0.2f : -0.2f;
    if (mover == winner && ply / 2 == 1) v = winner_low;
    if (mover != winner && ply / 2 == 3) v = loser_low;
    t.values.emplace_back(mover, v);
  }
  return t;
}

TEST(ResignCalibration, CountsTheFirstPlayerBelowTheThreshold) {
  const ResignTrace dip = game(1, -0.965f, -0.99f);
  // At -0.97 only the loser falls below: a right resignation.
  EXPECT_EQ(false_resign_share({dip}, -0.97f), 0.0);
  // At -0.96 the winner falls below first: a wrong one.
  EXPECT_EQ(false_resign_share({dip}, -0.96f), 1.0);
  // A draw resigned is wrong too; a game nobody would resign is right.
  ResignTrace draw = game(1, -0.965f, -0.99f);
  draw.result = 0;
  EXPECT_EQ(false_resign_share({draw}, -0.98f), 1.0);
  EXPECT_EQ(false_resign_share({game(0, 0.1f, -0.4f)}, -0.5f), 0.0);
}

TEST(ResignCalibration, PicksTheHighestThresholdWithinTheShare) {
  // 19 games the loser would resign rightly at any threshold from -0.98
  // up, and one whose winner dips to -0.965 first.
  std::vector<ResignTrace> games;
  for (int i = 0; i < 19; ++i) games.push_back(game(i % 2, -0.3f, -0.99f));
  games.push_back(game(0, -0.965f, -0.99f));
  // One wrong resignation in 20 is 5%: every threshold up to -0.5 allows it.
  EXPECT_FLOAT_EQ(calibrated_resign_value(games, 0.05), -0.5f);
  // Below 5%, the threshold must stay under the dip: -0.97.
  EXPECT_NEAR(calibrated_resign_value(games, 0.04), -0.97f, 1e-5);
  // Two such games in 20 (10%) and a 5% target: -0.97 again.
  games[0] = game(0, -0.965f, -0.99f);
  EXPECT_NEAR(calibrated_resign_value(games, 0.05), -0.97f, 1e-5);
  // When even the lowest grid point resigns wrongly too often, never resign.
  std::vector<ResignTrace> hopeless(4, game(1, -0.995f, -0.999f));
  EXPECT_FLOAT_EQ(calibrated_resign_value(hopeless, 0.05), -1.0f);
}

}  // namespace
}  // namespace arbor::selfplay
