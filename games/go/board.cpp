#include "games/go/board.h"

#include <bitset>

#include "core/check.h"
#include "games/zobrist.h"

namespace arbor::go {

namespace {

constexpr std::uint64_t kSalt = 0x676f'0000;

struct StoneKeys {
  std::array<std::uint64_t, 2 * kMaxPoints> keys{};
  constexpr StoneKeys() {
    for (std::size_t i = 0; i < keys.size(); ++i) keys[i] = zobrist_key(kSalt, i);
  }
};
constexpr StoneKeys kStoneKeys;

constexpr bool is_stone(std::int8_t c) { return c == kBlack || c == kWhite; }

}  // namespace

std::uint64_t Board::stone_key(Point p, Color c) {
  return kStoneKeys.keys[static_cast<std::size_t>(2 * p + (c - 1))];
}

Board::Board(int size) : size_(size), stride_(size + 1) {
  ARBOR_CHECK(size >= kMinSize && size <= kMaxSize);
  color_.fill(kWall);
  head_.fill(kNoPoint);
  next_.fill(kNoPoint);
  libs_.fill(0);
  stones_.fill(0);
  empty_index_.fill(-1);
  for (int r = 0; r < size_; ++r)
    for (int c = 0; c < size_; ++c) {
      const Point p = point(r, c);
      color_[p] = kEmpty;
      add_empty(p);
    }
}

void Board::add_empty(Point p) {
  empty_index_[p] = static_cast<std::int16_t>(empties_.size());
  empties_.push_back(p);
}

void Board::remove_empty(Point p) {
  const std::int16_t i = empty_index_[p];
  const Point last = empties_.back();
  empties_[static_cast<std::size_t>(i)] = last;
  empty_index_[last] = i;
  empties_.pop_back();
  empty_index_[p] = -1;
}

bool Board::is_legal_crowded(Point p, Color c, bool allow_suicide) const {
  bool legal = false;
  for_each_neighbor(p, [&](Point q) {
    if (legal) return;
    const std::int8_t qc = color_[q];
    if (!is_stone(qc)) return;
    // Pseudo-liberties of q's chain that are adjacencies to p itself.
    const Point h = head_[q];
    int at_p = 0;
    for_each_neighbor(p, [&](Point r) { at_p += is_stone(color_[r]) && head_[r] == h; });
    if (qc == c) {
      legal = libs_[h] > at_p;  // the chain keeps a liberty elsewhere
    } else {
      legal = libs_[h] == at_p;  // the move captures it
    }
  });
  return legal || allow_suicide;
}

void Board::merge(Point a, Point b) {
  Point ha = head_[a], hb = head_[b];
  if (ha == hb) return;
  if (stones_[ha] < stones_[hb]) std::swap(ha, hb);
  Point s = hb;
  do {
    head_[s] = ha;
    s = next_[s];
  } while (s != hb);
  std::swap(next_[ha], next_[hb]);
  stones_[ha] = static_cast<std::int16_t>(stones_[ha] + stones_[hb]);
  libs_[ha] = static_cast<std::int16_t>(libs_[ha] + libs_[hb]);
}

void Board::remove_chain(Point p) {
  const Point h = head_[p];
  const Color c = static_cast<Color>(color_[h]);
  Point s = h;
  do {
    color_[s] = kEmpty;
    hash_ ^= stone_key(s, c);
    add_empty(s);
    s = next_[s];
  } while (s != h);
  captures_[opponent(c)] += stones_[h];
  s = h;
  do {
    for_each_neighbor(s, [&](Point q) {
      if (is_stone(color_[q])) ++libs_[head_[q]];
    });
    s = next_[s];
  } while (s != h);
}

void Board::play(Point p, Color c) {
  ARBOR_DCHECK(is_legal(p, c, true));
  const Color opp = opponent(c);
  remove_empty(p);
  color_[p] = c;
  hash_ ^= stone_key(p, c);
  head_[p] = p;
  next_[p] = p;
  stones_[p] = 1;
  libs_[p] = 0;
  for_each_neighbor(p, [&](Point q) {
    if (color_[q] == kEmpty) {
      ++libs_[p];
    } else if (is_stone(color_[q])) {
      --libs_[head_[q]];
    }
  });
  for_each_neighbor(p, [&](Point q) {
    if (color_[q] == c) merge(p, q);
  });
  int captured = 0;
  Point captured_at = kNoPoint;
  for_each_neighbor(p, [&](Point q) {
    if (color_[q] == opp && libs_[head_[q]] == 0) {
      captured += stones_[head_[q]];
      captured_at = q;
      remove_chain(q);
    }
  });
  if (libs_[head_[p]] == 0) remove_chain(p);  // suicide, where the rules allow it
  if (captured == 1 && color_[p] == c && stones_[head_[p]] == 1 && libs_[head_[p]] == 1) {
    ko_point_ = captured_at;
    ko_color_ = opp;
  } else {
    ko_point_ = kNoPoint;
  }
}

std::uint64_t Board::hash_after(Point p, Color c) const {
  std::uint64_t h = hash_ ^ stone_key(p, c);
  std::array<Point, 4> seen{};
  int n_seen = 0;
  bool captures = false;
  bool keeps_liberty = false;
  for_each_neighbor(p, [&](Point q) {
    const std::int8_t qc = color_[q];
    if (qc == kEmpty) keeps_liberty = true;
    if (!is_stone(qc)) return;
    const Point hq = head_[q];
    for (int i = 0; i < n_seen; ++i)
      if (seen[static_cast<std::size_t>(i)] == hq) return;
    seen[static_cast<std::size_t>(n_seen++)] = hq;
    int at_p = 0;
    for_each_neighbor(p, [&](Point r) { at_p += is_stone(color_[r]) && head_[r] == hq; });
    if (qc == c) {
      keeps_liberty = keeps_liberty || libs_[hq] > at_p;
    } else if (libs_[hq] == at_p) {
      captures = true;
      Point s = hq;
      do {
        h ^= stone_key(s, opponent(c));
        s = next_[s];
      } while (s != hq);
    }
  });
  if (!captures && !keeps_liberty) {
    // Suicide: the new stone and every friendly chain it joined disappear.
    h ^= stone_key(p, c);
    for (int i = 0; i < n_seen; ++i) {
      const Point hq = seen[static_cast<std::size_t>(i)];
      if (color_[hq] != c) continue;
      Point s = hq;
      do {
        h ^= stone_key(s, c);
        s = next_[s];
      } while (s != hq);
    }
  }
  return h;
}

void Board::set_stone(Point p, Color c) {
  ARBOR_CHECK(on_board(p));
  ARBOR_CHECK(c == kEmpty || c == kBlack || c == kWhite);
  color_[p] = c;
  ko_point_ = kNoPoint;
  rebuild();
}

void Board::rebuild() {
  hash_ = 0;
  empties_.clear();
  empty_index_.fill(-1);
  std::bitset<kMaxPoints> done;
  for (int r = 0; r < size_; ++r)
    for (int c = 0; c < size_; ++c) {
      const Point p = point(r, c);
      if (color_[p] == kEmpty) {
        add_empty(p);
        continue;
      }
      hash_ ^= stone_key(p, static_cast<Color>(color_[p]));
      if (done[static_cast<std::size_t>(p)]) continue;
      // Flood the chain from p, linking it into one circular list.
      FixedVector<Point, kMaxSize * kMaxSize> stack, chain;
      stack.push_back(p);
      done.set(static_cast<std::size_t>(p));
      while (!stack.empty()) {
        const Point s = stack.back();
        stack.pop_back();
        chain.push_back(s);
        for_each_neighbor(s, [&](Point q) {
          if (color_[q] == color_[p] && !done[static_cast<std::size_t>(q)]) {
            done.set(static_cast<std::size_t>(q));
            stack.push_back(q);
          }
        });
      }
      std::int16_t libs = 0;
      for (std::size_t i = 0; i < chain.size(); ++i) {
        head_[chain[i]] = p;
        next_[chain[i]] = chain[(i + 1) % chain.size()];
        for_each_neighbor(chain[i], [&](Point q) { libs += color_[q] == kEmpty; });
      }
      libs_[p] = libs;
      stones_[p] = static_cast<std::int16_t>(chain.size());
    }
}

bool Board::chains_have_liberties() const {
  for (int r = 0; r < size_; ++r)
    for (int c = 0; c < size_; ++c) {
      const Point p = point(r, c);
      if (is_stone(color_[p]) && libs_[head_[p]] == 0) return false;
    }
  return true;
}

bool Board::is_true_eye(Point p, Color c) const {
  bool surrounded = true;
  for_each_neighbor(
      p, [&](Point q) { surrounded = surrounded && (color_[q] == c || color_[q] == kWall); });
  if (!surrounded) return false;
  int enemy = 0, wall = 0;
  const Color opp = opponent(c);
  for (const int d : {-stride_ - 1, -stride_ + 1, stride_ - 1, stride_ + 1}) {
    const std::int8_t dc = color_[p + d];
    enemy += dc == opp;
    wall += dc == kWall;
  }
  return wall > 0 ? enemy == 0 : enemy <= 1;
}

int Board::liberties(Point p) const {
  ARBOR_DCHECK(is_stone(color_[p]));
  std::bitset<kMaxPoints> seen;
  int count = 0;
  const Point h = head_[p];
  Point s = h;
  do {
    for_each_neighbor(s, [&](Point q) {
      if (color_[q] == kEmpty && !seen[static_cast<std::size_t>(q)]) {
        seen.set(static_cast<std::size_t>(q));
        ++count;
      }
    });
    s = next_[s];
  } while (s != h);
  return count;
}

int Board::liberty_points(Point p, std::span<Point> out) const {
  ARBOR_DCHECK(is_stone(color_[p]));
  std::bitset<kMaxPoints> seen;
  int count = 0;
  const int limit = static_cast<int>(out.size()) + 1;
  const Point h = head_[p];
  Point s = h;
  do {
    for_each_neighbor(s, [&](Point q) {
      if (count >= limit || color_[q] != kEmpty || seen[static_cast<std::size_t>(q)]) return;
      seen.set(static_cast<std::size_t>(q));
      if (count < static_cast<int>(out.size())) out[static_cast<std::size_t>(count)] = q;
      ++count;
    });
    s = next_[s];
  } while (s != h && count < limit);
  return count;
}

Point Board::atari_liberty(Point p) const {
  Point lib = kNoPoint;
  const Point h = head_[p];
  Point s = h;
  do {
    bool other = false;
    for_each_neighbor(s, [&](Point q) {
      if (color_[q] != kEmpty) return;
      if (lib == kNoPoint) lib = q;
      other = other || q != lib;
    });
    if (other) return kNoPoint;
    s = next_[s];
  } while (s != h);
  return lib;
}

int Board::area_score(std::array<std::int8_t, kMaxPoints>* owner_out) const {
  std::array<std::int8_t, kMaxPoints> owner;
  owner.fill(kEmpty);
  std::bitset<kMaxPoints> seen;
  int score = 0;
  FixedVector<Point, kMaxSize * kMaxSize> stack, region;
  for (int r = 0; r < size_; ++r)
    for (int c = 0; c < size_; ++c) {
      const Point p = point(r, c);
      if (color_[p] == kBlack || color_[p] == kWhite) {
        owner[p] = color_[p];
        score += color_[p] == kBlack ? 1 : -1;
        continue;
      }
      if (seen[static_cast<std::size_t>(p)]) continue;
      bool reaches_black = false, reaches_white = false;
      stack.clear();
      region.clear();
      stack.push_back(p);
      seen.set(static_cast<std::size_t>(p));
      while (!stack.empty()) {
        const Point s = stack.back();
        stack.pop_back();
        region.push_back(s);
        for_each_neighbor(s, [&](Point q) {
          const std::int8_t qc = color_[q];
          reaches_black = reaches_black || qc == kBlack;
          reaches_white = reaches_white || qc == kWhite;
          if (qc == kEmpty && !seen[static_cast<std::size_t>(q)]) {
            seen.set(static_cast<std::size_t>(q));
            stack.push_back(q);
          }
        });
      }
      if (reaches_black == reaches_white) continue;  // neutral (dame, seki) or empty board
      const Color who = reaches_black ? kBlack : kWhite;
      for (Point s : region) owner[s] = who;
      score += (who == kBlack ? 1 : -1) * static_cast<int>(region.size());
    }
  if (owner_out != nullptr) *owner_out = owner;
  return score;
}

Point Board::random_move(Color c, Rng& rng) const {
  const auto n = static_cast<std::uint32_t>(empties_.size());
  if (n == 0) return kNoPoint;
  const std::uint32_t start = rng.uniform(n);
  for (std::uint32_t i = 0, j = start; i < n; ++i, j = j + 1 == n ? 0 : j + 1) {
    const Point p = empties_[j];
    // An empty neighbour means no eye and a legal move.
    if (has_empty_neighbor(p)) {
      if (p != ko_point_ || c != ko_color_) return p;
      continue;
    }
    if (!is_true_eye(p, c) && (p != ko_point_ || c != ko_color_) && is_legal_crowded(p, c, false))
      return p;
  }
  return kNoPoint;
}

int Board::playout(Color to_move, Rng& rng, int max_moves) {
  int passes = 0;
  Color c = to_move;
  for (int m = 0; m < max_moves && passes < 2; ++m) {
    const Point p = random_move(c, rng);
    if (p == kNoPoint) {
      pass();
      ++passes;
    } else {
      play(p, c);
      passes = 0;
    }
    c = opponent(c);
  }
  return playout_score();
}

int Board::playout_score() const {
  // A finished playout leaves almost only single-point regions, each owned
  // by the one colour around it; anything else takes the full flood fill.
  int score = 0;
  for (int r = 0; r < size_; ++r)
    for (int col = 0; col < size_; ++col) {
      const Point p = point(r, col);
      if (color_[p] != kEmpty) {
        score += color_[p] == kBlack ? 1 : -1;
        continue;
      }
      int black = 0, white = 0, empty = 0;
      for_each_neighbor(p, [&](Point q) {
        black += color_[q] == kBlack;
        white += color_[q] == kWhite;
        empty += color_[q] == kEmpty;
      });
      if (empty > 0 || (black > 0 && white > 0)) return area_score();
      score += black > 0 ? 1 : -1;
    }
  return score;
}

std::string Board::to_string() const {
  static constexpr char kColumns[] = "ABCDEFGHJKLMNOPQRST";
  std::string s = "   ";
  for (int c = 0; c < size_; ++c) (s += ' ') += kColumns[c];
  s += '\n';
  for (int r = 0; r < size_; ++r) {
    const std::string num = std::to_string(size_ - r);
    s.append(3 - num.size(), ' ');
    s += num;
    for (int c = 0; c < size_; ++c) {
      s += ' ';
      s += ".XO"[color_[point(r, c)]];
    }
    s += '\n';
  }
  return s;
}

bool Board::operator==(const Board& other) const {
  return size_ == other.size_ && color_ == other.color_ && ko_point_ == other.ko_point_ &&
         (ko_point_ == kNoPoint || ko_color_ == other.ko_color_);
}

bool Board::is_consistent() const {
  Board fresh = *this;
  fresh.rebuild();
  if (fresh.hash_ != hash_ || fresh.empties_.size() != empties_.size()) return false;
  for (Point p : empties_)
    if (color_[p] != kEmpty || empties_[static_cast<std::size_t>(empty_index_[p])] != p)
      return false;
  for (int r = 0; r < size_; ++r)
    for (int c = 0; c < size_; ++c) {
      const Point p = point(r, c);
      if (!is_stone(color_[p])) continue;
      const Point h = head_[p];
      if (head_[h] != h || stones_[h] != fresh.stones_[fresh.head_[p]] ||
          libs_[h] != fresh.libs_[fresh.head_[p]])
        return false;
      bool ok = true;
      for_each_neighbor(p, [&](Point q) { ok = ok && (color_[q] != color_[p] || head_[q] == h); });
      if (!ok) return false;
      int walked = 0;
      Point s = h;
      do {
        if (head_[s] != h || ++walked > stones_[h]) return false;
        s = next_[s];
      } while (s != h);
      if (walked != stones_[h]) return false;
    }
  return true;
}

}  // namespace arbor::go
