#include "gtp/gomocup.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <exception>
#include <set>

namespace arbor::gomocup {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::optional<std::int64_t> parse_int(std::string_view s) {
  s = trim(s);
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || end != s.data() + s.size()) return std::nullopt;
  return v;
}

// "a,b" (spaces allowed around the numbers) as two integers.
std::optional<std::pair<std::int64_t, std::int64_t>> parse_pair(std::string_view s) {
  const auto comma = s.find(',');
  if (comma == std::string_view::npos) return std::nullopt;
  const auto a = parse_int(s.substr(0, comma)), b = parse_int(s.substr(comma + 1));
  if (!a || !b) return std::nullopt;
  return std::pair{*a, *b};
}

// Printable and short: a hostile line must not come back verbatim.
std::string quoted(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 40)) out += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  if (s.size() > 40) out += "...";
  return "'" + out + "'";
}

}  // namespace

MoveBudget Brain::budget() const {
  MoveBudget b;
  // timeout_turn 0 asks for an instant move; unsent, a second a move.
  double turn = timeout_turn_ < 0 ? 1.0 : static_cast<double>(timeout_turn_) / 1000.0;
  if (timeout_turn_ == 0) turn = 0.05;
  double seconds = turn;
  if (time_left_ >= 0 && time_left_ < 2147483647 && timeout_match_ != 0) {
    // Spread what is left over the moves this game may still need.
    const int empty = state_ ? state_->num_actions() - state_->stones() : 225;
    const double moves_left = std::clamp(empty / 4.0, 10.0, 60.0);
    seconds = std::min(seconds, static_cast<double>(time_left_) / 1000.0 / moves_left);
  }
  // Margins for process and pipe overheads, and for the clock's grain.
  b.seconds = std::max(0.005, seconds * 0.85 - 0.03);
  b.max_memory = static_cast<std::size_t>(std::max<std::int64_t>(0, max_memory_));
  return b;
}

std::vector<std::string> Brain::start(int width, int height) {
  gomoku::Rules rules;
  rules.width = width;
  rules.height = height;
  rules.exact_five = exact_five_;
  if (const std::string problem = rules.validate(); !problem.empty())
    return {"ERROR unsupported board: " + problem};
  width_ = width;
  height_ = height;
  state_.emplace(rules);
  in_board_ = false;
  return {"OK"};
}

void Brain::rebuild(const std::vector<Action>& moves) {
  gomoku::Rules rules = state_->rules();
  rules.exact_five = exact_five_;
  gomoku::State s(rules);
  for (Action m : moves) s.apply(m);
  state_ = s;
}

std::optional<Action> Brain::parse_cell(std::string_view text) const {
  const auto p = parse_pair(text);
  if (!p || p->first < 0 || p->second < 0 || p->first >= width_ || p->second >= height_)
    return std::nullopt;
  return static_cast<Action>(p->second * width_ + p->first);
}

std::string Brain::cell_text(Action a) const {
  return std::to_string(a % width_) + "," + std::to_string(a / width_);
}

std::vector<std::string> Brain::think(std::vector<std::string> out) {
  if (state_->is_terminal()) {
    out.push_back("ERROR the game is over");
    return out;
  }
  Action a = kNoAction;
  try {
    a = engine_(*state_, budget());
  } catch (const std::exception& e) {
    // An engine that cannot play this game (a net for another board) is
    // reported; the brain and its game stay as they were.
    std::string message = e.what();
    std::replace(message.begin(), message.end(), '\n', ' ');  // a reply is one line
    out.push_back("ERROR " + message);
    return out;
  }
  if (!state_->is_legal(a)) {
    out.push_back("ERROR the engine chose an illegal move");
    return out;
  }
  state_->apply(a);
  out.push_back(cell_text(a));
  return out;
}

std::vector<std::string> Brain::info(std::string_view rest) {
  rest = trim(rest);
  const auto space = rest.find_first_of(" \t");
  const std::string key = std::string(rest.substr(0, space));
  const std::string_view value =
      space == std::string_view::npos ? std::string_view{} : trim(rest.substr(space));
  const auto number = parse_int(value);
  if (key == "timeout_turn" && number)
    timeout_turn_ = std::max<std::int64_t>(0, *number);
  else if (key == "timeout_match" && number)
    timeout_match_ = std::max<std::int64_t>(0, *number);
  else if (key == "time_left" && number)
    time_left_ = std::max<std::int64_t>(0, *number);
  else if (key == "max_memory" && number)
    max_memory_ = std::max<std::int64_t>(0, *number);
  else if (key == "rule" && number) {
    const bool exact = (*number & 1) != 0;
    if (*number & 4)
      pending_.push_back("ERROR renju rules (rule 4) are not supported; playing " +
                         std::string(exact ? "exact five" : "freestyle"));
    if (*number & 2) pending_.push_back("ERROR continuous game (rule 2) is not supported");
    if (*number & 8) pending_.push_back("ERROR caro (rule 8) is not supported");
    if (exact != exact_five_) {
      exact_five_ = exact;
      if (state_) {
        std::vector<Action> moves(state_->history().begin(), state_->history().end());
        rebuild(moves);
      }
    }
  } else if ((key == "timeout_turn" || key == "timeout_match" || key == "time_left" ||
              key == "max_memory" || key == "rule") &&
             !number) {
    pending_.push_back("ERROR INFO " + key + ": not a number: " + quoted(value));
  }
  // Other keys (game_type, evaluate, folder, unknown ones) are ignored.
  return {};
}

std::vector<std::string> Brain::finish_board() {
  in_board_ = false;
  if (!board_error_.empty()) return {"ERROR BOARD: " + board_error_};
  std::vector<Action> own, opp;
  for (const auto& [cell, who] : board_lines_) (who == 1 ? own : opp).push_back(cell);
  // The brain is to move: it is Black with as many stones as the opponent,
  // White with one fewer.
  const bool brain_black = own.size() == opp.size();
  if (!brain_black && opp.size() != own.size() + 1)
    return {"ERROR BOARD: " + std::to_string(own.size()) + " own and " +
            std::to_string(opp.size()) +
            " opponent stones cannot be a position with the brain to move"};
  const std::vector<Action>& black = brain_black ? own : opp;
  const std::vector<Action>& white = brain_black ? opp : own;
  std::vector<Action> moves;
  for (std::size_t i = 0; i < black.size(); ++i) {
    moves.push_back(black[i]);
    if (i < white.size()) moves.push_back(white[i]);
  }
  gomoku::Rules rules = state_->rules();
  gomoku::State s(rules);
  for (std::size_t i = 0; i < moves.size(); ++i) {
    if (s.is_terminal()) return {"ERROR BOARD: the position already has five in a row"};
    s.apply(moves[i]);
  }
  if (s.winner() >= 0) return {"ERROR BOARD: the position already has five in a row"};
  state_ = s;
  return think({});
}

std::vector<std::string> Brain::handle(std::string_view raw) {
  const std::string_view line = trim(raw);
  if (line.empty() || ended_) return {};
  const auto space = line.find_first_of(" \t");
  const std::string command = upper(line.substr(0, space));
  const std::string_view rest =
      space == std::string_view::npos ? std::string_view{} : line.substr(space);

  if (in_board_) {
    if (command == "DONE") return finish_board();
    const auto comma = line.rfind(',');
    const auto cell =
        comma == std::string_view::npos ? std::nullopt : parse_cell(line.substr(0, comma));
    const auto field =
        comma == std::string_view::npos ? std::nullopt : parse_int(line.substr(comma + 1));
    if (board_error_.empty()) {
      if (!cell || !field)
        board_error_ = "bad line " + quoted(line);
      else if (*field == 3)
        board_error_ = "field 3 (continuous game or renju) is not supported";
      else if (*field != 1 && *field != 2)
        board_error_ = "bad field in " + quoted(line);
      else if (std::any_of(board_lines_.begin(), board_lines_.end(),
                           [&](const auto& e) { return e.first == *cell; }))
        board_error_ = "the cell " + quoted(line) + " is given twice";
      else
        board_lines_.emplace_back(*cell, static_cast<int>(*field));
    }
    return {};
  }
  if (command == "INFO") return info(rest);
  if (command == "END") {
    ended_ = true;
    return {};
  }
  std::vector<std::string> out;
  out.swap(pending_);
  const auto add = [&](std::string s) {
    out.push_back(std::move(s));
    return out;
  };
  if (command == "ABOUT")
    return add("name=\"" + about_.name + "\", version=\"" + about_.version + "\", author=\"" +
               about_.author + "\", country=\"" + about_.country + "\"");
  if (command == "START") {
    const auto n = parse_int(rest);
    if (!n) return add("ERROR START needs a board size");
    if (*n < gomoku::kMinSize || *n > gomoku::kMaxSize)
      return add("ERROR unsupported size " + std::to_string(*n) + " (this brain plays " +
                 std::to_string(gomoku::kMinSize) + ".." + std::to_string(gomoku::kMaxSize) + ")");
    for (auto& s : start(static_cast<int>(*n), static_cast<int>(*n))) out.push_back(s);
    return out;
  }
  if (command == "RECTSTART") {
    const auto p = parse_pair(rest);
    if (!p) return add("ERROR RECTSTART needs width,height");
    if (p->first < gomoku::kMinSize || p->first > gomoku::kMaxSize ||
        p->second < gomoku::kMinSize || p->second > gomoku::kMaxSize)
      return add("ERROR unsupported board " + std::to_string(p->first) + "x" +
                 std::to_string(p->second));
    for (auto& s : start(static_cast<int>(p->first), static_cast<int>(p->second))) out.push_back(s);
    return out;
  }
  if (command == "RESTART" || command == "BEGIN" || command == "TURN" || command == "BOARD" ||
      command == "TAKEBACK" || command == "PLAY") {
    if (!state_) return add("ERROR no board yet: send START first");
  }
  if (command == "RESTART") {
    for (auto& s : start(width_, height_)) out.push_back(s);
    return out;
  }
  if (command == "BEGIN") {
    if (state_->stones() != 0) return add("ERROR BEGIN on a board that is not empty");
    return think(std::move(out));
  }
  if (command == "TURN" || command == "PLAY") {
    const auto cell = parse_cell(rest);
    if (!cell) return add("ERROR " + command + ": not a cell on this board: " + quoted(trim(rest)));
    if (state_->is_terminal()) return add("ERROR the game is over");
    if (!state_->is_legal(*cell))
      return add("ERROR " + command + ": the cell " + cell_text(*cell) + " is taken");
    state_->apply(*cell);
    if (command == "PLAY") return add(cell_text(*cell));  // a move imposed on the brain itself
    if (state_->is_terminal()) return add("MESSAGE the game is over");
    return think(std::move(out));
  }
  if (command == "BOARD") {
    in_board_ = true;
    board_lines_.clear();
    board_error_.clear();
    return out;  // the old position stays until a good DONE
  }
  if (command == "TAKEBACK") {
    const auto cell = parse_cell(rest);
    if (!cell) return add("ERROR TAKEBACK: not a cell on this board: " + quoted(trim(rest)));
    if (state_->last_move() != *cell)
      return add("ERROR TAKEBACK: " + cell_text(*cell) + " is not the last stone played");
    std::vector<Action> moves(state_->history().begin(), state_->history().end() - 1);
    rebuild(moves);
    return add("OK");
  }
  return add("UNKNOWN command " + quoted(line));
}

}  // namespace arbor::gomocup
