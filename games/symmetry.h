// The dihedral group of the square (8 elements) acting on points of an n x n
// board and on channel-major feature planes. Element bits: 1 = transpose,
// 2 = flip rows, 4 = flip columns, applied in that order.
#pragma once

#include <span>
#include <utility>

#include "games/game.h"

namespace arbor {

inline constexpr int kDihedralCount = 8;

// The dihedral element of a game's symmetry `index` (games/game.h): a game
// with 8 symmetries has the whole group, index for element; one with 2, the
// identity and the mirror of the columns (left to right), all a board keeps
// whose two sides start on different rows (Stratego).
constexpr int dihedral_element(int num_symmetries, int index) {
  return num_symmetries == kDihedralCount || index == 0 ? index : 4;
}

constexpr std::pair<int, int> dihedral_point(int sym, int row, int col, int n) {
  if (sym & 1) std::swap(row, col);
  if (sym & 2) row = n - 1 - row;
  if (sym & 4) col = n - 1 - col;
  return {row, col};
}

// The element that undoes `sym`.
int dihedral_inverse(int sym);

// out = planes of `in` moved by `sym` (a point (r, c) of every plane goes to
// dihedral_point(sym, r, c)). Square boards only; out and in must not alias.
void transform_planes(const PlaneShape& shape, int sym, std::span<const float> in,
                      std::span<float> out);

}  // namespace arbor
