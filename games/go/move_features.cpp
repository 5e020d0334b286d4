#include "games/go/move_features.h"

#include <cstdlib>
#include <vector>

namespace arbor::go {
namespace mf = move_feature;

namespace {

// The ring N, NE, E, SE, S, SW, W, NW: a quarter turn moves every entry two
// places on, the mirror through the vertical axis maps place i to 8 - i.
std::vector<std::uint16_t> make_canonical_table() {
  std::vector<std::uint16_t> table(mf::kPatterns);
  for (int code = 0; code < mf::kPatterns; ++code) {
    int digits[8];
    for (int i = 0; i < 8; ++i) digits[i] = (code >> (2 * i)) & 3;
    int best = code;
    for (int mirror = 0; mirror < 2; ++mirror) {
      for (int turn = 0; turn < 4; ++turn) {
        int moved = 0;
        for (int i = 0; i < 8; ++i) {
          const int from = mirror ? (8 - i) % 8 : i;
          moved |= digits[(from + 2 * turn) % 8] << (2 * i);
        }
        best = std::min(best, moved);
      }
    }
    table[static_cast<std::size_t>(code)] = static_cast<std::uint16_t>(best);
  }
  return table;
}

}  // namespace

int MoveFeatures::canonical_pattern(int code) {
  static const std::vector<std::uint16_t> table = make_canonical_table();
  return table[static_cast<std::size_t>(code)];
}

namespace {
// The distinct chains beside p, by their heads; returns how many.
int chains_beside(const Board& b, Point p, Point (&heads)[4]) {
  const int s = b.stride();
  int n = 0;
  for (const int d : {-s, -1, 1, s}) {
    const auto q = static_cast<Point>(p + d);
    const Color c = b.at(q);
    if (c != kBlack && c != kWhite) continue;
    const Point h = b.chain_head(q);
    bool again = false;
    for (int i = 0; i < n; ++i) again = again || heads[i] == h;
    if (!again) heads[n++] = h;
  }
  return n;
}
}  // namespace

void MoveFeatures::prepare(const Board& board, Color to_move, Point last_move) {
  board_ = &board;
  me_ = to_move;
  last_ = last_move;
  // Each empty point is one liberty of each distinct chain beside it.
  Point heads[4];
  for (const Point e : board.empties())
    for (int i = 0, n = chains_beside(board, e, heads); i < n; ++i)
      libs_[static_cast<std::size_t>(heads[i])] = 0;
  for (const Point e : board.empties())
    for (int i = 0, n = chains_beside(board, e, heads); i < n; ++i)
      ++libs_[static_cast<std::size_t>(heads[i])];
}

int MoveFeatures::pattern_code(Point p) const {
  const int s = board_->stride();
  const int ring[8] = {-s, -s + 1, 1, s + 1, s, s - 1, -1, -s - 1};
  int code = 0;
  for (int i = 0; i < 8; ++i) {
    const Color c = board_->at(static_cast<Point>(p + ring[i]));
    const int digit = c == kEmpty ? 0 : c == me_ ? 1 : c == kWall ? 3 : 2;
    code |= digit << (2 * i);
  }
  return code;
}

int MoveFeatures::features(Point p, std::array<int, mf::kMaxActive>& out) const {
  int n = 0;
  out[static_cast<std::size_t>(n++)] = canonical_pattern(pattern_code(p));
  const Board& b = *board_;
  const int s = b.stride();
  int empty_neighbours = 0, captured = 0, liberties_after = 0;
  bool own_in_atari = false, atari = false;
  for (const int d : {-s, -1, 1, s}) empty_neighbours += b.at(static_cast<Point>(p + d)) == kEmpty;
  Point heads[4];
  for (int i = 0, chains = chains_beside(b, p, heads); i < chains; ++i) {
    const Point h = heads[i];
    const int libs = libs_[static_cast<std::size_t>(h)];
    if (b.at(h) == me_) {
      own_in_atari = own_in_atari || libs == 1;
      liberties_after += libs - 1;  // p itself was one of them
    } else if (libs == 1) {
      captured += b.chain_size(h);
    } else if (libs == 2) {
      atari = true;
    }
  }
  liberties_after += empty_neighbours + (captured > 0 ? 1 : 0);
  if (captured > 0)
    out[static_cast<std::size_t>(n++)] = captured == 1   ? mf::kCaptureOne
                                         : captured <= 3 ? mf::kCaptureFew
                                                         : mf::kCaptureMany;
  if (own_in_atari && liberties_after >= 2) out[static_cast<std::size_t>(n++)] = mf::kEscapeAtari;
  if (liberties_after <= 1 && captured == 0) out[static_cast<std::size_t>(n++)] = mf::kSelfAtari;
  if (atari) out[static_cast<std::size_t>(n++)] = mf::kAtari;
  if (last_ != kNoPoint) {
    const int dr = std::abs(b.row(p) - b.row(last_)), dc = std::abs(b.col(p) - b.col(last_));
    const int manhattan = dr + dc;
    const int bucket = (dr <= 1 && dc <= 1) ? 0 : manhattan <= 4 ? manhattan - 1 : 4;
    out[static_cast<std::size_t>(n++)] = mf::kNearLast + bucket;
  }
  return n;
}

}  // namespace arbor::go
