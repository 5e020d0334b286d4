#include "games/go/state.h"

#include <algorithm>
#include <cctype>

#include "core/check.h"
#include "games/go/ladder.h"
#include "games/symmetry.h"
#include "games/zobrist.h"

namespace arbor::go {

namespace {
constexpr std::uint64_t kSalt = 0x676f'5354;
constexpr std::uint64_t kWhiteToMoveKey = zobrist_key(kSalt, 1);
constexpr std::uint64_t kOnePassKey = zobrist_key(kSalt, 2);
constexpr std::uint64_t kTwoPassKey = zobrist_key(kSalt, 3);
constexpr std::uint64_t kResignKey = zobrist_key(kSalt, 4);
std::uint64_t ko_key(Point p) { return zobrist_key(kSalt, 1000u + static_cast<std::uint64_t>(p)); }
constexpr char kColumns[] = "ABCDEFGHJKLMNOPQRST";
}  // namespace

Rules default_rules(int size) {
  Rules r;
  r.komi = size <= 9 ? 7.0f : 7.5f;
  return r;
}

int feature_planes(Features f) {
  switch (f) {
    case Features::kAlphaZero:
      return 17;
    case Features::kCompact:
      return 14;
    case Features::kAlphaZeroLiberties:
      return 24;
    case Features::kAlphaZeroLadders:
      return 26;
  }
  return 0;
}

bool features_extend(Features wide, Features narrow) {
  // The chain of sets, each the one before it and more planes.
  const auto rank = [](Features f) {
    return f == Features::kAlphaZero ? 0 : f == Features::kAlphaZeroLiberties ? 1 : 2;
  };
  return wide != Features::kCompact && narrow != Features::kCompact && rank(wide) > rank(narrow);
}

namespace {
constexpr Features kAllFeatures[] = {Features::kAlphaZero, Features::kCompact,
                                     Features::kAlphaZeroLiberties, Features::kAlphaZeroLadders};
}  // namespace

std::optional<Features> features_for_planes(int planes) {
  for (Features f : kAllFeatures)
    if (feature_planes(f) == planes) return f;
  return std::nullopt;
}

std::string_view feature_name(Features f) {
  switch (f) {
    case Features::kAlphaZero:
      return "alphazero";
    case Features::kCompact:
      return "compact";
    case Features::kAlphaZeroLiberties:
      return "alphazero-liberties";
    case Features::kAlphaZeroLadders:
      return "alphazero-ladders";
  }
  return "";
}

std::optional<Features> features_named(std::string_view name) {
  for (Features f : kAllFeatures)
    if (feature_name(f) == name) return f;
  return std::nullopt;
}

State::State(int size, const Rules& rules, Features features)
    : board_(size), rules_(rules), features_(features) {
  remember_position();
  record_board();
}

int State::max_plies() const {
  return rules_.max_plies > 0 ? rules_.max_plies : 3 * size() * size();
}

Action State::action_of(Point p) const {
  if (p == kNoPoint) return pass_action();
  return board_.row(p) * size() + board_.col(p);
}

Point State::point_of(Action a) const {
  if (a == pass_action()) return kNoPoint;
  return board_.point(a / size(), a % size());
}

bool State::superko_violation(Color c, Point p) const {
  const std::uint64_t h = board_.hash_after(p, c);
  if (!position_filter_[h & 4095u]) return false;
  return std::find(positions_.begin(), positions_.end(), h) != positions_.end();
}

bool State::is_legal_move(Color c, Point p) const {
  if (p == kNoPoint) return true;
  if (!board_.on_board(p)) return false;
  return board_.is_legal(p, c, rules_.allow_suicide) && !superko_violation(c, p);
}

std::string State::illegal_reason(Color c, Point p) const {
  if (p == kNoPoint) return {};
  if (!board_.on_board(p)) return "off the board";
  if (board_.at(p) != kEmpty) return "occupied";
  if (board_.ko_point() == p && board_.ko_color() == c) return "ko";
  if (!board_.is_legal(p, c, rules_.allow_suicide)) return "suicide";
  if (superko_violation(c, p)) return "superko";
  return {};
}

void State::legal_actions(ActionList& out) const {
  out.clear();
  if (is_terminal()) return;
  for (int r = 0; r < size(); ++r)
    for (int c = 0; c < size(); ++c)
      if (is_legal_move(to_move_, board_.point(r, c))) out.push_back(r * size() + c);
  out.push_back(pass_action());
}

void State::search_actions(ActionList& out) const {
  legal_actions(out);
  std::size_t kept = 0;
  for (const Action a : out)
    if (!fills_own_eye(a)) out[kept++] = a;
  out.resize(kept);
}

bool State::is_legal(Action a) const {
  if (a < 0 || a >= num_actions() || is_terminal()) return false;
  return is_legal_move(to_move_, point_of(a));
}

void State::apply(Action a) {
  ARBOR_CHECK(is_legal(a));
  play(to_move_, point_of(a));
}

void State::play(Color c, Point p) {
  ARBOR_CHECK(is_legal_move(c, p));
  ARBOR_CHECK(!history_full());
  if (p == kNoPoint) {
    board_.pass();
    ++passes_;
  } else {
    board_.play(p, c);
    passes_ = 0;
    remember_position();
  }
  moves_.push_back({p, c});
  ++ply_;
  to_move_ = opponent(c);
  record_board();
}

void State::set_to_move(Color c) {
  ARBOR_CHECK(c == kBlack || c == kWhite);
  to_move_ = c;
}

void State::resign(Color loser) {
  ARBOR_CHECK(loser == kBlack || loser == kWhite);
  resigned_ = loser;
}

bool State::set_setup_stone(Point p, Color c) {
  if (!moves_.empty() || !board_.on_board(p)) return false;
  Board trial = board_;
  trial.set_stone(p, c);
  if (!trial.chains_have_liberties()) return false;
  board_ = trial;
  // Keep one entry per point: a later AB/AW/AE on the same point replaces it.
  FixedVector<Move, kMaxSize * kMaxSize> kept;
  for (const Move& m : setup_)
    if (m.point != p) kept.push_back(m);
  if (c != kEmpty) kept.push_back({p, c});
  setup_ = kept;
  positions_.clear();
  position_filter_.reset();
  remember_position();
  record_board();
  return true;
}

void State::remember_position() {
  const std::uint64_t h = board_.stones_hash();
  positions_.push_back(h);
  position_filter_.set(h & 4095u);
}

void State::record_board() {
  const int n = size() * size();
  for (int t = kHistory - 1; t > 0; --t)
    std::copy_n(past_[static_cast<std::size_t>(t - 1)].begin(), n,
                past_[static_cast<std::size_t>(t)].begin());
  for (int i = 0; i < n; ++i)
    past_[0][static_cast<std::size_t>(i)] = board_.at(board_.point(i / size(), i % size()));
}

Returns State::returns() const {
  if (resigned_ != kEmpty) return win_for(resigned_ == kBlack ? 1 : 0);
  const float s = score();
  if (s > 0) return win_for(0);
  if (s < 0) return win_for(1);
  return kDraw;
}

bool State::final_ownership(int player, std::span<float> owner, float& margin) const {
  if (!is_terminal() || resigned_ != kEmpty) return false;
  const int n = size();
  ARBOR_CHECK_EQ(owner.size(), static_cast<std::size_t>(n) * n);
  std::array<std::int8_t, kMaxPoints> colour;
  const float black_lead = static_cast<float>(board_.area_score(&colour)) - rules_.komi;
  const Color mine = player == 0 ? kBlack : kWhite;
  for (int i = 0; i < n * n; ++i) {
    const std::int8_t c = colour[static_cast<std::size_t>(board_.point(i / n, i % n))];
    owner[static_cast<std::size_t>(i)] = c == kEmpty ? 0.0f : c == mine ? 1.0f : -1.0f;
  }
  margin = (player == 0 ? black_lead : -black_lead) / static_cast<float>(n * n);
  return true;
}

Returns State::playout(Rng& rng) const {
  if (is_terminal()) return returns();
  Board b = board_;
  const int margin = b.playout(to_move_, rng, std::max(0, max_plies() - ply_) + 2);
  const float s = static_cast<float>(margin) - rules_.komi;
  return s > 0 ? win_for(0) : s < 0 ? win_for(1) : kDraw;
}

std::uint64_t State::hash() const {
  std::uint64_t h = board_.stones_hash();
  if (to_move_ == kWhite) h ^= kWhiteToMoveKey;
  if (board_.ko_point() != kNoPoint) h ^= ko_key(board_.ko_point());
  if (passes_ == 1) h ^= kOnePassKey;
  if (passes_ >= 2) h ^= kTwoPassKey;
  if (resigned_ != kEmpty) h ^= kResignKey;
  return h;
}

std::uint64_t State::compute_hash() const {
  std::uint64_t h = 0;
  for (int r = 0; r < size(); ++r)
    for (int c = 0; c < size(); ++c) {
      const Point p = board_.point(r, c);
      if (board_.at(p) != kEmpty) h ^= Board::stone_key(p, board_.at(p));
    }
  return hash() ^ board_.stones_hash() ^ h;
}

void State::encode_as(int count, std::span<float> planes) const {
  const int n = size() * size();
  const std::optional<Features> features = features_for_planes(count);
  ARBOR_CHECK(features.has_value());
  ARBOR_CHECK_EQ(static_cast<int>(planes.size()), count * n);
  const Color me = to_move_, them = opponent(to_move_);
  const float black_to_move = to_move_ == kBlack ? 1.0f : 0.0f;
  if (*features != Features::kCompact) {
    for (int t = 0; t < kHistory; ++t) {
      const auto& past = past_[static_cast<std::size_t>(t)];
      for (int i = 0; i < n; ++i) {
        planes[static_cast<std::size_t>(t * n + i)] = past[static_cast<std::size_t>(i)] == me;
        planes[static_cast<std::size_t>((kHistory + t) * n + i)] =
            past[static_cast<std::size_t>(i)] == them;
      }
    }
    std::fill_n(planes.begin() + 2 * kHistory * n, n, black_to_move);
    if (*features == Features::kAlphaZero) return;
    constexpr int kLiberties = 2 * kHistory + 1;  // the first plane after kAlphaZero's
    std::fill(planes.begin() + kLiberties * n, planes.end(), 0.0f);
    std::array<std::int16_t, kMaxPoints> libs_at_head;
    libs_at_head.fill(-1);
    for (int i = 0; i < n; ++i) {
      const Point p = board_.point(i / size(), i % size());
      const Color c = board_.at(p);
      if (c == kEmpty) continue;
      std::int16_t& libs = libs_at_head[board_.chain_head(p)];
      if (libs < 0) libs = static_cast<std::int16_t>(board_.liberties(p));
      if (libs <= 3)
        planes[static_cast<std::size_t>((kLiberties + (c == me ? 0 : 3) + libs - 1) * n + i)] =
            1.0f;
    }
    if (board_.ko_point() != kNoPoint && board_.ko_color() == me)
      planes[static_cast<std::size_t>((kLiberties + 6) * n + action_of(board_.ko_point()))] = 1.0f;
    if (*features == Features::kAlphaZeroLiberties) return;
    constexpr int kLadders = kLiberties + 7;
    std::array<std::int8_t, kMaxPoints> dies;  // at chain heads: -1 unread, 0 lives, 1 dies
    dies.fill(-1);
    for (int i = 0; i < n; ++i) {
      const Point p = board_.point(i / size(), i % size());
      const Color c = board_.at(p);
      if (c == kEmpty) continue;
      const std::int16_t libs = libs_at_head[board_.chain_head(p)];
      if (libs > 2) continue;
      std::int8_t& verdict = dies[board_.chain_head(p)];
      if (verdict < 0) {
        Point first = kNoPoint;
        verdict = libs == 1 ? dies_in_ladder_escaping(board_, p)
                            : dies_in_ladder_attacked(board_, p, kLadderBudget, &first);
        // The mover's atari that starts a ladder on an opponent chain.
        if (verdict && libs == 2 && c == them && first != kNoPoint)
          planes[static_cast<std::size_t>((kLadders + 1) * n + action_of(first))] = 1.0f;
      }
      if (verdict) planes[static_cast<std::size_t>(kLadders * n + i)] = 1.0f;
    }
    return;
  }
  std::fill(planes.begin(), planes.end(), 0.0f);
  auto set = [&](int plane, int i) { planes[static_cast<std::size_t>(plane * n + i)] = 1.0f; };
  std::array<std::int16_t, kMaxPoints> libs_at_head;
  libs_at_head.fill(-1);
  for (int i = 0; i < n; ++i) {
    const Point p = board_.point(i / size(), i % size());
    const Color c = board_.at(p);
    set(12, i);
    if (black_to_move != 0.0f) set(13, i);
    if (c == kEmpty) {
      set(2, i);
      continue;
    }
    std::int16_t& libs = libs_at_head[board_.chain_head(p)];
    if (libs < 0) libs = static_cast<std::int16_t>(board_.liberties(p));
    const int base = c == me ? 3 : 6;
    set(c == me ? 0 : 1, i);
    set(base + std::min<int>(libs, 3) - 1, i);
  }
  if (board_.ko_point() != kNoPoint && board_.ko_color() == me)
    set(9, action_of(board_.ko_point()));
  if (!moves_.empty() && moves_.back().point != kNoPoint) set(10, action_of(moves_.back().point));
  if (moves_.size() >= 2 && moves_[moves_.size() - 2].point != kNoPoint)
    set(11, action_of(moves_[moves_.size() - 2].point));
}

Action State::symmetry_action(int sym, Action a) const {
  if (a == pass_action()) return a;
  auto [r, c] = dihedral_point(sym, a / size(), a % size(), size());
  return r * size() + c;
}

State State::transformed(int sym) const {
  State t(size(), rules_, features_);
  auto map = [&](Point p) {
    if (p == kNoPoint) return kNoPoint;
    return t.point_of(symmetry_action(sym, action_of(p)));
  };
  for (const Move& m : setup_) ARBOR_CHECK(t.set_setup_stone(map(m.point), m.color));
  for (const Move& m : moves_) t.play(m.color, map(m.point));
  t.to_move_ = to_move_;
  t.resigned_ = resigned_;
  return t;
}

std::string State::action_to_string(Action a) const {
  if (a == pass_action()) return "pass";
  std::string s(1, kColumns[a % size()]);
  s += std::to_string(size() - a / size());
  return s;
}

std::optional<Action> State::parse_action(std::string_view text) const {
  std::string t;
  for (char ch : text) t += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (t == "pass") return pass_action();
  if (t.size() < 2 || t.size() > 3) return std::nullopt;
  const char letter = t[0];
  if (letter < 'a' || letter > 't' || letter == 'i') return std::nullopt;
  const int col = letter - 'a' - (letter > 'i' ? 1 : 0);
  int number = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i] < '0' || t[i] > '9') return std::nullopt;
    number = number * 10 + (t[i] - '0');
  }
  if (t[1] == '0' || col >= size() || number < 1 || number > size()) return std::nullopt;
  return (size() - number) * size() + col;
}

std::string State::to_string() const {
  std::string s = board_.to_string();
  s += (to_move_ == kBlack ? "Black" : "White");
  s += " to move, move " + std::to_string(ply_ + 1) + ", komi " + std::to_string(rules_.komi);
  s.erase(s.find_last_not_of('0') + 1);
  if (s.back() == '.') s.pop_back();
  s += ", captures B " + std::to_string(board_.captures(kBlack)) + " W " +
       std::to_string(board_.captures(kWhite)) + "\n";
  return s;
}

bool State::operator==(const State& other) const {
  return board_ == other.board_ && rules_ == other.rules_ && features_ == other.features_ &&
         to_move_ == other.to_move_ && resigned_ == other.resigned_ && ply_ == other.ply_ &&
         passes_ == other.passes_ && positions_ == other.positions_;
}

std::optional<std::vector<Point>> fixed_handicap(const Board& board, int count) {
  const int n = board.size();
  if (n < 7 || count < 2 || count > 9) return std::nullopt;
  const int max = (n % 2 == 1 && n >= 9) ? 9 : 4;
  if (count > max) return std::nullopt;
  const int d = n >= 13 ? 3 : 2;
  const int lo = d, hi = n - 1 - d, mid = n / 2;
  // (column, row from the top)
  std::vector<std::pair<int, int>> spots = {{lo, hi}, {hi, lo}};
  if (count >= 3) spots.push_back({lo, lo});
  if (count >= 4) spots.push_back({hi, hi});
  if (count >= 6) spots.insert(spots.end(), {{lo, mid}, {hi, mid}});
  if (count >= 8) spots.insert(spots.end(), {{mid, lo}, {mid, hi}});
  if (count % 2 == 1 && count >= 5) spots.push_back({mid, mid});
  std::sort(spots.begin(), spots.end(), [](auto a, auto b) {
    return a.second != b.second ? a.second < b.second : a.first < b.first;
  });
  std::vector<Point> points;
  for (auto [col, row] : spots) points.push_back(board.point(row, col));
  return points;
}

}  // namespace arbor::go
