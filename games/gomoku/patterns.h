// Line patterns: what a stone on an empty cell makes along one line, read
// from a table instead of scanning. A cell's line is its ten neighbours
// (five each side) as one player sees them: empty, own, or blocked (the
// opponent's stone or the board's edge), a base-3 key the state keeps up
// to date stone by stone. Five cells each side are exactly what deciding a
// five, a four and an open three through the cell needs, under both rules
// (an overline is seen by the sixth cell).
#pragma once

#include <array>
#include <cstdint>

namespace arbor::gomoku {

// The best a stone makes along one line, counting only fives that would
// include it (so a four elsewhere on the line is not this cell's four).
enum class LineShape : std::uint8_t {
  kNone,
  kThree,      // one more stone on the line makes a four
  kOpenThree,  // one more stone on the line makes an open four
  kFour,       // one five-point
  kOpenFour,   // two or more five-points: a win unless the opponent has a five
  kFive,
};

struct LineInfo {
  LineShape shape = LineShape::kNone;
  // The most own stones (the new one counted) in a five-cell window through
  // the cell free of blocked cells: 0 when no five can ever pass here.
  std::uint8_t room = 0;
};

inline constexpr int kLineNeighbours = 10;
inline constexpr int kLineKeys = 59049;  // 3^10
enum : std::uint8_t { kLineEmpty = 0, kLineOwn = 1, kLineBlocked = 2 };

// The place value in a line key of the neighbour `offset` cells away along
// the line (offset in -5..-1 and 1..5).
constexpr std::uint16_t line_place(int offset) {
  const int digit = offset < 0 ? offset + 5 : offset + 4;
  std::uint16_t v = 1;
  for (int i = 0; i < digit; ++i) v = static_cast<std::uint16_t>(v * 3);
  return v;
}

using LineTable = std::array<LineInfo, kLineKeys>;
// Built on first use, once for each rule, then shared (read-only).
const LineTable& line_table(bool exact_five);

// What a stone on a cell makes over its four lines, for one player.
struct CellThreats {
  std::uint8_t fives = 0;       // lines where it makes five
  std::uint8_t fours = 0;       // lines where it makes a four or an open four
  std::uint8_t open_fours = 0;  // lines where it makes an open four
  std::uint8_t open_threes = 0;
  std::uint8_t threes = 0;  // closed threes: a four next, never an open one
  std::uint8_t room = 0;    // sum over the lines of LineInfo::room
  // An open four or two fours at once: the next move makes five unless the
  // opponent makes one first.
  bool wins() const { return open_fours > 0 || fours >= 2; }
};

}  // namespace arbor::gomoku
