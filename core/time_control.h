// How long to think about one move, from the clock as GTP describes it
// (time_settings / kgs-time_settings / time_left): main time, then either
// Canadian byo-yomi (a period of T seconds for S stones) or Japanese
// byo-yomi (P periods of T seconds each), or nothing (absolute time).
#pragma once

namespace arbor {

enum class Overtime { kNone, kCanadian, kJapanese };

struct TimeSettings {
  double main_time = 0.0;  // seconds
  Overtime overtime = Overtime::kNone;
  double period_time = 0.0;  // seconds per period
  int period_stones = 0;     // Canadian: stones per period
  int periods = 0;           // Japanese: number of periods
  bool unlimited = true;     // no clock at all (GTP's default)
};

// What is left on one player's clock.
struct Clock {
  double main_left = 0.0;
  bool in_overtime = false;
  double period_left = 0.0;  // Canadian: time left in the current period
  int stones_left = 0;       // Canadian: stones still to play in it
  int periods_left = 0;      // Japanese
};

Clock start_clock(const TimeSettings& settings);

// Charges `used` seconds for one move to the clock, as a referee would.
// Returns false when the player lost on time.
bool charge(const TimeSettings& settings, Clock& clock, double used);

struct TimeManagerConfig {
  double lag = 0.05;          // kept back per move for the GUI, the pipe and the OS
  double min_budget = 0.01;   // never think less than this, unless the clock says so
  double overtime_use = 0.9;  // share of a byo-yomi period (per stone) spent on a move
};

// The thinking time for the next move; <= 0 only when no time is left.
// `moves_played` counts both sides; `points` is the board area.
double move_budget(const TimeSettings& settings, const Clock& clock, int moves_played, int points,
                   const TimeManagerConfig& config = {});

// A search's time limit for a budget of move_budget's: a millisecond when
// no time is left, since a limit of 0 seconds means no time limit at all
// (an engine with less than a second of its period left then searched
// until its playout cap, and lost on time).
inline double search_seconds_for(double budget) { return budget > 0.001 ? budget : 0.001; }

}  // namespace arbor
