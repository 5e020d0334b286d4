#include "games/tictactoe.h"

#include "core/check.h"
#include "games/symmetry.h"
#include "games/zobrist.h"

namespace arbor::tictactoe {

namespace {
constexpr std::uint64_t kSalt = 0x7474'7400;
constexpr std::uint64_t kSideKey = zobrist_key(kSalt, 99);
constexpr std::uint64_t cell_key(int cell, int player) {
  return zobrist_key(kSalt, static_cast<std::uint64_t>(cell * 2 + player));
}
constexpr int kLines[8][3] = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}, {0, 3, 6},
                              {1, 4, 7}, {2, 5, 8}, {0, 4, 8}, {2, 4, 6}};
}  // namespace

void State::legal_actions(ActionList& out) const {
  out.clear();
  if (is_terminal()) return;
  for (int i = 0; i < kCells; ++i)
    if (cells_[i] == 0) out.push_back(i);
}

bool State::is_legal(Action a) const {
  return !is_terminal() && a >= 0 && a < kCells && cells_[a] == 0;
}

void State::apply(Action a) {
  ARBOR_CHECK(is_legal(a));
  cells_[a] = static_cast<std::int8_t>(to_move_ + 1);
  hash_ ^= cell_key(a, to_move_) ^ kSideKey;
  ++moves_;
  for (const auto& line : kLines) {
    if (cells_[line[0]] != 0 && cells_[line[0]] == cells_[line[1]] &&
        cells_[line[1]] == cells_[line[2]])
      winner_ = cells_[line[0]] - 1;
  }
  to_move_ = 1 - to_move_;
}

Returns State::returns() const {
  if (winner_ >= 0) return win_for(winner_);
  return kDraw;
}

std::uint64_t State::compute_hash() const {
  std::uint64_t h = 0;
  for (int i = 0; i < kCells; ++i)
    if (cells_[i] != 0) h ^= cell_key(i, cells_[i] - 1);
  if (to_move_ == 1) h ^= kSideKey;
  return h;
}

void State::encode(std::span<float> planes) const {
  ARBOR_CHECK_EQ(static_cast<int>(planes.size()), plane_shape().size());
  for (int i = 0; i < kCells; ++i) {
    planes[i] = cells_[i] == to_move_ + 1 ? 1.0f : 0.0f;
    planes[kCells + i] = cells_[i] == 2 - to_move_ ? 1.0f : 0.0f;
    planes[2 * kCells + i] = to_move_ == 0 ? 1.0f : 0.0f;
  }
}

Action State::symmetry_action(int sym, Action a) const {
  auto [r, c] = dihedral_point(sym, a / 3, a % 3, 3);
  return r * 3 + c;
}

State State::transformed(int sym) const {
  State t = *this;
  for (int i = 0; i < kCells; ++i) t.cells_[symmetry_action(sym, i)] = cells_[i];
  t.hash_ = t.compute_hash();
  return t;
}

std::string State::action_to_string(Action a) const {
  // Columns a..c, rows 1..3 from the top, like a small Go board.
  return std::string{static_cast<char>('a' + a % 3), static_cast<char>('1' + a / 3)};
}

std::optional<Action> State::parse_action(std::string_view text) const {
  if (text.size() == 1 && text[0] >= '1' && text[0] <= '9') return text[0] - '1';
  if (text.size() != 2) return std::nullopt;
  const int col = text[0] >= 'A' && text[0] <= 'C' ? text[0] - 'A' : text[0] - 'a';
  const int row = text[1] - '1';
  if (col < 0 || col > 2 || row < 0 || row > 2) return std::nullopt;
  return row * 3 + col;
}

std::string State::to_string() const {
  std::string s = "   a b c\n";
  for (int r = 0; r < 3; ++r) {
    s += ' ';
    s += static_cast<char>('1' + r);
    for (int c = 0; c < 3; ++c) {
      s += ' ';
      s += ".XO"[cells_[r * 3 + c]];
    }
    s += '\n';
  }
  return s;
}

}  // namespace arbor::tictactoe
