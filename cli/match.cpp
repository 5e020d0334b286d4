// `arbor match`: two engines (any command lines) play N games, colours
// alternating: GTP engines (Arbor, GNU Go, ...) at Go, Gomocup brains
// (`arbor gomocup`, any pbrain-*) at gomoku. Arbor keeps the board and the
// rules: an engine that answers an illegal move, crashes or hangs past the
// move timeout loses that game, and the match goes on with fresh processes.
// Go games end by two passes (then dead stones are settled as below),
// resignation or the move cap, and are scored by area; gomoku games by five
// in a row or a full board.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "cli/command.h"
#include "cli/match_stats.h"
#include "cli/options.h"
#include "cli/sprt.h"
#include "cli/stratego_match.h"
#include "cli/zero_run.h"
#include "core/time_control.h"
#include "games/gomoku/openings.h"
#include "games/gomoku/state.h"
#include "gtp/gomocup_client.h"
#include "gtp/gtp_client.h"
#include "gtp/sgf.h"
#include "selfplay/sqlite.h"
#include "selfplay/store.h"

namespace arbor::cli {

namespace {

struct MatchConfig {
  std::string a;  // first engine: Black in game 1
  std::string b;
  std::string game = "go";
  std::string rule = "freestyle";  // gomoku
  int timeout_turn_ms = 1000;      // gomoku: INFO timeout_turn
  std::string openings = "none";   // gomoku: none | renju26 (games/gomoku/openings.h)
  int playouts = 2000;             // stratego: the bots' budget
  std::int64_t seed = 1;           // stratego: setups and bots
  std::string setups = "uniform";  // stratego: uniform or guarded
  std::string store;               // stratego, gomoku: the sample store the games are added to
  std::string worker = "match";    // the stored games' worker name
  int games = 10;
  int first_game = 1;  // number of the first game: a resumed series goes on with new seeds
  int size = 0;        // 0: 9 for Go, 15 for gomoku
  double komi = 7.0;
  double move_timeout = 60.0;
  // The clock, sent to both and kept by the match as a referee would:
  // main time, then Canadian byo-yomi (a period for so many stones) or with
  // byo_yomi_periods Japanese (so many periods of byo_yomi_time each, by
  // kgs-time_settings). 0 0 0: no clock.
  int main_time = 0;
  int byo_yomi_time = 0;
  int byo_yomi_stones = 0;
  int byo_yomi_periods = 0;
  std::string sgf_dir;
  std::string db;
  std::string sprt;    // "elo0,elo1": stop early once the test decides
  std::string scorer;  // Go: a GTP engine whose final_score decides counted games
};

struct GameResult {
  std::string result;  // SGF RE: B+3.5, W+R, B+F (forfeit), 0 (draw)
  int winner = -1;     // 0 a, 1 b, -1 draw
  std::string reason;
  int moves = 0;
  double seconds[2] = {0, 0};  // per engine a, b
  bool lost_on_time = false;
  std::string sgf;
  bool counted = false;           // scored on the board, not by resignation or forfeit
  bool scorer_disagreed = false;  // the scorer's winner is not Arbor's count's
  // Gomoku: every stone in order, the opening's first, and how many of them
  // the opening placed (the engines chose the rest).
  std::vector<int> stones;
  int opening_stones = 0;
  bool forfeited = false;  // a brain failed or played an illegal move
};

// Whether the match keeps a clock.
bool has_clock(const MatchConfig& cfg) { return cfg.main_time > 0 || cfg.byo_yomi_time > 0; }

// The match's clock as the time manager's settings.
TimeSettings time_settings_of(const MatchConfig& cfg) {
  TimeSettings t;
  t.unlimited = false;
  t.main_time = cfg.main_time;
  t.period_time = cfg.byo_yomi_time;
  if (cfg.byo_yomi_time == 0) {
    t.overtime = Overtime::kNone;
  } else if (cfg.byo_yomi_periods > 0) {
    t.overtime = Overtime::kJapanese;
    t.periods = cfg.byo_yomi_periods;
  } else {
    t.overtime = Overtime::kCanadian;
    t.period_stones = std::max(cfg.byo_yomi_stones, 1);
  }
  return t;
}

// The clock as GTP sends it (whole seconds, as the match's flags are).
std::string time_settings_command(const TimeSettings& t) {
  const auto whole = [](double seconds) { return std::to_string(static_cast<long>(seconds)); };
  const std::string main = whole(t.main_time), period = whole(t.period_time);
  if (t.overtime == Overtime::kJapanese)
    return "kgs-time_settings byoyomi " + main + " " + period + " " + std::to_string(t.periods);
  return "time_settings " + main + " " + period + " " + std::to_string(t.period_stones);
}

// GTP's time_left for the mover: the main time left and 0 stones, or in
// byo-yomi the period's time left and its stones (Japanese: the periods
// left). Whole seconds, rounded down, so that an engine never believes it
// has more than it has.
std::string time_left_command(const char* colour, const TimeSettings& t, const Clock& clock) {
  const auto whole = [](double seconds) { return std::to_string(static_cast<long>(seconds)); };
  if (!clock.in_overtime)
    return std::string("time_left ") + colour + " " + whole(clock.main_left) + " 0";
  const int stones = t.overtime == Overtime::kJapanese ? clock.periods_left : clock.stones_left;
  return std::string("time_left ") + colour + " " + whole(clock.period_left) + " " +
         std::to_string(stones);
}

// "{game}" in a command line becomes the game's number, so that
// deterministic engines can be given a different seed for every game.
std::string with_game(std::string command, int index) {
  for (std::size_t pos; (pos = command.find("{game}")) != std::string::npos;)
    command.replace(pos, 6, std::to_string(index + 1));
  return command;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

class Match {
 public:
  explicit Match(const MatchConfig& cfg) : cfg_(cfg) {}

  GameResult play_game(int index) {
    const bool a_black = index % 2 == 0;
    GameResult out;
    go::Rules rules = go::default_rules(cfg_.size);
    rules.komi = static_cast<float>(cfg_.komi);
    go::State state(cfg_.size, rules);
    std::unique_ptr<gtp::GtpClient> engines[2];  // by colour: 0 Black, 1 White
    std::string names[2];
    const int engine_of_colour[2] = {a_black ? 0 : 1, a_black ? 1 : 0};
    auto forfeit = [&](int colour, const std::string& why) {
      out.winner = 1 - engine_of_colour[colour];
      out.result = colour == 0 ? "W+F" : "B+F";
      out.reason = (colour == 0 ? "Black " : "White ") + why;
      out.forfeited = true;
    };
    const bool clocked = has_clock(cfg_);
    const TimeSettings time = time_settings_of(cfg_);
    Clock clocks[2] = {start_clock(time), start_clock(time)};
    // Set both engines up; a failure here forfeits the game too.
    for (int c = 0; c < 2; ++c) {
      try {
        engines[c] = std::make_unique<gtp::GtpClient>(
            with_game(engine_of_colour[c] == 0 ? cfg_.a : cfg_.b, index));
        const auto name = engines[c]->send("name", cfg_.move_timeout);
        names[c] = name.ok ? name.text : "?";
        for (const std::string& cmd :
             {"boardsize " + std::to_string(cfg_.size), std::string("clear_board"),
              "komi " + std::to_string(cfg_.komi)}) {
          if (!engines[c]->send(cmd, cfg_.move_timeout).ok)
            throw gtp::EngineFailure("refused '" + cmd + "'");
        }
        if (clocked) {
          const std::string cmd = time_settings_command(time);
          if (!engines[c]->send(cmd, cfg_.move_timeout).ok)
            throw gtp::EngineFailure("refused '" + cmd + "'");
        }
      } catch (const gtp::EngineFailure& e) {
        forfeit(c, std::string("failed to start: ") + e.what());
        return finish(state, names, out, a_black);
      }
    }
    bool cleanup = false;
    int cleanup_moves = 0;
    while (true) {
      if (state.passes() >= 2) {
        if (cleanup || !settle_needed(engines)) break;
        // Dead stones are in dispute: the game goes on (for the engines too,
        // which see the next genmove after their two passes) until two more.
        cleanup = true;
        state.resume();
      }
      if (state.ply() >= state.max_plies() ||
          (cleanup && ++cleanup_moves > 2 * cfg_.size * cfg_.size))
        break;
      const int c = state.color_to_move() == go::kBlack ? 0 : 1;
      const char* colour = c == 0 ? "b" : "w";
      gtp::GtpClient::Response r;
      try {
        if (clocked)
          engines[c]->send(time_left_command(colour, time, clocks[c]), cfg_.move_timeout);
      } catch (const gtp::EngineFailure& e) {
        forfeit(c, std::string("crashed or hung: ") + e.what());
        break;
      }
      const auto t0 = std::chrono::steady_clock::now();
      try {
        r = engines[c]->send(std::string(cleanup ? "kgs-genmove_cleanup " : "genmove ") + colour,
                             cfg_.move_timeout);
        if (!r.ok && cleanup)
          r = engines[c]->send(std::string("genmove ") + colour, cfg_.move_timeout);
      } catch (const gtp::EngineFailure& e) {
        forfeit(c, std::string("crashed or hung: ") + e.what());
        break;
      }
      const double used =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      out.seconds[engine_of_colour[c]] += used;
      if (!r.ok) {
        forfeit(c, "failed genmove: " + r.text);
        break;
      }
      if (clocked && !charge(time, clocks[c], used)) {
        out.winner = 1 - engine_of_colour[c];
        out.result = c == 0 ? "W+T" : "B+T";
        out.reason = std::string(c == 0 ? "Black" : "White") + " lost on time (" +
                     std::to_string(used) + " s on move " + std::to_string(state.ply() + 1) + ")";
        out.lost_on_time = true;
        break;
      }
      const std::string answer = lower(r.text);
      if (answer == "resign") {
        out.winner = 1 - engine_of_colour[c];
        out.result = c == 0 ? "W+R" : "B+R";
        out.reason = c == 0 ? "Black resigned" : "White resigned";
        break;
      }
      const auto action = state.parse_action(answer);
      const go::Point p = action ? state.point_of(*action) : go::kNoPoint;
      if (!action || !state.is_legal_move(state.color_to_move(), p)) {
        forfeit(c, "played an illegal move '" + r.text + "'");
        break;
      }
      state.play(state.color_to_move(), p);
      ++out.moves;
      try {
        if (!engines[1 - c]
                 ->send(std::string("play ") + colour + " " + answer, cfg_.move_timeout)
                 .ok) {
          forfeit(1 - c, "rejected the legal move " + r.text);
          break;
        }
      } catch (const gtp::EngineFailure& e) {
        forfeit(1 - c, std::string("crashed or hung: ") + e.what());
        break;
      }
    }
    return finish(state, names, out, a_black);
  }

 private:
  // After two passes: do both engines see no dead stones? Then the board
  // is scored as it stands; otherwise the game goes on with cleanup moves
  // until two more passes, and that board is scored.
  bool settle_needed(std::unique_ptr<gtp::GtpClient> (&engines)[2]) {
    for (auto& e : engines) {
      try {
        const auto r = e->send("final_status_list dead", cfg_.move_timeout);
        if (r.ok && !r.text.empty()) return true;
      } catch (const gtp::EngineFailure&) {
        return false;  // scored as it stands; the engine's crash shows later if it matters
      }
    }
    return false;
  }

  static std::string score_text(float score) {
    if (score == 0) return "0";
    std::ostringstream os;
    os << (score > 0 ? "B+" : "W+") << std::abs(score);
    return os.str();
  }

  // The scorer's final_score of the game's moves, as Black's margin; empty
  // when it failed or answered something that is not a score.
  std::optional<float> independent_score(const go::State& state) const {
    try {
      gtp::GtpClient scorer(cfg_.scorer);
      for (const std::string& cmd :
           {"boardsize " + std::to_string(cfg_.size), std::string("clear_board"),
            "komi " + std::to_string(cfg_.komi)})
        if (!scorer.send(cmd, cfg_.move_timeout).ok) return std::nullopt;
      for (const go::Move& m : state.moves()) {
        const std::string vertex = lower(state.action_to_string(state.action_of(m.point)));
        if (!scorer
                 .send(std::string("play ") + (m.color == go::kBlack ? "b " : "w ") + vertex,
                       cfg_.move_timeout)
                 .ok)
          return std::nullopt;
      }
      const auto r = scorer.send("final_score", cfg_.move_timeout);
      if (!r.ok) return std::nullopt;
      const std::string t = lower(r.text);
      if (t == "0") return 0.0f;
      if (t.size() < 3 || (t[0] != 'b' && t[0] != 'w') || t[1] != '+') return std::nullopt;
      const float margin = std::stof(t.substr(2));
      return t[0] == 'b' ? margin : -margin;
    } catch (const std::exception&) {  // EngineFailure, or a margin that is not a number
      return std::nullopt;
    }
  }

  GameResult finish(const go::State& state, const std::string (&names)[2], GameResult out,
                    bool a_black) const {
    if (out.result.empty()) {
      float score = state.score();
      out.counted = true;
      out.reason = state.passes() >= 2 ? "two passes, scored by area" : "move cap, scored by area";
      if (!cfg_.scorer.empty()) {
        // The scorer decides; Arbor's own count is the cross-check.
        if (const auto independent = independent_score(state)) {
          out.scorer_disagreed =
              (*independent > 0) != (score > 0) || (*independent == 0) != (score == 0);
          out.reason += out.scorer_disagreed
                            ? "; the scorer's count, against Arbor's " + score_text(score)
                            : "; the scorer agrees with Arbor's count";
          score = *independent;
        } else {
          out.reason += "; the scorer failed, Arbor's count";
        }
      }
      out.result = score_text(score);
      const bool black_won = score > 0;
      out.winner = score == 0 ? -1 : (black_won == a_black ? 0 : 1);
    }
    out.sgf = sgf::write_go(sgf::record_of(state, names[0], names[1], out.result));
    return out;
  }

  MatchConfig cfg_;
};

// Gomoku between two Gomocup brains: START, the limits by INFO, BEGIN to
// Black, then each move passed on by TURN.
class GomokuMatch {
 public:
  explicit GomokuMatch(const MatchConfig& cfg) : cfg_(cfg) {}

  GameResult play_game(int index) {
    const bool a_black = index % 2 == 0;
    GameResult out;
    gomoku::Rules rules;
    rules.width = rules.height = cfg_.size;
    rules.exact_five = cfg_.rule == "exact";
    gomoku::State state(rules);
    std::string opening_label;
    if (cfg_.openings == "renju26") {
      const gomoku::Opening opening = gomoku::opening_of_game(rules, index);
      state = gomoku::state_after(rules, opening);
      opening_label = gomoku::opening_text(rules, opening);
      out.opening_stones = static_cast<int>(opening.size());
    }
    std::unique_ptr<gtp::GomocupClient> brains[2];  // by colour
    const int engine_of_colour[2] = {a_black ? 0 : 1, a_black ? 1 : 0};
    auto forfeit = [&](int colour, const std::string& why) {
      out.winner = 1 - engine_of_colour[colour];
      out.result = colour == 0 ? "W+F" : "B+F";
      out.reason = (colour == 0 ? "Black " : "White ") + why;
      out.forfeited = true;
    };
    const double timeout = std::max(cfg_.move_timeout, cfg_.timeout_turn_ms / 1000.0 + 1.0);
    for (int c = 0; c < 2 && out.result.empty(); ++c) {
      try {
        brains[c] = std::make_unique<gtp::GomocupClient>(
            with_game(engine_of_colour[c] == 0 ? cfg_.a : cfg_.b, index));
        const std::string ok = brains[c]->request("START " + std::to_string(cfg_.size), timeout);
        if (ok != "OK") throw gtp::EngineFailure("START answered '" + ok + "'");
        brains[c]->send("INFO timeout_turn " + std::to_string(cfg_.timeout_turn_ms));
        brains[c]->send("INFO timeout_match 0");
        brains[c]->send("INFO game_type 1");
        brains[c]->send(std::string("INFO rule ") + (rules.exact_five ? "1" : "0"));
      } catch (const gtp::EngineFailure& e) {
        forfeit(c, std::string("failed to start: ") + e.what());
      }
    }
    // Each brain is told the stones it has not seen: after START, BEGIN on
    // an empty board, else TURN with the last stone when it saw all before
    // it, else the whole position by BOARD (the opening, or White's first
    // move on it).
    int known[2] = {0, 0};
    std::chrono::steady_clock::time_point answered[2];
    while (out.result.empty() && !state.is_terminal()) {
      const int c = state.to_move();
      const auto& history = state.history();
      const int stones = static_cast<int>(history.size());
      // Some brains drop a command that comes within milliseconds of their
      // last answer; a short pause costs nothing at a turn's timescale.
      std::this_thread::sleep_until(answered[c] + std::chrono::milliseconds(30));
      std::string answer;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        if (stones == 0) {
          answer = brains[c]->request("BEGIN", timeout);
        } else if (known[c] == stones - 1) {
          const int last = history[static_cast<std::size_t>(stones - 1)];
          answer = brains[c]->request(
              "TURN " + std::to_string(last % cfg_.size) + "," + std::to_string(last / cfg_.size),
              timeout);
        } else {
          brains[c]->send("BOARD");
          for (int i = 0; i < stones; ++i) {
            const int a = history[static_cast<std::size_t>(i)];
            brains[c]->send(std::to_string(a % cfg_.size) + "," + std::to_string(a / cfg_.size) +
                            "," + (i % 2 == c ? "1" : "2"));
          }
          answer = brains[c]->request("DONE", timeout);
        }
      } catch (const gtp::EngineFailure& e) {
        forfeit(c, std::string("crashed or hung: ") + e.what());
        break;
      }
      answered[c] = std::chrono::steady_clock::now();
      out.seconds[engine_of_colour[c]] += std::chrono::duration<double>(answered[c] - t0).count();
      int x = -1, y = -1;
      char tail = 0;
      if (std::sscanf(answer.c_str(), " %d , %d %c", &x, &y, &tail) != 2 || x < 0 || y < 0 ||
          x >= cfg_.size || y >= cfg_.size || !state.is_legal(y * cfg_.size + x)) {
        forfeit(c, "played an illegal move '" + answer + "'");
        break;
      }
      state.apply(y * cfg_.size + x);
      known[c] = stones + 1;
      ++out.moves;
    }
    if (out.result.empty()) {
      const int w = state.winner();
      out.result = w < 0 ? "0" : w == 0 ? "B+" : "W+";
      out.reason = w < 0 ? "a full board" : "five in a row";
      out.winner = w < 0 ? -1 : engine_of_colour[w];
    }
    if (!opening_label.empty()) out.reason += "; opening " + opening_label;
    out.stones.assign(state.history().begin(), state.history().end());
    std::string sgf_moves;
    for (std::size_t i = 0; i < state.history().size(); ++i) {
      const int a = state.history()[i];
      sgf_moves += std::string(";") + (i % 2 == 0 ? "B" : "W") + "[" +
                   static_cast<char>('a' + a % cfg_.size) + static_cast<char>('a' + a / cfg_.size) +
                   "]";
    }
    out.sgf = "(;GM[4]FF[4]SZ[" + std::to_string(cfg_.size) + "]RE[" + out.result + "]" +
              sgf_moves + ")\n";
    return out;
  }

 private:
  MatchConfig cfg_;
};

// The results table in SQLite; one transaction per game. Store errors are
// reported as "db: ..." configuration errors, as a bad --db path is.
class ResultStore {
 public:
  explicit ResultStore(const std::string& path) : db_(open(path)) {
    guarded([&] {
      db_->write([&] {
        db_->exec(
            "CREATE TABLE IF NOT EXISTS match_games (id INTEGER PRIMARY KEY, created TEXT DEFAULT "
            "CURRENT_TIMESTAMP, black TEXT, white TEXT, size INTEGER, komi REAL, result TEXT, "
            "winner TEXT, reason TEXT, moves INTEGER, black_seconds REAL, white_seconds REAL, "
            "sgf TEXT)");
      });
    });
  }
  void add(const std::string& black, const std::string& white, const MatchConfig& cfg,
           const GameResult& g, const std::string& winner, double black_s, double white_s) {
    guarded([&] {
      db_->write([&] {
        selfplay::Statement st(db_->handle(),
                               "INSERT INTO match_games (black, white, size, komi, result, winner, "
                               "reason, moves, black_seconds, white_seconds, sgf) "
                               "VALUES (?,?,?,?,?,?,?,?,?,?,?)");
        st.bind(1, black)
            .bind(2, white)
            .bind(3, std::int64_t{cfg.size})
            .bind(4, double{cfg.komi})
            .bind(5, g.result)
            .bind(6, winner)
            .bind(7, g.reason)
            .bind(8, std::int64_t{g.moves})
            .bind(9, black_s)
            .bind(10, white_s)
            .bind(11, g.sgf)
            .step();
      });
    });
  }

 private:
  template <class F>
  static void guarded(F&& f) {
    try {
      f();
    } catch (const selfplay::StoreError& e) {
      throw ConfigError(std::string("db: ") + e.what());
    }
  }
  static std::unique_ptr<selfplay::Database> open(const std::string& path) {
    std::unique_ptr<selfplay::Database> db;
    guarded([&] { db = std::make_unique<selfplay::Database>(path, true); });
    return db;
  }
  std::unique_ptr<selfplay::Database> db_;
};

// A gomoku game as supervised data: a sample for each stone an engine
// chose, its policy that move alone and its value target the outcome for
// the mover (the engines' own evaluations are not known to the match).
selfplay::GameRecord gomoku_record(const GameResult& r, int index, const std::string& worker) {
  selfplay::GameRecord record;
  const int winner_colour = r.result.starts_with("B") ? 0 : r.result.starts_with("W") ? 1 : -1;
  record.moves = r.stones;
  for (int ply = r.opening_stones; ply < static_cast<int>(r.stones.size()); ++ply) {
    const int mover = ply % 2;
    const float z = winner_colour < 0 ? 0.0f : winner_colour == mover ? 1.0f : -1.0f;
    record.samples.push_back(
        {ply, {{r.stones[static_cast<std::size_t>(ply)], 1.0f}}, z, mover, 0.0f});
  }
  record.seed = static_cast<std::uint64_t>(index);
  record.worker = worker;
  record.result = winner_colour < 0 ? 0.0f : winner_colour == 0 ? 1.0f : -1.0f;
  record.seconds = r.seconds[0] + r.seconds[1];
  record.source = selfplay::kExpertSource;
  return record;
}

int run_match(MatchConfig cfg) {
  if (cfg.game == "stratego") {
    if (cfg.first_game != 1) throw ConfigError("first-game: Stratego series always start at 1");
    if (cfg.a.empty() || cfg.b.empty())
      throw ConfigError("both --black and --white bots are needed (random, greedy, pimc, ismcts)");
    run_stratego_match({cfg.a, cfg.b, cfg.games, cfg.playouts, static_cast<std::uint64_t>(cfg.seed),
                        cfg.setups == "guarded", cfg.store, cfg.worker});
    return 0;
  }
  if (!cfg.store.empty() && cfg.game != "gomoku")
    throw ConfigError(
        "store: only Stratego's and gomoku's matches add their games to a sample store");
  if (cfg.size == 0) cfg.size = cfg.game == "gomoku" ? 15 : 9;
  if (cfg.game == "go" && cfg.size > go::kMaxSize)
    throw ConfigError("size: Go boards are at most " + std::to_string(go::kMaxSize));
  if (cfg.size < 5) throw ConfigError("size: boards start at 5x5");
  if (cfg.game == "gomoku") cfg.komi = 0;
  if (cfg.game != "gomoku" && cfg.openings != "none")
    throw ConfigError("openings: the opening sets are gomoku's");
  if (cfg.game != "go" && !cfg.scorer.empty())
    throw ConfigError("scorer: only Go games are counted by a scorer");
  if (cfg.a.empty() || cfg.b.empty())
    throw ConfigError("both --black and --white engine command lines are needed");
  if (cfg.game != "go" && has_clock(cfg))
    throw ConfigError("main-time: the clock is kept for Go (GTP) only; gomoku's is --timeout-turn");
  std::unique_ptr<ResultStore> store;
  if (!cfg.db.empty()) store = std::make_unique<ResultStore>(cfg.db);
  std::unique_ptr<selfplay::Store> samples;
  if (!cfg.store.empty()) samples = open_run(cfg.store, GameChoice{"gomoku", cfg.size, cfg.rule});
  int stored = 0;
  if (!cfg.sgf_dir.empty()) std::filesystem::create_directories(cfg.sgf_dir);
  double elo0 = 0, elo1 = 0;
  const bool sprt = !cfg.sprt.empty();
  if (sprt && std::sscanf(cfg.sprt.c_str(), "%lf,%lf", &elo0, &elo1) != 2)
    throw ConfigError("sprt: '" + cfg.sprt + "' is not ELO0,ELO1");
  if (sprt && !(elo1 > elo0)) throw ConfigError("sprt: elo1 must be greater than elo0");
  const SprtBounds bounds = sprt_bounds();
  Match go_match(cfg);
  GomokuMatch gomoku_match(cfg);
  double a_points = 0;
  int played = 0;
  int a_wins[2] = {0, 0}, b_wins[2] = {0, 0}, draws = 0;  // [as black, as white]
  int counted = 0, disagreed = 0;                         // games scored on the board
  int flag_falls[2] = {0, 0};                             // games lost on time by a, b
  const int first = cfg.first_game - 1;
  for (int g = first; g < first + cfg.games; ++g) {
    const bool a_black = g % 2 == 0;
    const GameResult r = cfg.game == "gomoku" ? gomoku_match.play_game(g) : go_match.play_game(g);
    const char* who = r.winner == 0 ? "a" : r.winner == 1 ? "b" : "nobody";
    if (r.winner == 0) a_points += 1, ++a_wins[a_black ? 0 : 1];
    if (r.winner == 1) ++b_wins[a_black ? 1 : 0];
    if (r.winner < 0) a_points += 0.5, ++draws;
    counted += r.counted;
    disagreed += r.scorer_disagreed;
    if (r.lost_on_time) ++flag_falls[1 - r.winner];
    std::printf("game %d/%d: a is %s; %s in %d moves (%s), %s wins; a %.1f of %d\n", g + 1,
                first + cfg.games, a_black ? "Black" : "White", r.result.c_str(), r.moves,
                r.reason.c_str(), who, a_points, g + 1 - first);
    std::fflush(stdout);
    if (!cfg.sgf_dir.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "game-%04d.sgf", g + 1);
      std::ofstream(std::filesystem::path(cfg.sgf_dir) / name) << r.sgf;
    }
    if (store)
      store->add(a_black ? cfg.a : cfg.b, a_black ? cfg.b : cfg.a, cfg, r, who,
                 r.seconds[a_black ? 0 : 1], r.seconds[a_black ? 1 : 0]);
    // A forfeit's result is not the board's: such a game teaches nothing.
    if (samples && !r.forfeited) {
      samples->add_game(gomoku_record(r, g, cfg.worker));
      ++stored;
    }
    played = g + 1 - first;
    if (sprt) {
      const int wins = a_wins[0] + a_wins[1], losses = b_wins[0] + b_wins[1];
      const double llr = sprt_llr(wins, draws, losses, elo0, elo1);
      std::printf("SPRT [%g, %g]: LLR %.3f (bounds %.3f, %.3f)\n", elo0, elo1, llr, bounds.lower,
                  bounds.upper);
      if (llr >= bounds.upper || llr <= bounds.lower) {
        std::printf("SPRT: %s accepted after %d games\n",
                    llr >= bounds.upper ? "H1 (a is at least elo1 better)"
                                        : "H0 (a is at most elo0 better)",
                    played);
        break;
      }
    }
  }
  const auto [lo, hi] = wilson(a_points, played);
  const double p = a_points / played;
  std::printf("\n%-8s %8s %10s %10s\n", "engine", "wins", "as Black", "as White");
  std::printf("%-8s %8d %10d %10d   %s\n", "a", a_wins[0] + a_wins[1], a_wins[0], a_wins[1],
              cfg.a.c_str());
  std::printf("%-8s %8d %10d %10d   %s\n", "b", b_wins[0] + b_wins[1], b_wins[0], b_wins[1],
              cfg.b.c_str());
  std::printf("draws %d\n", draws);
  if (samples) std::printf("stored %d games in %s\n", stored, cfg.store.c_str());
  if (has_clock(cfg)) std::printf("lost on time: a %d, b %d\n", flag_falls[0], flag_falls[1]);
  if (!cfg.scorer.empty())
    std::printf("scorer: %d of %d counted games scored against Arbor's own count\n", disagreed,
                counted);
  std::printf(
      "a's score %.1f of %d: win rate %.1f%% [%.1f%%, %.1f%%], Elo difference %s [%s, %s] (95%%)\n",
      a_points, played, 100 * p, 100 * lo, 100 * hi, elo_text(p).c_str(), elo_text(lo).c_str(),
      elo_text(hi).c_str());
  return 0;
}

}  // namespace

Command add_match_command(CLI::App& parent) {
  CLI::App* app = add_subcommand(
      parent, "match", "Two engines play a series of games (Go over GTP, gomoku over Gomocup)");
  auto cfg = std::make_shared<MatchConfig>();
  auto options = std::make_shared<Options>(*app);
  options->add(
      "black", &cfg->a,
      "Command line of engine a (Black in the first game); {game} becomes the game number");
  options->add("white", &cfg->b, "Command line of engine b (White in the first game)");
  options->add("games", &cfg->games, "Games to play", 1, 1'000'000);
  options->add("first-game", &cfg->first_game,
               "Number of the first game, for {game} and the colours (odd: a is Black); a series "
               "resumed after N games starts at N + 1",
               1, 1'000'000);
  options->add("game", &cfg->game,
               "Game: GTP engines play Go, Gomocup brains gomoku, built-in bots Stratego-lite",
               {"go", "gomoku", "stratego"});
  options->add("playouts", &cfg->playouts, "Stratego: playouts a move for pimc and ismcts", 1,
               100'000'000);
  options->add("seed", &cfg->seed, "Stratego: seed of the setups and the bots", 0,
               std::numeric_limits<std::int64_t>::max());
  options->add("setups", &cfg->setups,
               "Stratego: setups dealt uniformly, or guarded (the Flag on the back row behind a "
               "piece)",
               {"uniform", "guarded"});
  options->add("store", &cfg->store,
               "Add every game to this sample store (a SQLite file or postgresql:// URI) for "
               "`arbor train`. Stratego: source stratego, a sample a searching bot's move, "
               "guarded setups only. Gomoku: source expert, a sample each stone an engine chose "
               "(the played move and the outcome; forfeits are not stored)");
  options->add("worker", &cfg->worker,
               "The worker name the stored games carry (a loop tells its generations apart by "
               "it)");
  options->add("size", &cfg->size, "Board size (0: 9 for Go, 15 for gomoku)", 0, gomoku::kMaxSize);
  options->add("rule", &cfg->rule, "Gomoku: five or more wins, or exactly five",
               {"freestyle", "exact"});
  options->add("openings", &cfg->openings,
               "Gomoku: each game from the empty board, or from one of the 26 three-stone "
               "openings of renju practice, each played from both sides (games 2k and 2k+1)",
               {"none", "renju26"});
  options->add("timeout-turn", &cfg->timeout_turn_ms,
               "Gomoku: milliseconds a move (INFO timeout_turn)", 1, 86'400'000);
  options->add("komi", &cfg->komi, "Komi", -1000.0, 1000.0);
  options->add("move-timeout", &cfg->move_timeout, "Seconds an engine may take for one answer", 0.1,
               86400.0);
  options->add("main-time", &cfg->main_time, "Main time, seconds, on both clocks (0: none)", 0,
               1'000'000);
  options->add("byo-yomi-time", &cfg->byo_yomi_time,
               "Byo-yomi: seconds a period after the main time (0: none)", 0, 1'000'000);
  options->add("byo-yomi-stones", &cfg->byo_yomi_stones,
               "Canadian byo-yomi: stones a period (time_settings)", 0, 1'000'000);
  options->add("byo-yomi-periods", &cfg->byo_yomi_periods,
               "Japanese byo-yomi: periods of --byo-yomi-time each (kgs-time_settings byoyomi; "
               "0: Canadian). The match keeps both clocks, sends time_left before every genmove "
               "and scores a flag fall as a loss on time",
               0, 1'000'000);
  options->add("sgf-dir", &cfg->sgf_dir, "Folder for one SGF per game");
  options->add("db", &cfg->db, "SQLite file for the results");
  options->add("scorer", &cfg->scorer,
               "Go: a GTP engine whose final_score decides each game that ends on the board "
               "(e.g. \"gnugo --mode gtp --chinese-rules\"); Arbor's own count is the cross-check");
  options->add("sprt", &cfg->sprt, "ELO0,ELO1: stop when an SPRT (alpha = beta = 0.05) decides");
  return {app, [cfg, options] {
            options->resolve();
            if (options->print_config_if_requested()) return 0;
            return run_match(*cfg);
          }};
}

}  // namespace arbor::cli
