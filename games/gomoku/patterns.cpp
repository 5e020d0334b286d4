#include "games/gomoku/patterns.h"

namespace arbor::gomoku {
namespace {

constexpr int kCentre = 5;  // index of the cell itself in an 11-cell line
using Line = std::array<std::uint8_t, 11>;

// Whether the own run through `i` and the centre (both own) is a five.
bool five_through(const Line& line, int i, bool exact) {
  int lo = i, hi = i;
  while (lo > 0 && line[static_cast<std::size_t>(lo - 1)] == kLineOwn) --lo;
  while (hi < 10 && line[static_cast<std::size_t>(hi + 1)] == kLineOwn) ++hi;
  if (lo > kCentre || hi < kCentre) return false;  // a five elsewhere is not the centre's
  const int n = hi - lo + 1;
  return exact ? n == 5 : n >= 5;
}

// Empty cells where one more own stone makes a five through the centre.
int five_points(Line& line, bool exact) {
  int n = 0;
  for (int i = 1; i <= 9; ++i) {
    if (line[static_cast<std::size_t>(i)] != kLineEmpty) continue;
    line[static_cast<std::size_t>(i)] = kLineOwn;
    if (five_through(line, i, exact)) ++n;
    line[static_cast<std::size_t>(i)] = kLineEmpty;
  }
  return n;
}

LineInfo classify(Line line, bool exact) {
  LineInfo info;
  line[kCentre] = kLineOwn;
  for (int start = kCentre - 4; start <= kCentre; ++start) {
    int own = 0;
    bool open = true;
    for (int k = start; k < start + 5; ++k) {
      if (line[static_cast<std::size_t>(k)] == kLineBlocked) open = false;
      if (line[static_cast<std::size_t>(k)] == kLineOwn) ++own;
    }
    if (open && own > info.room) info.room = static_cast<std::uint8_t>(own);
  }
  if (five_through(line, kCentre, exact)) {
    info.shape = LineShape::kFive;
    return info;
  }
  const int fives = five_points(line, exact);
  if (fives >= 2) {
    info.shape = LineShape::kOpenFour;
    return info;
  }
  if (fives == 1) {
    info.shape = LineShape::kFour;
    return info;
  }
  // Threes: a second stone on the line (within reach of a five through the
  // centre) that makes a four or an open four.
  for (int i = 1; i <= 9; ++i) {
    if (line[static_cast<std::size_t>(i)] != kLineEmpty) continue;
    line[static_cast<std::size_t>(i)] = kLineOwn;
    const bool makes_five = five_through(line, i, exact);
    const int next = makes_five ? 0 : five_points(line, exact);
    line[static_cast<std::size_t>(i)] = kLineEmpty;
    if (next >= 2) {
      info.shape = LineShape::kOpenThree;
      return info;
    }
    if (next == 1) info.shape = LineShape::kThree;
  }
  return info;
}

LineTable build(bool exact) {
  LineTable table{};
  for (int key = 0; key < kLineKeys; ++key) {
    Line line{};
    int rest = key;
    for (int digit = 0; digit < kLineNeighbours; ++digit) {
      const int index = digit < 5 ? digit : digit + 1;  // skip the centre
      line[static_cast<std::size_t>(index)] = static_cast<std::uint8_t>(rest % 3);
      rest /= 3;
    }
    table[static_cast<std::size_t>(key)] = classify(line, exact);
  }
  return table;
}

}  // namespace

const LineTable& line_table(bool exact_five) {
  // Apart, so that a process playing one rule builds only its table.
  if (exact_five) {
    static const LineTable exact = build(true);
    return exact;
  }
  static const LineTable freestyle = build(false);
  return freestyle;
}

}  // namespace arbor::gomoku
