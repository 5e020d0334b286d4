#include "cli/sprt.h"

#include <gtest/gtest.h>

namespace arbor {
namespace {

TEST(Sprt, LogLikelihoodRatioByHand) {
  // 60 wins, 40 losses: s = 0.6, var = (60 * 0.16 + 40 * 0.36) / 100 = 0.24;
  // s0 = 0.5 (0 Elo), s1 = 1 / (1 + 10^(-70/400)) = 1 / 1.668344 = 0.599397;
  // LLR = 100 * 0.099397 * (1.2 - 1.099397) / 0.48 = 2.0832.
  EXPECT_NEAR(cli::expected_score(70), 0.599397, 1e-6);
  EXPECT_NEAR(cli::sprt_llr(60, 0, 40, 0, 70), 2.0832, 1e-3);
  // Evidence for the weaker hypothesis is negative, and no games say nothing.
  EXPECT_LT(cli::sprt_llr(40, 0, 60, 0, 70), 0);
  EXPECT_EQ(cli::sprt_llr(0, 0, 0, 0, 70), 0);
  // Four straight wins against [0, 200]: with half a game each way, s = 0.9,
  // var = (4.5 * 0.01 + 0.5 * 0.81) / 5 = 0.09, s1 = 0.759747, and
  // LLR = 5 * 0.259747 * (1.8 - 1.259747) / 0.18 = 3.898: decided.
  EXPECT_NEAR(cli::sprt_llr(4, 0, 0, 0, 200), 3.898, 1e-3);
  EXPECT_GT(cli::sprt_llr(4, 0, 0, 0, 200), cli::sprt_bounds().upper);
  EXPECT_LT(cli::sprt_llr(3, 0, 0, 0, 200), cli::sprt_bounds().upper);
  const auto b = cli::sprt_bounds();
  EXPECT_NEAR(b.upper, std::log(19.0), 1e-12);  // (1 - 0.05) / 0.05
  EXPECT_NEAR(b.lower, -std::log(19.0), 1e-12);
}

}  // namespace
}  // namespace arbor
