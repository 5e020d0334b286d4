// Fixed openings for gomoku matches, so that a series between two engines
// is not the same game over and over: the 26 three-stone openings of renju
// tournament practice (Black on the centre, White beside it orthogonally,
// "direct", or diagonally, "indirect", Black's second stone anywhere in the
// 5x5 square around the centre), each distinct under the board's
// symmetries. A match plays each from both sides.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "games/gomoku/state.h"

namespace arbor::gomoku {

// Black, White, Black: the stones in the order they were played.
using Opening = std::array<Action, 3>;

// The 26 openings on the board of `rules` (at least 5x5): the 13 direct
// ones, then the 13 indirect, each in row-major order of Black's second
// stone, with White above (direct) or above and right (indirect) of the
// centre.
std::vector<Opening> canonical_openings(const Rules& rules);

// The opening of game `index` (0-based) of a match: games 2k and 2k + 1
// play opening k mod 26, so each side has it once; after the first 52
// games the set comes round again turned by the next board symmetry.
Opening opening_of_game(const Rules& rules, int index);

// The opening's stones played on an empty board of `rules`.
State state_after(const Rules& rules, const Opening& opening);

// "h8 h9 j10": the stones in renju notation.
std::string opening_text(const Rules& rules, const Opening& opening);

}  // namespace arbor::gomoku
