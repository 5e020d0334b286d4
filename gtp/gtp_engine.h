// GTP v2 (draft 2) for Go: the protocol and the game it keeps, independent
// of how moves are chosen. The move choice comes from a GoPlayer, which
// cli/ builds from the search; tests use scripted players.
//
// Every input line gets exactly one well-formed reply ("=id ..." or
// "?id ...", ending with a blank line) and leaves the game consistent; only
// `quit` and end of input stop the loop.
#pragma once

#include <functional>
#include <istream>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "core/time_control.h"
#include "games/go/ownership.h"
#include "games/go/state.h"

namespace arbor::gtp {

// One line of analysis for a front end (lz-analyze's "info move ..." shape).
struct MoveInfo {
  go::Point point = go::kNoPoint;
  int visits = 0;
  float winrate = 0.5f;  // for the player to move, in [0, 1]
  float prior = 0.0f;
  float lcb = 0.0f;
  std::vector<go::Point> pv;
};

struct ThinkLimits {
  // The mover's clock, as time_settings / time_left describe it.
  TimeSettings time;
  Clock clock;
  // Analysis: think until the callback says stop, ignoring the clock.
  bool until_stopped = false;
};

class GoPlayer {
 public:
  virtual ~GoPlayer() = default;
  // The move for `color` in `state` (kNoPoint to pass). `resign` is set
  // when the player would rather resign. `analysis`, if given, is called
  // now and then with the current candidates; it returns false to stop.
  virtual go::Point genmove(const go::State& state, go::Color color, const ThinkLimits& limits,
                            bool* resign,
                            const std::function<bool(const std::vector<MoveInfo>&)>* analysis) = 0;
  // A new position (clear_board, boardsize, undo, loadsgf...).
  virtual void reset() {}
  // Whether it can play on this board size (a net is for one size); other
  // sizes are "unacceptable size" to boardsize and loadsgf.
  virtual bool plays_size(int /*size*/) const { return true; }
};

struct GtpConfig {
  std::string name = "Arbor";
  std::string version;
  int ownership_playouts = 400;
  std::uint64_t seed = 1;
};

class GtpEngine {
 public:
  GtpEngine(std::unique_ptr<GoPlayer> player, GtpConfig config);

  // Runs until quit or end of input. Input is read on a second thread, so
  // that a new line can stop a running analysis.
  void run(std::istream& in, std::ostream& out);
  // One raw input line; returns the full reply (empty for lines that are
  // only whitespace or comments). Sets *quit on `quit`.
  std::string handle_line(const std::string& line, bool* quit = nullptr);

  const go::State& state() const { return state_; }

 private:
  struct Reply {
    bool ok = true;
    std::string text;
    bool streamed = false;  // already written to the output (analysis)
  };
  Reply dispatch(const std::string& command, const std::vector<std::string>& args, bool* quit);
  Reply play(const std::vector<std::string>& args);
  Reply genmove(const std::vector<std::string>& args, bool cleanup);
  Reply final_score();
  Reply final_status_list(const std::vector<std::string>& args);
  Reply set_board_size(int size);
  Reply fixed_handicap(const std::vector<std::string>& args, bool free_placement);
  Reply set_free_handicap(const std::vector<std::string>& args);
  Reply loadsgf(const std::vector<std::string>& args);
  Reply showboard() const;
  Reply time_settings(const std::vector<std::string>& args, bool kgs);
  Reply time_left(const std::vector<std::string>& args);
  Reply analyze(const std::vector<std::string>& args, bool kata, bool then_play);
  std::string info_line(const std::vector<MoveInfo>& infos, bool kata) const;
  bool parse_color(const std::string& s, go::Color* c) const;
  bool parse_vertex(const std::string& s, go::Point* p) const;
  std::string vertex(go::Point p) const;
  void new_position(const go::State& s);

  std::unique_ptr<GoPlayer> player_;
  GtpConfig config_;
  go::State state_;
  std::vector<go::State> history_;  // for undo
  float komi_ = 7.0f;
  TimeSettings time_;
  Clock clocks_[2];
  Rng rng_;
  // While run() is active: tells an analysis whether input is waiting, and
  // writes analysis lines as they come.
  std::function<bool()> input_waiting_;
  std::ostream* out_ = nullptr;
  std::string id_;  // of the command being answered
};

std::vector<std::string> known_commands();

}  // namespace arbor::gtp
