#include "gtp/gtp_engine.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <deque>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "gtp/sgf.h"

namespace arbor::gtp {

namespace {

constexpr std::size_t kMaxLine = 1 << 20;  // longer input lines are cut here

const std::vector<std::string>& command_list() {
  static const std::vector<std::string> commands = {"protocol_version",
                                                    "name",
                                                    "version",
                                                    "known_command",
                                                    "list_commands",
                                                    "quit",
                                                    "boardsize",
                                                    "clear_board",
                                                    "komi",
                                                    "play",
                                                    "genmove",
                                                    "reg_genmove",
                                                    "kgs-genmove_cleanup",
                                                    "undo",
                                                    "showboard",
                                                    "final_score",
                                                    "final_status_list",
                                                    "time_settings",
                                                    "kgs-time_settings",
                                                    "time_left",
                                                    "fixed_handicap",
                                                    "place_free_handicap",
                                                    "set_free_handicap",
                                                    "loadsgf",
                                                    "printsgf",
                                                    "cputime",
                                                    "gogui-analyze_commands",
                                                    "arbor-ownership",
                                                    "arbor-visits",
                                                    "lz-analyze",
                                                    "lz-genmove_analyze",
                                                    "kata-analyze",
                                                    "kata-genmove_analyze"};
  return commands;
}

// GTP 2.2-2.4: control characters other than HT and LF are dropped, HT
// becomes a space, and a '#' starts a comment.
std::string preprocess(const std::string& line) {
  std::string out;
  out.reserve(std::min(line.size(), kMaxLine));
  for (char ch : line) {
    if (out.size() >= kMaxLine) break;
    const auto c = static_cast<unsigned char>(ch);
    if (c == '#') break;
    if (c == '\t') {
      out += ' ';
    } else if (c >= 32 && c != 127) {
      out += ch;
    }
  }
  return out;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool parse_int(const std::string& s, int* out) {
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, *out);
  return ec == std::errc{} && ptr == end;
}

bool parse_float(const std::string& s, float* out) {
  const char* b = s.data();
  const char* end = s.data() + s.size();
  if (b < end && *b == '+') ++b;
  double v = 0;
  auto [ptr, ec] = std::from_chars(b, end, v);
  if (ec != std::errc{} || ptr != end || !(v > -1e4 && v < 1e4)) return false;
  *out = static_cast<float>(v);
  return true;
}

std::string score_text(float score) {
  if (score == 0) return "0";
  std::ostringstream os;
  os << (score > 0 ? "B+" : "W+") << std::abs(score);
  return os.str();
}

}  // namespace

std::vector<std::string> known_commands() { return command_list(); }

GtpEngine::GtpEngine(std::unique_ptr<GoPlayer> player, GtpConfig config)
    : player_(std::move(player)), config_(std::move(config)), state_(9), rng_(config_.seed) {
  // Start on a size the player knows (9x9 unless it plays another only).
  for (int n = 5; !player_->plays_size(state_.size()) && n <= go::kMaxSize; ++n)
    if (player_->plays_size(n)) state_ = go::State(n);
  komi_ = state_.rules().komi;
  clocks_[0] = clocks_[1] = start_clock(time_);
}

void GtpEngine::new_position(const go::State& s) {
  state_ = s;
  history_.clear();
  clocks_[0] = clocks_[1] = start_clock(time_);
  player_->reset();
}

std::string GtpEngine::handle_line(const std::string& raw, bool* quit) {
  const std::vector<std::string> tokens = split(preprocess(raw));
  if (tokens.empty()) return {};
  std::string id;
  std::size_t first = 0;
  if (std::all_of(tokens[0].begin(), tokens[0].end(),
                  [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
    id = tokens[0];
    first = 1;
  }
  id_ = id;
  Reply reply;
  if (first >= tokens.size()) {
    reply = {false, "missing command"};
  } else {
    const std::vector<std::string> args(tokens.begin() + static_cast<std::ptrdiff_t>(first) + 1,
                                        tokens.end());
    try {
      reply = dispatch(tokens[first], args, quit);
    } catch (const std::exception& e) {
      // Nothing may escape as a crash; the state is left as it was.
      reply = {false, std::string("internal error: ") + e.what()};
    }
  }
  if (reply.streamed) return {};
  std::string text = reply.text;
  // A reply must not contain an empty line: it would end the response early.
  for (std::size_t pos; (pos = text.find("\n\n")) != std::string::npos;) text.replace(pos, 2, "\n");
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return (reply.ok ? "=" : "?") + id + (text.empty() ? "" : " " + text) + "\n\n";
}

void GtpEngine::run(std::istream& in, std::ostream& out) {
  std::mutex m;
  std::condition_variable cv;
  std::deque<std::string> lines;
  bool eof = false;
  std::thread reader([&] {
    std::string line;
    while (std::getline(in, line)) {
      if (line.size() > kMaxLine) line.resize(kMaxLine);
      std::lock_guard lock(m);
      lines.push_back(std::move(line));
      cv.notify_one();
    }
    std::lock_guard lock(m);
    eof = true;
    cv.notify_one();
  });
  input_waiting_ = [&] {
    std::lock_guard lock(m);
    return !lines.empty() || eof;
  };
  out_ = &out;
  bool quit = false;
  while (!quit) {
    std::string line;
    {
      std::unique_lock lock(m);
      cv.wait(lock, [&] { return !lines.empty() || eof; });
      if (lines.empty()) break;
      line = std::move(lines.front());
      lines.pop_front();
    }
    const std::string reply = handle_line(line, &quit);
    if (!reply.empty()) out << reply << std::flush;
  }
  out_ = nullptr;
  input_waiting_ = nullptr;
  // A reader blocked on an open pipe ends with the process after quit.
  if (eof) {
    reader.join();
  } else {
    reader.detach();
  }
}

bool GtpEngine::parse_color(const std::string& s, go::Color* c) const {
  const std::string t = lower(s);
  if (t == "b" || t == "black") return *c = go::kBlack, true;
  if (t == "w" || t == "white") return *c = go::kWhite, true;
  return false;
}

bool GtpEngine::parse_vertex(const std::string& s, go::Point* p) const {
  const auto a = state_.parse_action(s);
  if (!a) return false;
  *p = state_.point_of(*a);
  return true;
}

std::string GtpEngine::vertex(go::Point p) const {
  return state_.action_to_string(state_.action_of(p));
}

GtpEngine::Reply GtpEngine::dispatch(const std::string& cmd, const std::vector<std::string>& args,
                                     bool* quit) {
  if (cmd == "protocol_version") return {true, "2"};
  if (cmd == "name") return {true, config_.name};
  if (cmd == "version") return {true, config_.version};
  if (cmd == "known_command") {
    if (args.empty()) return {false, "missing argument"};
    const auto& k = command_list();
    return {true, std::find(k.begin(), k.end(), args[0]) != k.end() ? "true" : "false"};
  }
  if (cmd == "list_commands") {
    std::string s;
    for (const auto& c : command_list()) s += c + "\n";
    return {true, s};
  }
  if (cmd == "quit") {
    if (quit) *quit = true;
    return {true, ""};
  }
  if (cmd == "boardsize") {
    int n = 0;
    if (args.empty() || !parse_int(args[0], &n)) return {false, "boardsize not an integer"};
    return set_board_size(n);
  }
  if (cmd == "clear_board") {
    go::Rules rules = state_.rules();
    rules.komi = komi_;
    new_position(go::State(state_.size(), rules));
    return {true, ""};
  }
  if (cmd == "komi") {
    float k = 0;
    if (args.empty() || !parse_float(args[0], &k)) return {false, "komi not a float"};
    komi_ = k;
    state_.set_komi(k);
    for (go::State& s : history_) s.set_komi(k);
    return {true, ""};
  }
  if (cmd == "play") return play(args);
  if (cmd == "genmove") return genmove(args, false);
  if (cmd == "kgs-genmove_cleanup") return genmove(args, true);
  if (cmd == "reg_genmove") {
    go::Color c;
    if (args.empty() || !parse_color(args[0], &c)) return {false, "invalid color"};
    bool resign = false;
    ThinkLimits limits{time_, clocks_[c == go::kBlack ? 0 : 1], false};
    const go::Point p = player_->genmove(state_, c, limits, &resign, nullptr);
    return {true, resign ? "resign" : vertex(p)};
  }
  if (cmd == "undo") {
    if (history_.empty()) return {false, "cannot undo"};
    state_ = history_.back();
    history_.pop_back();
    player_->reset();
    return {true, ""};
  }
  if (cmd == "showboard") return showboard();
  if (cmd == "final_score") return final_score();
  if (cmd == "final_status_list") return final_status_list(args);
  if (cmd == "time_settings") return time_settings(args, false);
  if (cmd == "kgs-time_settings") return time_settings(args, true);
  if (cmd == "time_left") return time_left(args);
  if (cmd == "fixed_handicap") return fixed_handicap(args, false);
  if (cmd == "place_free_handicap") return fixed_handicap(args, true);
  if (cmd == "set_free_handicap") return set_free_handicap(args);
  if (cmd == "loadsgf") return loadsgf(args);
  if (cmd == "printsgf") {
    const std::string text = sgf::write_go(sgf::record_of(state_, "", "", ""));
    if (args.empty()) return {true, "\n" + text};
    std::ofstream f(args[0], std::ios::binary);
    f << text;
    if (!f) return {false, "cannot write " + args[0]};
    return {true, ""};
  }
  if (cmd == "cputime") {
    std::ostringstream os;
    os << static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
    return {true, os.str()};
  }
  if (cmd == "gogui-analyze_commands")
    return {
        true,
        "dboard/Ownership/arbor-ownership\ngfx/Visits/arbor-visits\nstring/Show Board/showboard"};
  if (cmd == "arbor-visits") {
    // A one-second search from the current position, its visits as labels.
    const auto start = std::chrono::steady_clock::now();
    std::vector<MoveInfo> last;
    std::function<bool(const std::vector<MoveInfo>&)> collect =
        [&](const std::vector<MoveInfo>& infos) {
          last = infos;
          return std::chrono::steady_clock::now() - start < std::chrono::seconds(1);
        };
    bool resign = false;
    const int side = state_.color_to_move() == go::kBlack ? 0 : 1;
    player_->genmove(state_, state_.color_to_move(), ThinkLimits{time_, clocks_[side], true},
                     &resign, &collect);
    std::string out = "LABEL";
    for (const MoveInfo& m : last)
      if (m.point != go::kNoPoint) out += " " + vertex(m.point) + " " + std::to_string(m.visits);
    return {true, out};
  }
  if (cmd == "arbor-ownership") {
    const go::Ownership own = go::estimate_ownership(state_, config_.ownership_playouts, rng_);
    std::ostringstream os;
    os << "\n";
    for (int r = 0; r < state_.size(); ++r) {
      for (int c = 0; c < state_.size(); ++c) {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%s%.2f", c ? " " : "", own.balance(r * state_.size() + c));
        os << buf;
      }
      os << "\n";
    }
    return {true, os.str()};
  }
  if (cmd == "lz-analyze") return analyze(args, false, false);
  if (cmd == "kata-analyze") return analyze(args, true, false);
  if (cmd == "lz-genmove_analyze") return analyze(args, false, true);
  if (cmd == "kata-genmove_analyze") return analyze(args, true, true);
  return {false, "unknown command"};
}

GtpEngine::Reply GtpEngine::set_board_size(int n) {
  if (n < 5 || n > go::kMaxSize || !player_->plays_size(n)) return {false, "unacceptable size"};
  go::Rules rules = state_.rules();
  rules.komi = komi_;
  new_position(go::State(n, rules));
  return {true, ""};
}

GtpEngine::Reply GtpEngine::play(const std::vector<std::string>& args) {
  go::Color c;
  go::Point p;
  if (args.size() < 2) return {false, "syntax error: play COLOR VERTEX"};
  if (!parse_color(args[0], &c)) return {false, "invalid color"};
  if (!parse_vertex(args[1], &p)) return {false, "invalid vertex"};
  if (state_.history_full()) return {false, "illegal move (the game is too long)"};
  if (!state_.is_legal_move(c, p)) return {false, "illegal move"};
  history_.push_back(state_);
  state_.play(c, p);
  return {true, ""};
}

GtpEngine::Reply GtpEngine::genmove(const std::vector<std::string>& args, bool /*cleanup*/) {
  // Tromp-Taylor scoring already makes the engine capture dead stones before
  // it passes, which is what kgs-genmove_cleanup asks for.
  go::Color c;
  if (args.empty() || !parse_color(args[0], &c)) return {false, "invalid color"};
  if (state_.history_full()) return {true, "pass"};
  bool resign = false;
  const int side = c == go::kBlack ? 0 : 1;
  ThinkLimits limits{time_, clocks_[side], false};
  const auto t0 = std::chrono::steady_clock::now();
  go::Point p = player_->genmove(state_, c, limits, &resign, nullptr);
  charge(time_, clocks_[side],
         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  if (resign) return {true, "resign"};
  if (!state_.is_legal_move(c, p)) p = go::kNoPoint;  // never answer an illegal move
  history_.push_back(state_);
  state_.play(c, p);
  return {true, vertex(p)};
}

GtpEngine::Reply GtpEngine::final_score() {
  // A game ended by two passes is scored as it stands (Tromp-Taylor); an
  // unfinished one by who owns each point in random playouts.
  if (state_.passes() >= 2) return {true, score_text(state_.score())};
  const go::Ownership own = go::estimate_ownership(state_, config_.ownership_playouts, rng_);
  float score = -state_.rules().komi;
  for (int i = 0; i < state_.size() * state_.size(); ++i) {
    const float b = own.balance(i);
    score += b > 0 ? 1.0f : b < 0 ? -1.0f : 0.0f;
  }
  return {true, score_text(score)};
}

GtpEngine::Reply GtpEngine::final_status_list(const std::vector<std::string>& args) {
  if (args.empty()) return {false, "missing argument"};
  const std::string want = lower(args[0]);
  if (want != "alive" && want != "dead" && want != "seki") return {false, "invalid status"};
  const go::Ownership own = go::estimate_ownership(state_, config_.ownership_playouts, rng_);
  const go::Board& b = state_.board();
  const int n = state_.size();
  std::vector<bool> listed(static_cast<std::size_t>(n * n), false);
  std::string out;
  for (int i = 0; i < n * n; ++i) {
    const go::Point p = state_.point_of(i);
    if (b.at(p) == go::kEmpty || listed[static_cast<std::size_t>(i)]) continue;
    // Judge the whole chain by its stones' average fate.
    std::vector<int> chain;
    float kept = 0, neutral_libs = 0;
    int libs = 0;
    for (int j = 0; j < n * n; ++j) {
      const go::Point q = state_.point_of(j);
      if (b.at(q) == b.at(p) && b.chain_head(q) == b.chain_head(p)) {
        chain.push_back(j);
        listed[static_cast<std::size_t>(j)] = true;
        kept += b.at(p) == go::kBlack ? own.black[static_cast<std::size_t>(j)]
                                      : own.white[static_cast<std::size_t>(j)];
      }
    }
    for (int j = 0; j < n * n; ++j) {
      const go::Point q = state_.point_of(j);
      if (b.at(q) != go::kEmpty) continue;
      bool adjacent = false;
      for (int k : chain) {
        const int dr = std::abs(j / n - k / n), dc = std::abs(j % n - k % n);
        adjacent = adjacent || dr + dc == 1;
      }
      if (!adjacent) continue;
      ++libs;
      neutral_libs +=
          1.0f - own.black[static_cast<std::size_t>(j)] - own.white[static_cast<std::size_t>(j)];
    }
    kept /= static_cast<float>(chain.size());
    const bool dead = kept < 0.5f;
    const bool seki = !dead && libs > 0 && neutral_libs / static_cast<float>(libs) >= 0.5f;
    const std::string status = dead ? "dead" : seki ? "seki" : "alive";
    if (status != want) continue;
    std::string line;
    for (int k : chain) line += (line.empty() ? "" : " ") + state_.action_to_string(k);
    out += line + "\n";
  }
  return {true, out};
}

GtpEngine::Reply GtpEngine::fixed_handicap(const std::vector<std::string>& args,
                                           bool free_placement) {
  int count = 0;
  if (args.empty() || !parse_int(args[0], &count)) return {false, "handicap not an integer"};
  if (state_.board().num_empty() != state_.size() * state_.size() || !state_.moves().empty())
    return {false, "board not empty"};
  std::vector<go::Point> points;
  if (const auto fixed = go::fixed_handicap(state_.board(), count)) {
    points = *fixed;
  } else if (free_placement && count >= 2 && count < state_.size() * state_.size()) {
    // Beyond the fixed points: the largest fixed set, then the third line
    // and inwards, row by row.
    const auto base = go::fixed_handicap(state_.board(), state_.size() % 2 ? 9 : 4);
    if (base) points = *base;
    for (int line = 2; line <= state_.size() / 2 && static_cast<int>(points.size()) < count; ++line)
      for (int i = 0; i < state_.size() * state_.size() && static_cast<int>(points.size()) < count;
           ++i) {
        const int r = i / state_.size(), c = i % state_.size();
        const int edge = std::min({r, c, state_.size() - 1 - r, state_.size() - 1 - c});
        const go::Point p = state_.point_of(i);
        if (edge == line && std::find(points.begin(), points.end(), p) == points.end())
          points.push_back(p);
      }
    for (int i = 0; i < state_.size() * state_.size() && static_cast<int>(points.size()) < count;
         ++i)
      if (std::find(points.begin(), points.end(), state_.point_of(i)) == points.end())
        points.push_back(state_.point_of(i));
    points.resize(std::min<std::size_t>(points.size(), static_cast<std::size_t>(count)));
  } else {
    return {false, "invalid handicap"};
  }
  go::State s = state_;
  for (go::Point p : points)
    if (!s.set_setup_stone(p, go::kBlack)) return {false, "invalid handicap"};
  s.set_to_move(go::kWhite);
  new_position(s);
  std::string out;
  for (go::Point p : points) out += (out.empty() ? "" : " ") + vertex(p);
  return {true, out};
}

GtpEngine::Reply GtpEngine::set_free_handicap(const std::vector<std::string>& args) {
  if (state_.board().num_empty() != state_.size() * state_.size() || !state_.moves().empty())
    return {false, "board not empty"};
  if (args.size() < 2 || static_cast<int>(args.size()) >= state_.size() * state_.size())
    return {false, "bad vertex list"};
  go::State s = state_;
  for (const std::string& v : args) {
    go::Point p;
    if (!parse_vertex(v, &p) || p == go::kNoPoint || s.board().at(p) != go::kEmpty)
      return {false, "bad vertex list"};
    if (!s.set_setup_stone(p, go::kBlack)) return {false, "bad vertex list"};
  }
  s.set_to_move(go::kWhite);
  new_position(s);
  return {true, ""};
}

GtpEngine::Reply GtpEngine::loadsgf(const std::vector<std::string>& args) {
  if (args.empty()) return {false, "missing filename"};
  std::ifstream f(args[0], std::ios::binary);
  if (!f) return {false, "cannot load file"};
  std::ostringstream text;
  text << f.rdbuf();
  int move_number = -1;
  if (args.size() >= 2 && (!parse_int(args[1], &move_number) || move_number < 1))
    return {false, "invalid move number"};
  try {
    sgf::GoRecord record = sgf::read_go(text.str());
    if (record.size < 5 || !player_->plays_size(record.size))
      return {false, "cannot load file: unacceptable size"};
    if (move_number > 0 && static_cast<std::size_t>(move_number - 1) < record.moves.size()) {
      const go::Color next = record.moves[static_cast<std::size_t>(move_number - 1)].color;
      record.moves.resize(static_cast<std::size_t>(move_number - 1));
      record.move_offsets.resize(record.moves.size());
      record.to_move = record.moves.empty() ? next : go::kEmpty;
      if (!record.moves.empty()) {
        go::State s = sgf::replay(record);
        s.set_to_move(next);
        if (!record.komi_given) s.set_komi(komi_);
        komi_ = s.rules().komi;
        new_position(s);
        return {true, next == go::kBlack ? "black" : "white"};
      }
    }
    go::State s = sgf::replay(record);
    if (!record.komi_given) s.set_komi(komi_);
    komi_ = s.rules().komi;
    new_position(s);
    return {true, s.color_to_move() == go::kBlack ? "black" : "white"};
  } catch (const sgf::SgfError& e) {
    return {false, std::string("cannot load file: ") + e.what()};
  }
}

GtpEngine::Reply GtpEngine::showboard() const { return {true, "\n" + state_.to_string()}; }

GtpEngine::Reply GtpEngine::time_settings(const std::vector<std::string>& args, bool kgs) {
  std::vector<int> v;
  std::size_t first = kgs ? 1 : 0;
  if (kgs && args.empty()) return {false, "syntax error"};
  for (std::size_t i = first; i < args.size(); ++i) {
    int x = 0;
    if (!parse_int(args[i], &x) || x < 0) return {false, "syntax error"};
    v.push_back(x);
  }
  TimeSettings t;
  t.unlimited = false;
  if (!kgs) {
    if (v.size() != 3) return {false, "syntax error"};
    t.main_time = v[0];
    if (v[1] > 0 && v[2] == 0) {
      t.unlimited = true;  // GTP: byo-yomi time without stones means no limit
    } else if (v[2] > 0) {
      t.overtime = Overtime::kCanadian;
      t.period_time = v[1];
      t.period_stones = v[2];
    }
  } else {
    const std::string kind = lower(args[0]);
    if (kind == "none" && v.empty()) {
      t.unlimited = true;
    } else if (kind == "absolute" && v.size() == 1) {
      t.main_time = v[0];
    } else if (kind == "byoyomi" && v.size() == 3) {
      t.main_time = v[0];
      t.overtime = Overtime::kJapanese;
      t.period_time = v[1];
      t.periods = v[2];
    } else if (kind == "canadian" && v.size() == 3) {
      t.main_time = v[0];
      t.overtime = Overtime::kCanadian;
      t.period_time = v[1];
      t.period_stones = v[2];
    } else {
      return {false, "syntax error"};
    }
  }
  if (!t.unlimited && t.main_time <= 0 && t.overtime == Overtime::kNone) t.unlimited = true;
  time_ = t;
  clocks_[0] = clocks_[1] = start_clock(time_);
  return {true, ""};
}

GtpEngine::Reply GtpEngine::time_left(const std::vector<std::string>& args) {
  go::Color c;
  int seconds = 0, stones = 0;
  if (args.size() != 3 || !parse_color(args[0], &c) || !parse_int(args[1], &seconds) ||
      !parse_int(args[2], &stones) || seconds < 0 || stones < 0)
    return {false, "syntax error"};
  Clock& clock = clocks_[c == go::kBlack ? 0 : 1];
  if (stones == 0) {
    clock.main_left = seconds;
    clock.in_overtime = false;
  } else {
    clock.main_left = 0;
    clock.in_overtime = true;
    if (time_.overtime == Overtime::kJapanese) {
      clock.periods_left = stones;
      clock.period_left = seconds;
    } else {
      clock.period_left = seconds;
      clock.stones_left = stones;
    }
  }
  return {true, ""};
}

std::string GtpEngine::info_line(const std::vector<MoveInfo>& infos, bool kata) const {
  std::ostringstream os;
  for (std::size_t i = 0; i < infos.size(); ++i) {
    const MoveInfo& m = infos[i];
    if (i) os << " ";
    os << "info move " << vertex(m.point) << " visits " << m.visits;
    if (kata) {
      os << " winrate " << m.winrate << " prior " << m.prior << " lcb " << m.lcb;
    } else {
      // Leela Zero's integer units: winrate and lcb in 1/10000, prior too.
      os << " winrate " << static_cast<int>(m.winrate * 10000) << " prior "
         << static_cast<int>(m.prior * 10000) << " lcb "
         << static_cast<int>(std::max(0.0f, m.lcb) * 10000);
    }
    os << " order " << i << " pv";
    for (go::Point p : m.pv) os << " " << vertex(p);
  }
  return os.str();
}

GtpEngine::Reply GtpEngine::analyze(const std::vector<std::string>& args, bool kata,
                                    bool then_play) {
  // lz-analyze [color] [interval] (centiseconds), as Sabaki and Lizzie send.
  go::Color color = state_.color_to_move();
  int interval = 100;
  for (const std::string& a : args) {
    go::Color c;
    int x = 0;
    if (parse_color(a, &c)) {
      color = c;
    } else if (parse_int(a, &x) && x >= 0) {
      interval = x;
    } else if (a != "interval" && a != "minmoves" && a != "maxmoves" && a != "ownership") {
      return {false, "syntax error"};
    }
  }
  if (out_ == nullptr) return {false, "analysis needs the command loop"};
  // The reply header now; then info lines until input arrives; then the
  // blank line that ends the response.
  *out_ << "=" << id_ << "\n" << std::flush;
  auto last = std::chrono::steady_clock::now();
  std::function<bool(const std::vector<MoveInfo>&)> callback =
      [&](const std::vector<MoveInfo>& infos) {
        const auto now = std::chrono::steady_clock::now();
        const bool stop = input_waiting_ && input_waiting_();
        // Every interval, and once more when stopping, so a front end always
        // sees the final candidates.
        if (!infos.empty() && (stop || now - last >= std::chrono::milliseconds(interval * 10))) {
          *out_ << info_line(infos, kata) << "\n" << std::flush;
          last = now;
        }
        return !stop;
      };
  bool resign = false;
  const int side = color == go::kBlack ? 0 : 1;
  ThinkLimits limits{time_, clocks_[side], !then_play};
  go::Point p = player_->genmove(state_, color, limits, &resign, &callback);
  if (then_play) {
    if (resign) {
      *out_ << "play resign\n";
    } else {
      if (!state_.is_legal_move(color, p)) p = go::kNoPoint;
      history_.push_back(state_);
      state_.play(color, p);
      *out_ << "play " << vertex(p) << "\n";
    }
  }
  *out_ << "\n" << std::flush;
  return {true, "", true};
}

}  // namespace arbor::gtp
