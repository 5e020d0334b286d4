// Hand-checked facts about the two tiny games, and the solver against known
// numbers (tic-tac-toe's position count and value, Bouton's theorem for Nim).
#include <gtest/gtest.h>

#include <array>
#include <set>

#include "games/nim.h"
#include "games/tictactoe.h"
#include "tests/support/minimax.h"

namespace arbor {
namespace {

tictactoe::State play(std::initializer_list<Action> moves) {
  tictactoe::State s;
  for (Action a : moves) s.apply(a);
  return s;
}

TEST(TicTacToe, RowColumnAndDiagonalWins) {
  EXPECT_EQ(play({0, 3, 1, 4, 2}).winner(), 0);     // top row for X
  EXPECT_EQ(play({0, 1, 3, 4, 8, 7}).winner(), 1);  // middle column for O
  EXPECT_EQ(play({2, 0, 4, 1, 6}).winner(), 0);     // anti-diagonal
  const auto s = play({0, 3, 1, 4, 2});
  EXPECT_TRUE(s.is_terminal());
  EXPECT_EQ(s.returns()[0], 1.0f);
  EXPECT_EQ(s.returns()[1], -1.0f);
}

TEST(TicTacToe, FullBoardWithoutLineIsADraw) {
  // X O X / X O O / O X X
  const auto s = play({0, 1, 2, 4, 3, 5, 7, 6, 8});
  EXPECT_TRUE(s.is_terminal());
  EXPECT_EQ(s.winner(), -1);
  EXPECT_EQ(s.returns(), kDraw);
}

TEST(TicTacToe, ParsesCellNamesAndRejectsJunk) {
  tictactoe::State s;
  EXPECT_EQ(s.parse_action("b2"), 4);
  EXPECT_EQ(s.parse_action("C3"), 8);
  EXPECT_EQ(s.parse_action("1"), 0);
  EXPECT_FALSE(s.parse_action("d1"));
  EXPECT_FALSE(s.parse_action("b4"));
  EXPECT_FALSE(s.parse_action("b22"));
}

TEST(TicTacToe, SolverKnowsTheGame) {
  // 5,478 legal positions, 958 of them terminal (a classic count).
  EXPECT_EQ(testing::reachable_positions(tictactoe::State{}).size(), 5478u - 958u);
  testing::Minimax<tictactoe::State> solver;
  EXPECT_EQ(solver.value(tictactoe::State{}), 0.0f);  // perfect play draws
  // X in a corner, O on an adjacent edge: X wins.
  EXPECT_EQ(solver.value(play({0, 1})), 1.0f);
  // X in a corner: O's only drawing reply is the centre.
  EXPECT_EQ(solver.optimal_actions(play({0})), std::vector<Action>{4});
}

TEST(Nim, SolverAgreesWithBoutonsTheorem) {
  testing::Minimax<nim::State> solver;
  const auto positions = testing::reachable_positions(nim::State{3, 4, 5});
  std::set<std::array<int, 3>> piles;
  for (const auto& s : positions) piles.insert({s.pile(0), s.pile(1), s.pile(2)});
  EXPECT_EQ(piles.size(), 4u * 5u * 6u - 1u);  // every pile combination but 0-0-0
  for (const auto& s : positions)
    EXPECT_EQ(solver.value(s), s.nim_sum() != 0 ? 1.0f : -1.0f) << s.to_string();
}

TEST(Nim, ActionsTakeStonesAndLastTakerWins) {
  nim::State s{1, 2};
  EXPECT_EQ(s.num_actions(), 4);
  EXPECT_TRUE(s.is_legal(*s.parse_action("2:2")));
  EXPECT_FALSE(s.is_legal(*s.parse_action("1:2")));
  s.apply(*s.parse_action("2:2"));
  EXPECT_EQ(s.pile(1), 0);
  s.apply(*s.parse_action("1:1"));
  EXPECT_TRUE(s.is_terminal());
  EXPECT_EQ(s.returns()[1], 1.0f);  // the second player took the last stone
}

}  // namespace
}  // namespace arbor
