#include "games/gomoku/state.h"

#include <algorithm>
#include <sstream>

#include "core/check.h"
#include "games/symmetry.h"
#include "games/zobrist.h"

namespace arbor::gomoku {
namespace {

constexpr int kDx[4] = {1, 0, 1, 1};  // across, down, diagonal, anti-diagonal
constexpr int kDy[4] = {0, 1, 1, -1};
constexpr std::uint64_t kStoneSalt = 0x60b0c0;
constexpr std::uint64_t kWhiteToMoveKey = 0x9a3f1c57e2d48b61ULL;

std::uint64_t stone_key(int cell, int colour) {
  return zobrist_key(kStoneSalt,
                     static_cast<std::uint64_t>(cell) * 2 + static_cast<std::uint64_t>(colour - 1));
}

// One line through a cell as seen by one player: own stones, empty cells,
// and everything else (the opponent's stones, off the board) as walls.
constexpr int kReach = 9;
constexpr int kLine = 2 * kReach + 1;
enum : std::int8_t { kEmpty = 0, kOwn = 1, kWall = 2 };

bool five_in_line(const std::array<std::int8_t, kLine>& line, int i, bool exact) {
  int n = 1;
  for (int j = i - 1; j >= 0 && line[static_cast<std::size_t>(j)] == kOwn; --j) ++n;
  for (int j = i + 1; j < kLine && line[static_cast<std::size_t>(j)] == kOwn; ++j) ++n;
  return exact ? n == 5 : n >= 5;
}

// Empty cells of the line where an own stone would make five.
int five_points_in_line(const std::array<std::int8_t, kLine>& line, bool exact) {
  int count = 0;
  for (int i = kReach - 4; i <= kReach + 4; ++i)
    if (line[static_cast<std::size_t>(i)] == kEmpty && five_in_line(line, i, exact)) ++count;
  return count;
}

Threat line_threat(std::array<std::int8_t, kLine> line, bool exact) {
  if (five_in_line(line, kReach, exact)) return Threat::kFive;
  line[kReach] = kOwn;
  const int fours = five_points_in_line(line, exact);
  if (fours >= 2) return Threat::kOpenFour;
  if (fours == 1) return Threat::kFour;
  // A three: one more stone on the line makes an open four.
  for (int i = kReach - 4; i <= kReach + 4; ++i) {
    if (line[static_cast<std::size_t>(i)] != kEmpty) continue;
    line[static_cast<std::size_t>(i)] = kOwn;
    const bool open_four = !five_in_line(line, i, exact) && five_points_in_line(line, exact) >= 2;
    line[static_cast<std::size_t>(i)] = kEmpty;
    if (open_four) return Threat::kOpenThree;
  }
  return Threat::kNone;
}

}  // namespace

std::string Rules::validate() const {
  if (width < kMinSize || width > kMaxSize || height < kMinSize || height > kMaxSize)
    return "board " + std::to_string(width) + "x" + std::to_string(height) + " is outside " +
           std::to_string(kMinSize) + ".." + std::to_string(kMaxSize);
  if (max_moves < 0) return "max_moves must be >= 0";
  return {};
}

void CellSet::insert(int c) {
  if (contains(c)) return;
  pos_[static_cast<std::size_t>(c)] = static_cast<std::int16_t>(size_);
  cells_[static_cast<std::size_t>(size_++)] = static_cast<std::int16_t>(c);
}

void CellSet::erase(int c) {
  const int p = pos_[static_cast<std::size_t>(c)];
  if (p < 0) return;
  const int last = cells_[static_cast<std::size_t>(--size_)];
  cells_[static_cast<std::size_t>(p)] = static_cast<std::int16_t>(last);
  pos_[static_cast<std::size_t>(last)] = static_cast<std::int16_t>(p);
  pos_[static_cast<std::size_t>(c)] = -1;
}

State::State(const Rules& rules) : rules_(rules) {
  const std::string problem = rules.validate();
  ARBOR_CHECK(problem.empty());
  lines_ = &line_table(rules.exact_five);
  // The edge blocks lines as a stone would: off-board neighbours are walls.
  const int w = rules.width, h = rules.height;
  for (int c = 0; c < w * h; ++c) {
    const int x = c % w, y = c / w;
    for (int d = 0; d < 4; ++d) {
      std::uint16_t key = 0;
      for (int off = -5; off <= 5; ++off) {
        if (off == 0) continue;
        const int nx = x + off * kDx[d], ny = y + off * kDy[d];
        if (nx < 0 || nx >= w || ny < 0 || ny >= h)
          key = static_cast<std::uint16_t>(key + kLineBlocked * line_place(off));
      }
      for (int p = 0; p < 2; ++p)
        line_keys_[static_cast<std::size_t>(p)][static_cast<std::size_t>(c)]
                  [static_cast<std::size_t>(d)] = key;
    }
  }
  hash_ = compute_hash();
}

bool State::is_terminal() const {
  const int n = stones();
  return winner_ >= 0 || n == num_actions() || (rules_.max_moves > 0 && n >= rules_.max_moves);
}

Returns State::returns() const { return winner_ >= 0 ? win_for(winner_) : kDraw; }

void State::legal_actions(ActionList& out) const {
  out.clear();
  if (is_terminal()) return;
  for (int c = 0; c < num_actions(); ++c)
    if (cells_[static_cast<std::size_t>(c)] == 0) out.push_back(c);
}

bool State::is_legal(Action a) const {
  return !is_terminal() && a >= 0 && a < num_actions() && cells_[static_cast<std::size_t>(a)] == 0;
}

namespace {

void count_shape(CellThreats& t, LineShape shape) {
  switch (shape) {
    case LineShape::kFive:
      ++t.fives;
      break;
    case LineShape::kOpenFour:
      ++t.open_fours;
      ++t.fours;
      break;
    case LineShape::kFour:
      ++t.fours;
      break;
    case LineShape::kOpenThree:
      ++t.open_threes;
      break;
    case LineShape::kThree:
      ++t.threes;
      break;
    case LineShape::kNone:
      break;
  }
}

void set_member(CellSet& set, int cell, bool in) {
  if (in) {
    set.insert(cell);
  } else {
    set.erase(cell);
  }
}

}  // namespace

CellThreats State::threats_at(Action cell, int player) const {
  CellThreats t;
  if (cells_[static_cast<std::size_t>(cell)] != 0) return t;
  const auto& keys = line_keys_[static_cast<std::size_t>(player)][static_cast<std::size_t>(cell)];
  for (int d = 0; d < 4; ++d) {
    const LineInfo info = (*lines_)[keys[static_cast<std::size_t>(d)]];
    t.room = static_cast<std::uint8_t>(t.room + info.room);
    count_shape(t, info.shape);
  }
  return t;
}

void State::refresh_sets(int cell) {
  for (int p = 0; p < 2; ++p) {
    CellThreats t;
    for (LineShape shape : shapes_[static_cast<std::size_t>(p)][static_cast<std::size_t>(cell)])
      count_shape(t, shape);
    const auto q = static_cast<std::size_t>(p);
    set_member(fives_[q], cell, t.fives > 0);
    set_member(fours_[q], cell, t.fours > 0);
    set_member(wins_[q], cell, t.wins());
    set_member(threes_[q], cell, t.open_threes > 0);
  }
}

void State::apply(Action a) {
  ARBOR_CHECK(is_legal(a));
  const int colour = to_move_ + 1;
  const int w = rules_.width, h = rules_.height;
  const int x = a % w, y = a / w;
  cells_[static_cast<std::size_t>(a)] = static_cast<std::int8_t>(colour);
  hash_ ^= stone_key(a, colour) ^ kWhiteToMoveKey;
  history_.push_back(static_cast<std::int16_t>(a));
  for (LineShape shape : shapes_[static_cast<std::size_t>(to_move_)][static_cast<std::size_t>(a)])
    if (shape == LineShape::kFive) winner_ = to_move_;
  candidates_.erase(a);
  for (int p = 0; p < 2; ++p) {
    const auto q = static_cast<std::size_t>(p);
    fives_[q].erase(a);
    fours_[q].erase(a);
    wins_[q].erase(a);
    threes_[q].erase(a);
  }
  // The new stone is one digit of the line key of every cell within five
  // of it on its four lines; each such cell lies on one of those lines only.
  const auto me = static_cast<std::size_t>(to_move_), them = static_cast<std::size_t>(1 - to_move_);
  for (int d = 0; d < 4; ++d) {
    const auto dir = static_cast<std::size_t>(d);
    for (int off = -5; off <= 5; ++off) {
      if (off == 0) continue;
      const int nx = x - off * kDx[d], ny = y - off * kDy[d];  // the stone is `off` from (nx, ny)
      if (nx < 0 || nx >= w || ny < 0 || ny >= h) continue;
      const auto n = static_cast<std::size_t>(ny * w + nx);
      auto& own = line_keys_[me][n][dir];
      auto& other = line_keys_[them][n][dir];
      own = static_cast<std::uint16_t>(own + kLineOwn * line_place(off));
      other = static_cast<std::uint16_t>(other + kLineBlocked * line_place(off));
      if (cells_[n] != 0) continue;
      const LineShape own_shape = (*lines_)[own].shape, other_shape = (*lines_)[other].shape;
      if (own_shape == shapes_[me][n][dir] && other_shape == shapes_[them][n][dir]) continue;
      shapes_[me][n][dir] = own_shape;
      shapes_[them][n][dir] = other_shape;
      refresh_sets(static_cast<int>(n));
    }
  }
  for (int ny = std::max(0, y - 2); ny <= std::min(h - 1, y + 2); ++ny)
    for (int nx = std::max(0, x - 2); nx <= std::min(w - 1, x + 2); ++nx) {
      const int c = ny * w + nx;
      if (cells_[static_cast<std::size_t>(c)] == 0) candidates_.insert(c);
    }
  to_move_ = 1 - to_move_;
}

std::uint64_t State::compute_hash() const {
  std::uint64_t h =
      zobrist_key(kStoneSalt, static_cast<std::uint64_t>(rules_.width * 64 + rules_.height));
  for (int c = 0; c < num_actions(); ++c)
    if (cells_[static_cast<std::size_t>(c)] != 0)
      h ^= stone_key(c, cells_[static_cast<std::size_t>(c)]);
  if (to_move_ == 1) h ^= kWhiteToMoveKey;
  return h;
}

void State::encode_as(int planes, std::span<float> out) const {
  ARBOR_CHECK(encodes(planes));
  const int n = num_actions();
  ARBOR_CHECK_EQ(out.size(), static_cast<std::size_t>(planes * n));
  std::fill(out.begin(), out.end(), 0.0f);
  const auto at = [&](int plane, int c) -> float& {
    return out[static_cast<std::size_t>(plane * n + c)];
  };
  for (int c = 0; c < n; ++c) {
    const int v = cells_[static_cast<std::size_t>(c)];
    if (v == to_move_ + 1) at(0, c) = 1.0f;
    if (v == 2 - to_move_) at(1, c) = 1.0f;
  }
  if (!history_.empty()) at(2, history_.back()) = 1.0f;
  if (to_move_ == 0) std::fill(out.begin() + 3 * n, out.begin() + 4 * n, 1.0f);
  if (planes == kPlanes) return;
  for (int side = 0; side < 2; ++side) {
    const auto player = static_cast<std::size_t>(side == 0 ? to_move_ : 1 - to_move_);
    const int first = kPlanes + 4 * side;
    const CellSet* sets[4] = {&fives_[player], &fours_[player], &wins_[player], &threes_[player]};
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < sets[k]->size(); ++i) at(first + k, (*sets[k])[i]) = 1.0f;
  }
}

int State::feature_planes(std::string_view name) {
  if (name == "stones") return kPlanes;
  if (name == "threats") return kPlanesWithThreats;
  return 0;
}

Action State::symmetry_action(int sym, Action a) const {
  if (num_symmetries() == 1) return a;
  const int n = rules_.width;
  const auto [r, c] = dihedral_point(sym, a / n, a % n, n);
  return r * n + c;
}

State State::transformed(int sym) const {
  State t(rules_);
  for (std::int16_t m : history_) t.apply(symmetry_action(sym, m));
  return t;
}

void State::candidate_actions(ActionList& out) const {
  out.clear();
  if (is_terminal()) return;
  if (history_.empty()) {
    out.push_back((rules_.height / 2) * rules_.width + rules_.width / 2);
    return;
  }
  for (int i = 0; i < candidates_.size(); ++i) out.push_back(candidates_[i]);
  std::sort(out.begin(), out.end());
}

void State::move_priors(const ActionList& actions, std::span<float> priors) const {
  ARBOR_CHECK_EQ(priors.size(), actions.size());
  const int me = to_move_, them = 1 - to_move_;
  float total = 0.0f;
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const CellThreats mine = threats_at(actions[i], me), theirs = threats_at(actions[i], them);
    // Weights by hand: making a threat counts a little more than stopping one.
    float score =
        1.0f + 0.3f * static_cast<float>(mine.room) + 0.2f * static_cast<float>(theirs.room);
    score += 8.0f * static_cast<float>(mine.fours) + 6.0f * static_cast<float>(mine.open_threes) +
             2.0f * static_cast<float>(mine.threes);
    score += 4.0f * static_cast<float>(theirs.fours) +
             5.0f * static_cast<float>(theirs.open_threes) +
             1.5f * static_cast<float>(theirs.threes);
    if (mine.fours + mine.open_threes >= 2) score += 20.0f;  // a four-three or a double three
    if (theirs.fours + theirs.open_threes >= 2) score += 12.0f;
    priors[i] = score;
    total += score;
  }
  for (float& p : priors) p /= total;
}

void State::search_actions(ActionList& out) const {
  out.clear();
  if (is_terminal()) return;
  const auto me = static_cast<std::size_t>(to_move_), them = static_cast<std::size_t>(1 - to_move_);
  for (const CellSet* forced : {&fives_[me], &fives_[them], &wins_[me]}) {
    if (forced->empty()) continue;
    for (int i = 0; i < forced->size(); ++i) out.push_back((*forced)[i]);
    std::sort(out.begin(), out.end());
    return;
  }
  if (!wins_[them].empty()) {
    threat_defences(out);
    return;
  }
  candidate_actions(out);
}

void State::threat_defences(ActionList& out) const {
  out.clear();
  const int w = rules_.width, h = rules_.height;
  const int them = 1 - to_move_;
  const CellSet& threats = wins_[static_cast<std::size_t>(them)];
  // Whether a stone of the mover on `m` leaves `cell` no longer a winning
  // cell of the opponent: only the line through both changes.
  const auto still_wins = [&](int cell, int m) {
    if (cell == m) return false;
    const int cx = cell % w, cy = cell / w, mx = m % w, my = m / w;
    CellThreats t;
    const auto& keys = line_keys_[static_cast<std::size_t>(them)][static_cast<std::size_t>(cell)];
    for (int d = 0; d < 4; ++d) {
      std::uint16_t key = keys[static_cast<std::size_t>(d)];
      for (int off = -5; off <= 5; ++off)
        if (off != 0 && cx + off * kDx[d] == mx && cy + off * kDy[d] == my)
          key = static_cast<std::uint16_t>(key + kLineBlocked * line_place(off));
      count_shape(t, (*lines_)[key].shape);
    }
    return t.fives > 0 || t.wins();
  };
  // A defence lies on a line of some threat, within five of it.
  std::array<bool, kMaxCells> seen{};
  const auto consider = [&](int m) {
    if (seen[static_cast<std::size_t>(m)]) return;
    seen[static_cast<std::size_t>(m)] = true;
    if (cells_[static_cast<std::size_t>(m)] != 0) return;
    bool defends = fours_[static_cast<std::size_t>(to_move_)].contains(m);
    if (!defends) {
      defends = true;
      for (int i = 0; i < threats.size() && defends; ++i)
        if (still_wins(threats[i], m)) defends = false;
    }
    if (defends) out.push_back(m);
  };
  for (int i = 0; i < threats.size(); ++i) {
    const int t = threats[i], tx = t % w, ty = t / w;
    consider(t);
    for (int d = 0; d < 4; ++d)
      for (int off = -5; off <= 5; ++off) {
        const int nx = tx + off * kDx[d], ny = ty + off * kDy[d];
        if (off != 0 && nx >= 0 && nx < w && ny >= 0 && ny < h) consider(ny * w + nx);
      }
  }
  // The mover's fours anywhere on the board also hold the threat off.
  const CellSet& mine = fours_[static_cast<std::size_t>(to_move_)];
  for (int i = 0; i < mine.size(); ++i) consider(mine[i]);
  // No defence (two threats no stone stops): every move loses, and taking
  // one of the threat cells is the one that makes the opponent show it.
  if (out.empty())
    for (int i = 0; i < threats.size(); ++i) out.push_back(threats[i]);
  std::sort(out.begin(), out.end());
}

Returns State::playout(Rng& rng) {
  const auto pick = [&rng](const CellSet& set) {
    return set[static_cast<int>(rng.uniform(static_cast<std::uint32_t>(set.size())))];
  };
  while (!is_terminal()) {
    const auto me = static_cast<std::size_t>(to_move_),
               them = static_cast<std::size_t>(1 - to_move_);
    Action a = kNoAction;
    if (!fives_[me].empty()) {
      a = fives_[me][0];
    } else if (!fives_[them].empty()) {
      a = pick(fives_[them]);
    } else if (!wins_[me].empty()) {
      a = pick(wins_[me]);
    } else if (!wins_[them].empty()) {
      // Taking the opponent's winning cell is the usual defence, not the only one.
      a = pick(wins_[them]);
    } else {
      // Mostly the moves a player would look at first: its own fours and
      // open threes, and the opponent's open threes to stop.
      switch (rng.uniform(4)) {
        case 0:
          if (!fours_[me].empty()) a = pick(fours_[me]);
          break;
        case 1:
          if (!threes_[me].empty()) a = pick(threes_[me]);
          break;
        case 2:
          if (!threes_[them].empty()) a = pick(threes_[them]);
          break;
        default:
          break;
      }
      if (a == kNoAction)
        a = candidates_.empty()
                ? (rules_.height / 2) * rules_.width + rules_.width / 2  // the empty board
                : pick(candidates_);
    }
    apply(a);
  }
  return returns();
}

Threat State::threat_at(Action cell, int player) const {
  if (cells_[static_cast<std::size_t>(cell)] != 0) return Threat::kNone;
  const int x = cell % rules_.width, y = cell / rules_.width;
  Threat best = Threat::kNone;
  for (int d = 0; d < 4; ++d) {
    std::array<std::int8_t, kLine> line{};
    for (int k = -kReach; k <= kReach; ++k) {
      const int cx = x + k * kDx[d], cy = y + k * kDy[d];
      std::int8_t v = kWall;
      if (cx >= 0 && cx < rules_.width && cy >= 0 && cy < rules_.height) {
        const int s = cells_[static_cast<std::size_t>(cy * rules_.width + cx)];
        v = s == 0 ? kEmpty : s == player + 1 ? kOwn : kWall;
      }
      line[static_cast<std::size_t>(k + kReach)] = v;
    }
    best = std::max(best, line_threat(line, rules_.exact_five));
  }
  return best;
}

std::string State::action_to_string(Action a) const {
  const int x = a % rules_.width, y = a / rules_.width;
  return std::string(1, static_cast<char>('a' + x)) + std::to_string(rules_.height - y);
}

std::optional<Action> State::parse_action(std::string_view text) const {
  if (text.size() < 2 || text.size() > 3) return std::nullopt;
  const char col = static_cast<char>(text[0] | 0x20);  // either case
  const int x = col - 'a';
  int row = 0;
  for (char ch : text.substr(1)) {
    if (ch < '0' || ch > '9') return std::nullopt;
    row = row * 10 + (ch - '0');
  }
  if (x < 0 || x >= rules_.width || row < 1 || row > rules_.height) return std::nullopt;
  return (rules_.height - row) * rules_.width + x;
}

std::string State::to_string() const {
  std::ostringstream os;
  os << "   ";
  for (int x = 0; x < rules_.width; ++x) os << ' ' << static_cast<char>('a' + x);
  os << '\n';
  const Action last = last_move();
  for (int y = 0; y < rules_.height; ++y) {
    const int row = rules_.height - y;
    os << (row < 10 ? "  " : " ") << row;
    for (int x = 0; x < rules_.width; ++x) {
      const int c = y * rules_.width + x;
      const int v = cells_[static_cast<std::size_t>(c)];
      os << (c == last ? '(' : ' ') << (v == 1 ? 'X' : v == 2 ? 'O' : '.');
    }
    os << '\n';
  }
  return os.str();
}

}  // namespace arbor::gomoku
