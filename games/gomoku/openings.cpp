#include "games/gomoku/openings.h"

#include <stdexcept>

namespace arbor::gomoku {

std::vector<Opening> canonical_openings(const Rules& rules) {
  if (!rules.validate().empty()) throw std::invalid_argument(rules.validate());
  const int cx = rules.width / 2, cy = rules.height / 2;
  const auto cell = [&](int dx, int dy) {
    return static_cast<Action>((cy + dy) * rules.width + cx + dx);
  };
  std::vector<Opening> out;
  // Offsets with y growing downwards (Gomocup rows). Direct: White at
  // (0, -1); the mirror x -> -x keeps both stones, so Black's second stone
  // takes x >= 0. Indirect: White at (1, -1); the mirror (x, y) -> (-y, -x)
  // keeps both, so it takes x + y <= 0.
  for (const bool direct : {true, false}) {
    const int wx = direct ? 0 : 1, wy = -1;
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) {
        if ((dx == 0 && dy == 0) || (dx == wx && dy == wy)) continue;
        if (direct ? dx < 0 : dx + dy > 0) continue;
        out.push_back({cell(0, 0), cell(wx, wy), cell(dx, dy)});
      }
  }
  return out;
}

Opening opening_of_game(const Rules& rules, int index) {
  const std::vector<Opening> all = canonical_openings(rules);
  const int pair = index / 2;
  const int count = static_cast<int>(all.size());
  Opening o = all[static_cast<std::size_t>(pair % count)];
  const State empty(rules);
  const int sym = (pair / count) % empty.num_symmetries();
  for (Action& a : o) a = empty.symmetry_action(sym, a);
  return o;
}

State state_after(const Rules& rules, const Opening& opening) {
  State s(rules);
  for (const Action a : opening) s.apply(a);
  return s;
}

std::string opening_text(const Rules& rules, const Opening& opening) {
  const State empty(rules);
  std::string out;
  for (const Action a : opening) out += (out.empty() ? "" : " ") + empty.action_to_string(a);
  return out;
}

}  // namespace arbor::gomoku
