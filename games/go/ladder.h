// Ladder reading (shicho) for the net's ladder planes: whether a chain in
// atari, or with two liberties, dies to a ladder. The attacker ataris at
// every turn; the defender runs (extends at its last liberty) or captures
// a stone that ataris it. A chain that reaches three liberties escapes. The
// reading stops after `budget` positions, and a chain it has not proven
// dead by then counts as escaping (a long, branching chase is not what a
// ladder plane is for).
#pragma once

#include "games/go/board.h"

namespace arbor::go {

// Positions a ladder reading may visit: 9x9 ladders run to about 20 moves.
inline constexpr int kLadderBudget = 200;

// The chain at p is in atari and its owner moves first: true if every way
// out still dies in a ladder.
bool dies_in_ladder_escaping(const Board& board, Point p, int budget = kLadderBudget);
// The chain at p has two liberties and the opponent moves first: true if
// an atari starts a ladder that kills it; *first (if given) gets that atari.
bool dies_in_ladder_attacked(const Board& board, Point p, int budget = kLadderBudget,
                             Point* first = nullptr);

}  // namespace arbor::go
