#include "core/time_control.h"

#include <algorithm>

namespace arbor {

Clock start_clock(const TimeSettings& s) {
  Clock c;
  c.main_left = s.main_time;
  c.in_overtime = s.main_time <= 0 && s.overtime != Overtime::kNone;
  c.period_left = s.period_time;
  c.stones_left = s.period_stones;
  c.periods_left = s.periods;
  return c;
}

bool charge(const TimeSettings& s, Clock& c, double used) {
  if (s.unlimited) return true;
  if (!c.in_overtime) {
    if (used <= c.main_left) {
      c.main_left -= used;
      // Reaching zero exactly moves the clock into overtime (or loses).
      if (c.main_left > 0) return true;
      used = 0;
    } else {
      used -= c.main_left;
    }
    c.main_left = 0;
    if (s.overtime == Overtime::kNone) return false;
    c.in_overtime = true;
  }
  if (s.overtime == Overtime::kCanadian) {
    if (used > c.period_left) return false;
    c.period_left -= used;
    if (--c.stones_left <= 0) {
      c.period_left = s.period_time;
      c.stones_left = s.period_stones;
    }
    return true;
  }
  // Japanese: a period used up in full is lost; the next starts afresh.
  while (used > s.period_time) {
    used -= s.period_time;
    if (--c.periods_left <= 0) return false;
  }
  return true;
}

double move_budget(const TimeSettings& s, const Clock& c, int moves_played, int points,
                   const TimeManagerConfig& cfg) {
  if (s.unlimited) return 0.0;  // the caller's own limit applies
  double per_move_overtime = 0.0;
  double overtime_room = 0.0;  // most a move may take in overtime without losing
  if (s.overtime == Overtime::kCanadian) {
    const int stones = c.in_overtime ? std::max(1, c.stones_left) : std::max(1, s.period_stones);
    const double period = c.in_overtime ? c.period_left : s.period_time;
    per_move_overtime = cfg.overtime_use * period / stones;
    overtime_room = period / stones;
  } else if (s.overtime == Overtime::kJapanese) {
    per_move_overtime = cfg.overtime_use * s.period_time;
    overtime_room = s.period_time;
  }
  double budget;
  if (c.in_overtime) {
    budget = per_move_overtime - cfg.lag;
    budget = std::min(budget, overtime_room - cfg.lag);
  } else {
    // Spread main time over the moves still expected of us: about a third of
    // the board's points in all, never fewer than a tenth of it.
    const double expected = std::max({points / 3.0 - moves_played / 2.0, points / 10.0, 4.0});
    double usable = c.main_left;
    if (s.overtime == Overtime::kNone) {
      // No overtime to fall back on: keep the lag of every move the move cap
      // (3 x points plies) still allows, so the clock cannot run out.
      const double moves_left = std::max(1.0, (3.0 * points - moves_played + 1) / 2.0);
      usable = c.main_left - cfg.lag * moves_left;
    }
    budget = std::max(0.0, usable) / expected + per_move_overtime;
    // Main time plus a period's worth may be spent, never more.
    budget = std::min(budget, c.main_left + overtime_room - cfg.lag);
    if (s.overtime == Overtime::kNone) {
      budget = std::min(budget, std::max(0.0, usable));
      return budget;
    }
  }
  if (budget < cfg.min_budget) {
    // Short of time: whatever is safe, possibly nothing.
    const double safe =
        c.in_overtime ? overtime_room - cfg.lag : c.main_left + overtime_room - cfg.lag;
    budget = std::min(cfg.min_budget, std::max(0.0, safe));
  }
  return budget;
}

}  // namespace arbor
