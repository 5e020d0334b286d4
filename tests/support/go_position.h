// Go positions written as ASCII boards in tests: rows from the top, 'X'
// black, 'O' white, '.' empty; spaces are ignored.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "games/go/state.h"

namespace arbor::testing {

inline go::State go_position(const std::vector<std::string>& rows, go::Color to_move = go::kBlack,
                             go::Rules rules = {}) {
  const int n = static_cast<int>(rows.size());
  go::State s(n, rules);
  for (int r = 0; r < n; ++r) {
    int c = 0;
    for (char ch : rows[static_cast<std::size_t>(r)]) {
      if (ch == ' ') continue;
      if (ch == 'X' || ch == 'O') {
        EXPECT_TRUE(s.set_setup_stone(s.board().point(r, c), ch == 'X' ? go::kBlack : go::kWhite));
      }
      ++c;
    }
    EXPECT_EQ(c, n) << "row " << r << " has the wrong length";
  }
  s.set_to_move(to_move);
  return s;
}

inline go::Point vertex(const go::State& s, const std::string& name) {
  const auto a = s.parse_action(name);
  EXPECT_TRUE(a.has_value()) << name;
  return s.point_of(*a);
}

inline go::Color stone_at(const go::State& s, const std::string& name) {
  return s.board().at(vertex(s, name));
}

}  // namespace arbor::testing
