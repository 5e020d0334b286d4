#include "games/stratego/state.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/check.h"
#include "core/fixed_vector.h"
#include "games/symmetry.h"
#include "games/zobrist.h"

namespace arbor::stratego {
namespace {

constexpr int kDr[4] = {1, -1, 0, 0}, kDc[4] = {0, 0, 1, -1};

char rank_letter(Rank r) {
  switch (r) {
    case kMarshal:
      return 'M';
    case kGeneral:
      return 'G';
    case kMiner:
      return '3';
    case kScout:
      return '2';
    case kSpy:
      return 'S';
    case kBomb:
      return 'B';
    case kFlag:
      return 'F';
    default:
      return '?';
  }
}

Rank rank_of_letter(char c) {
  switch (c) {
    case 'M':
      return kMarshal;
    case 'G':
      return kGeneral;
    case '3':
      return kMiner;
    case '2':
      return kScout;
    case 'S':
      return kSpy;
    case 'B':
      return kBomb;
    case 'F':
      return kFlag;
    default:
      return kNoRank;
  }
}

// Square i of a setup text for `owner`: back row first, from the owner's left.
int setup_cell(int owner, int i) {
  const int row = i < kSize ? 0 : 1, col = i % kSize;
  return owner == 0 ? row * kSize + col : (kSize - 1 - row) * kSize + (kSize - 1 - col);
}

// A square under the left-right mirror, the dihedral element the planes
// move by (-1, no square, stays -1).
int mirrored(int cell) {
  if (cell < 0) return cell;
  const auto [row, col] = dihedral_point(dihedral_element(2, 1), cell / kSize, cell % kSize, kSize);
  return row * kSize + col;
}

}  // namespace

double piece_value(Rank r) {
  switch (r) {
    case kMarshal:
      return 10;
    case kGeneral:
      return 8;
    case kMiner:
      return 4;
    case kScout:
      return 2;
    case kSpy:
      return 5;
    case kBomb:
      return 3;
    default:
      return 0;
  }
}

int combat(Rank attacker, Rank defender) {
  if (defender == kFlag) return 1;
  if (defender == kBomb) return attacker == kMiner ? 1 : -1;
  if (attacker == kSpy && defender == kMarshal) return 1;
  return attacker > defender ? 1 : attacker < defender ? -1 : 0;
}

namespace {
bool movable(Rank r) { return r != kBomb && r != kFlag && r != kNoRank; }
}  // namespace

State::State() {
  Rng rng(1);
  *this = random(rng);
}

void State::check_setup(const std::string& setup) {
  if (setup.size() != 12)
    throw std::invalid_argument("a setup has 12 squares, not " + std::to_string(setup.size()) +
                                ": '" + setup + "'");
  std::array<int, 13> count{};
  for (char c : setup) {
    if (c == '.') continue;
    const Rank r = rank_of_letter(c);
    if (r == kNoRank)
      throw std::invalid_argument(std::string("unknown piece '") + c + "' in setup '" + setup +
                                  "' (M G 3 2 S B F or .)");
    ++count[static_cast<std::size_t>(r)];
  }
  std::array<int, 13> want{};
  for (Rank r : kArmy) ++want[static_cast<std::size_t>(r)];
  if (count != want)
    throw std::invalid_argument("setup '" + setup +
                                "' does not hold the army M G 3 2 2 S B F exactly");
}

State State::from_setups(const std::string& red, const std::string& blue) {
  check_setup(red);
  check_setup(blue);
  State s(Empty{});
  for (int owner = 0; owner < 2; ++owner) {
    const std::string& text = owner == 0 ? red : blue;
    for (int i = 0; i < 12; ++i) {
      const Rank r = rank_of_letter(text[static_cast<std::size_t>(i)]);
      if (r != kNoRank)
        s.cells_[static_cast<std::size_t>(setup_cell(owner, i))] =
            Piece{static_cast<std::int8_t>(owner), r, false, false};
    }
  }
  s.captured_ = {};
  s.to_move_ = 0;
  s.ply_ = 0;
  s.winner_ = -1;
  s.over_ = false;
  s.last_from_ = {-1, -1};
  s.last_to_ = {-1, -1};
  s.shuttles_ = {};
  s.mark_setup();
  return s;
}

State State::from_board(const std::string& squares, int to_move) {
  State s(Empty{});
  std::istringstream in(squares);
  std::vector<std::string> tokens;
  for (std::string t; in >> t;) tokens.push_back(t);
  if (tokens.size() != kCells)
    throw std::invalid_argument("a board has 36 squares, not " + std::to_string(tokens.size()));
  for (int i = 0; i < kCells; ++i) {
    const std::string& t = tokens[static_cast<std::size_t>(i)];
    const int cell = (kSize - 1 - i / kSize) * kSize + i % kSize;
    if (t == "." || t == "~") continue;
    const Rank r = t.size() == 2 ? rank_of_letter(t[1]) : kNoRank;
    if ((t[0] != 'r' && t[0] != 'b') || r == kNoRank || is_lake(cell))
      throw std::invalid_argument("bad square '" + t + "' at " + std::to_string(i + 1));
    s.cells_[static_cast<std::size_t>(cell)] =
        Piece{static_cast<std::int8_t>(t[0] == 'b'), r, false, false};
  }
  s.to_move_ = to_move;
  s.mark_setup();
  // Ranks missing from the board count as lost, so the deals stay consistent.
  for (int owner = 0; owner < 2; ++owner) {
    std::array<int, 13> left{};
    for (Rank r : kArmy) ++left[static_cast<std::size_t>(r)];
    for (const Piece& p : s.cells_)
      if (p.owner == owner) --left[static_cast<std::size_t>(p.rank)];
    for (int r = 0; r < 13; ++r) {
      if (left[static_cast<std::size_t>(r)] < 0)
        throw std::invalid_argument("more pieces of one rank than an army has");
      s.captured_[static_cast<std::size_t>(owner)][static_cast<std::size_t>(r)] =
          static_cast<std::int8_t>(left[static_cast<std::size_t>(r)]);
    }
  }
  s.finish_if_stuck();
  return s;
}

std::string State::random_setup(Rng& rng, Setups setups) {
  for (;;) {
    std::string text(12, '.');
    std::array<int, 12> squares{};
    for (int i = 0; i < 12; ++i) squares[static_cast<std::size_t>(i)] = i;
    for (int i = 11; i > 0; --i)
      std::swap(squares[static_cast<std::size_t>(i)],
                squares[rng.uniform(static_cast<std::uint32_t>(i + 1))]);
    for (std::size_t k = 0; k < kArmy.size(); ++k)
      text[static_cast<std::size_t>(squares[k])] = rank_letter(kArmy[k]);
    if (setups == Setups::kUniform) return text;
    // Text squares 0-5 are the back row, 6-11 the row in front, same columns.
    const auto flag = text.find('F');
    if (flag < kSize && text[flag + kSize] != '.') return text;  // a rejection draw: uniform
  }
}

State State::random(Rng& rng, Setups setups) {
  const std::string red = random_setup(rng, setups);
  const std::string blue = random_setup(rng, setups);
  return from_setups(red, blue);
}

void State::mark_setup() {
  setup_cells_ = 0;
  for (int c = 0; c < kCells; ++c)
    if (at(c).owner >= 0) setup_cells_ |= std::uint64_t{1} << c;
}

bool State::shuttle_forbidden(int from, int to) const {
  const auto p = static_cast<std::size_t>(to_move_);
  return shuttles_[p] >= 3 && last_from_[p] == to && last_to_[p] == from;
}

void State::add_moves(int from, ActionList& out) const {
  const Piece& p = at(from);
  const int r0 = from / kSize, c0 = from % kSize;
  for (int d = 0; d < 4; ++d) {
    for (int step = 1;; ++step) {
      const int r = r0 + kDr[d] * step, c = c0 + kDc[d] * step;
      if (r < 0 || r >= kSize || c < 0 || c >= kSize) break;
      const int to = r * kSize + c;
      if (is_lake(to)) break;
      const Piece& q = at(to);
      if (q.owner == p.owner) break;
      if (!shuttle_forbidden(from, to)) out.push_back(from * kCells + to);
      if (q.owner >= 0 || p.rank != kScout) break;  // an attack ends a slide
    }
  }
}

void State::legal_actions(ActionList& out) const {
  out.clear();
  if (over_) return;
  for (int cell = 0; cell < kCells; ++cell) {
    const Piece& p = at(cell);
    if (p.owner == to_move_ && movable(p.rank)) add_moves(cell, out);
  }
}

bool State::is_legal(Action a) const {
  if (over_ || a < 0 || a >= num_actions()) return false;
  ActionList moves;
  legal_actions(moves);
  return std::find(moves.begin(), moves.end(), a) != moves.end();
}

void State::apply(Action a) {
  ARBOR_DCHECK(is_legal(a));
  const int from = a / kCells, to = a % kCells;
  const auto p = static_cast<std::size_t>(to_move_);
  Piece mover = cells_[static_cast<std::size_t>(from)];
  mover.moved = true;
  const int dist = std::abs(from / kSize - to / kSize) + std::abs(from % kSize - to % kSize);
  if (dist > 1) mover.revealed = true;  // only a Scout slides
  shuttles_[p] = (last_from_[p] == to && last_to_[p] == from) ? shuttles_[p] + 1 : 1;
  last_from_[p] = static_cast<std::int16_t>(from);
  last_to_[p] = static_cast<std::int16_t>(to);
  cells_[static_cast<std::size_t>(from)] = Piece{};
  Piece& target = cells_[static_cast<std::size_t>(to)];
  if (target.owner < 0) {
    target = mover;
  } else {
    const Rank a_rank = mover.rank, d_rank = target.rank;
    auto& lost = captured_;
    const auto enemy = static_cast<std::size_t>(target.owner);
    mover.revealed = true;
    target.revealed = true;
    const int result = combat(a_rank, d_rank);
    if (result >= 0) ++lost[enemy][static_cast<std::size_t>(d_rank)];
    if (result <= 0) ++lost[p][static_cast<std::size_t>(a_rank)];
    if (result > 0) target = mover;
    if (result == 0) target = Piece{};
    if (d_rank == kFlag) {
      over_ = true;
      winner_ = to_move_;
    }
  }
  ++ply_;
  to_move_ = 1 - to_move_;
  if (!over_) finish_if_stuck();
}

void State::finish_if_stuck() {
  ActionList moves;
  legal_actions(moves);
  const bool stuck = moves.empty();
  if (!stuck && ply_ < kMaxPlies) return;
  over_ = true;
  if (!stuck) return;  // the ply limit: a draw
  State other = *this;
  other.to_move_ = 1 - to_move_;
  other.over_ = false;
  other.legal_actions(moves);
  winner_ = moves.empty() ? -1 : 1 - to_move_;  // both stuck: a draw
}

Returns State::returns() const {
  if (!over_ || winner_ < 0) return kDraw;
  return win_for(winner_);
}

Action State::symmetry_action(int sym, Action a) const {
  if (sym == 0) return a;
  return static_cast<Action>(mirrored(a / kCells) * kCells + mirrored(a % kCells));
}

State State::transformed(int sym) const {
  if (sym == 0) return *this;
  State t = *this;
  t.setup_cells_ = 0;
  for (int c = 0; c < kCells; ++c) {
    t.cells_[static_cast<std::size_t>(mirrored(c))] = at(c);
    if (setup_cells_ >> c & 1) t.setup_cells_ |= std::uint64_t{1} << mirrored(c);
  }
  for (std::size_t p = 0; p < 2; ++p) {
    t.last_from_[p] = static_cast<std::int16_t>(mirrored(last_from_[p]));
    t.last_to_[p] = static_cast<std::int16_t>(mirrored(last_to_[p]));
  }
  return t;
}

std::uint64_t State::compute_hash() const {
  std::uint64_t h = zobrist_key(0x57, static_cast<std::uint64_t>(to_move_));
  for (int c = 0; c < kCells; ++c) {
    const Piece& p = at(c);
    if (p.owner < 0) continue;
    const std::uint64_t code = static_cast<std::uint64_t>(p.owner) * 64 +
                               static_cast<std::uint64_t>(p.rank) * 4 + (p.moved ? 2u : 0u) +
                               (p.revealed ? 1u : 0u);
    h ^= zobrist_key(0x5a + static_cast<std::uint64_t>(c), code);
  }
  h ^= zobrist_key(0x99, static_cast<std::uint64_t>(ply_) * 8 +
                             static_cast<std::uint64_t>(shuttles_[0]) * 2 +
                             static_cast<std::uint64_t>(shuttles_[1]) * 5);
  return h;
}

Observation State::observation(int player) const {
  Observation o;
  o.player = player;
  for (int c = 0; c < kCells; ++c) {
    Piece p = at(c);
    if (p.owner >= 0 && p.owner != player && !p.revealed) p.rank = kNoRank;
    o.cells[static_cast<std::size_t>(c)] = p;
  }
  o.captured = captured_;
  o.to_move = to_move_;
  o.ply = ply_;
  o.winner = winner_;
  o.over = over_;
  o.last_from = last_from_;
  o.last_to = last_to_;
  o.shuttles = shuttles_;
  o.setup_cells = setup_cells_;
  return o;
}

namespace {

int pick_weighted(const double* weight, int n, Rng& rng) {
  double total = 0;
  for (int i = 0; i < n; ++i) total += weight[i];
  double x = rng.uniform_double() * total;
  for (int i = 0; i < n - 1; ++i) {
    x -= weight[i];
    if (x < 0) return i;
  }
  return n - 1;
}

// Squares for the hidden Bomb and Flag (either, both or none) among the
// unmoved ones, a pair (b, f) with probability in proportion to w(b) w(f):
// the Flag first by its marginal, w(f) times the weight left for the Bomb,
// then the Bomb among the other squares. -1 for a rank not hidden.
struct FixedSquares {
  int bomb = -1, flag = -1;
};
FixedSquares pick_fixed(bool bomb, bool flag, const FixedVector<int, 8>& flag_squares,
                        const FixedVector<int, 8>& unmoved, const std::array<double, kCells>& w,
                        Rng& rng) {
  const auto weight = [&w](int c) { return std::max(w[static_cast<std::size_t>(c)], 1e-300); };
  double all = 0;
  for (int c : unmoved) all += weight(c);
  double odds[8];
  FixedSquares out;
  if (flag) {
    for (std::size_t i = 0; i < flag_squares.size(); ++i) {
      const double wf = weight(flag_squares[i]);
      odds[i] = bomb ? wf * std::max(all - wf, 0.0) : wf;
    }
    out.flag = flag_squares[static_cast<std::size_t>(
        pick_weighted(odds, static_cast<int>(flag_squares.size()), rng))];
  }
  if (bomb) {
    FixedVector<int, 8> open;
    for (int c : unmoved)
      if (c != out.flag) open.push_back(c);
    for (std::size_t i = 0; i < open.size(); ++i) odds[i] = weight(open[i]);
    out.bomb =
        open[static_cast<std::size_t>(pick_weighted(odds, static_cast<int>(open.size()), rng))];
  }
  return out;
}

}  // namespace

State State::of_observation(const Observation& obs) {
  State s(Empty{});
  s.cells_ = obs.cells;
  s.captured_ = obs.captured;
  s.to_move_ = obs.to_move;
  s.ply_ = obs.ply;
  s.winner_ = obs.winner;
  s.over_ = obs.over;
  s.last_from_ = obs.last_from;
  s.last_to_ = obs.last_to;
  s.shuttles_ = obs.shuttles;
  s.setup_cells_ = obs.setup_cells;
  return s;
}

State State::with_hidden_ranks(const Observation& obs, const std::array<Rank, kCells>& ranks) {
  State s = of_observation(obs);
  const int enemy = 1 - obs.player;
  for (int c = 0; c < kCells; ++c) {
    Piece& p = s.cells_[static_cast<std::size_t>(c)];
    if (p.owner == enemy && p.rank == kNoRank) {
      p.rank = ranks[static_cast<std::size_t>(c)];
      ARBOR_CHECK(p.rank != kNoRank);
    }
  }
  return s;
}

bool State::guarded_flag_square(const Observation& obs, int cell) {
  return guarded_flag_square(1 - obs.player, obs.setup_cells, cell);
}
bool State::guarded_flag_square(int owner, std::uint64_t setup_cells, int cell) {
  const int back = owner == 0 ? 0 : kSize - 1, front = owner == 0 ? 1 : kSize - 2;
  return cell / kSize == back && (setup_cells >> (front * kSize + cell % kSize) & 1);
}

int State::feature_planes(std::string_view name) {
  if (name == "observation") return kPlanes;
  if (name == "observation-flags") return kPlanesWithFlags;
  return 0;
}

State State::deal(const Observation& obs, Rng& rng, Setups prior,
                  const std::array<double, kCells>* fixed_weight) {
  State s = of_observation(obs);
  const int enemy = 1 - obs.player;
  // The enemy's ranks not yet seen: the army less the lost and the revealed.
  std::array<int, 13> left{};
  for (Rank r : kArmy) ++left[static_cast<std::size_t>(r)];
  for (int r = 0; r < 13; ++r)
    left[static_cast<std::size_t>(r)] -=
        obs.captured[static_cast<std::size_t>(enemy)][static_cast<std::size_t>(r)];
  // Fixed capacity: the searches deal once an iteration, so no allocation.
  FixedVector<int, 8> unknown, unmoved;
  for (int c = 0; c < kCells; ++c) {
    const Piece& p = obs.cells[static_cast<std::size_t>(c)];
    if (p.owner != enemy) continue;
    if (p.rank != kNoRank) {
      --left[static_cast<std::size_t>(p.rank)];
    } else {
      unknown.push_back(c);
      if (!p.moved) unmoved.push_back(c);
    }
  }
  FixedVector<Rank, 8> mobile, fixed;
  for (int r = 1; r < 13; ++r)
    for (int k = 0; k < left[static_cast<std::size_t>(r)]; ++k)
      (movable(static_cast<Rank>(r)) ? mobile : fixed).push_back(static_cast<Rank>(r));
  ARBOR_CHECK_EQ(mobile.size() + fixed.size(), unknown.size());
  ARBOR_CHECK(fixed.size() <= unmoved.size());
  // Uniform over consistent deals: Bomb and Flag to distinct unmoved
  // pieces chosen uniformly in order, then the rest shuffled over the
  // others (every such deal has the same number of completions).
  std::array<bool, kCells> taken{};
  const auto place = [&](Rank r, const FixedVector<int, 8>& squares) {
    int pick;
    do {
      pick = squares[rng.uniform(static_cast<std::uint32_t>(squares.size()))];
    } while (taken[static_cast<std::size_t>(pick)]);
    taken[static_cast<std::size_t>(pick)] = true;
    s.cells_[static_cast<std::size_t>(pick)].rank = r;
  };
  // A guarded setup's Flag stands on the back row with a piece in front;
  // placed first, so the Bomb's choice among the rest leaves every deal the
  // same weight.
  FixedVector<int, 8> flag_squares;
  const bool flag_hidden = std::find(fixed.begin(), fixed.end(), kFlag) != fixed.end();
  if (prior == Setups::kGuarded && flag_hidden) {
    for (int c : unmoved)
      if (guarded_flag_square(obs, c)) flag_squares.push_back(c);
  }
  if (fixed_weight == nullptr) {
    if (!flag_squares.empty()) place(kFlag, flag_squares);
    for (Rank r : fixed)
      if (r != kFlag || flag_squares.empty()) place(r, unmoved);
  } else {
    const auto has = [&fixed](Rank r) {
      return std::find(fixed.begin(), fixed.end(), r) != fixed.end();
    };
    const FixedSquares f =
        pick_fixed(has(kBomb), has(kFlag), flag_squares.empty() ? unmoved : flag_squares, unmoved,
                   *fixed_weight, rng);
    for (const auto& [cell, rank] : {std::pair{f.bomb, kBomb}, std::pair{f.flag, kFlag}}) {
      if (cell < 0) continue;
      taken[static_cast<std::size_t>(cell)] = true;
      s.cells_[static_cast<std::size_t>(cell)].rank = rank;
    }
  }
  FixedVector<int, 8> rest;
  for (int c : unknown)
    if (!taken[static_cast<std::size_t>(c)]) rest.push_back(c);
  for (std::size_t i = mobile.size(); i > 1; --i)
    std::swap(mobile[i - 1], mobile[rng.uniform(static_cast<std::uint32_t>(i))]);
  for (std::size_t i = 0; i < rest.size(); ++i)
    s.cells_[static_cast<std::size_t>(rest[i])].rank = mobile[i];
  return s;
}

int rank_index(Rank r) {
  switch (r) {
    case kMarshal:
      return 0;
    case kGeneral:
      return 1;
    case kMiner:
      return 2;
    case kScout:
      return 3;
    case kSpy:
      return 4;
    case kBomb:
      return 5;
    case kFlag:
      return 6;
    default:
      return -1;
  }
}

Rank rank_of_index(int i) {
  static constexpr std::array<Rank, 7> kRanksInOrder = {kMarshal, kGeneral, kMiner, kScout,
                                                        kSpy,     kBomb,    kFlag};
  return kRanksInOrder[static_cast<std::size_t>(i)];
}

// Everything comes from the mover's observation, never from the true
// state, so a net sees exactly what the player sees.
void State::encode_as(int count, std::span<float> planes) const {
  ARBOR_CHECK(encodes(count));
  ARBOR_CHECK_EQ(planes.size(), static_cast<std::size_t>(count * kCells));
  std::fill(planes.begin(), planes.end(), 0.0f);
  const int me = to_move_, them = 1 - to_move_;
  const bool flags = count == kPlanesWithFlags;  // planes 32 and 33
  const Observation o = observation(me);
  const auto set = [&](int plane, int cell, float v = 1.0f) {
    planes[static_cast<std::size_t>(plane * kCells + cell)] = v;
  };
  const auto fill = [&](int plane, float v) {
    for (int c = 0; c < kCells; ++c) set(plane, c, v);
  };
  // The enemy's ranks not yet seen: the army less those lost and those
  // revealed on the board.
  std::array<int, 7> army{};
  for (Rank r : kArmy) ++army[static_cast<std::size_t>(rank_index(r))];
  std::array<int, 7> hidden = army;
  for (int r = 0; r < 13; ++r)
    if (const int lost = o.captured[static_cast<std::size_t>(them)][static_cast<std::size_t>(r)];
        lost > 0)
      hidden[static_cast<std::size_t>(rank_index(static_cast<Rank>(r)))] -= lost;
  for (int c = 0; c < kCells; ++c) {
    const Piece& p = o.cells[static_cast<std::size_t>(c)];
    if (is_lake(c)) set(29, c);
    if (p.owner < 0) continue;
    if (p.owner == me) {
      set(rank_index(p.rank), c);
      if (p.revealed) set(16, c);
      if (p.moved) set(17, c);
      if (flags && !p.revealed && !p.moved && guarded_flag_square(me, o.setup_cells, c)) set(33, c);
    } else if (p.rank != kNoRank) {
      set(7 + rank_index(p.rank), c);
      --hidden[static_cast<std::size_t>(rank_index(p.rank))];
    } else {
      set(p.moved ? 14 : 15, c);
      if (flags && !p.moved && guarded_flag_square(them, o.setup_cells, c)) set(32, c);
    }
  }
  if (o.last_from[static_cast<std::size_t>(me)] >= 0) {
    set(18, o.last_from[static_cast<std::size_t>(me)]);
    set(19, o.last_to[static_cast<std::size_t>(me)]);
  }
  if (o.last_from[static_cast<std::size_t>(them)] >= 0) {
    set(20, o.last_from[static_cast<std::size_t>(them)]);
    set(21, o.last_to[static_cast<std::size_t>(them)]);
  }
  for (std::size_t k = 0; k < 7; ++k)
    fill(22 + static_cast<int>(k), static_cast<float>(hidden[k]) / static_cast<float>(army[k]));
  if (me == 0) fill(30, 1.0f);
  fill(31, static_cast<float>(o.ply) / static_cast<float>(kMaxPlies));
}

double State::material(int player) const {
  double mine = 0, theirs = 0, total = 0;
  for (Rank r : kArmy) total += piece_value(r);
  for (int c = 0; c < kCells; ++c) {
    const Piece& p = at(c);
    if (p.owner == player) mine += piece_value(p.rank);
    if (p.owner == 1 - player) theirs += piece_value(p.rank);
  }
  return (mine - theirs) / total;
}

Action State::playout_action(const ActionList& moves, Rng& rng) const {
  Action best = kNoAction;
  double best_gain = 0;
  Action quiet[kMaxActions];
  int quiet_count = 0;
  for (Action a : moves) {
    const Piece& attacker = at(a / kCells);
    const Piece& target = at(a % kCells);
    if (target.owner < 0) {
      quiet[quiet_count++] = a;
      continue;
    }
    if (target.rank == kFlag) return a;
    const int outcome = combat(attacker.rank, target.rank);
    const double gain = outcome > 0    ? piece_value(target.rank)
                        : outcome == 0 ? piece_value(target.rank) - piece_value(attacker.rank)
                                       : -piece_value(attacker.rank);
    if (gain > best_gain) {
      best_gain = gain;
      best = a;
    }
  }
  if (best != kNoAction) return best;
  if (quiet_count > 0) return quiet[rng.uniform(static_cast<std::uint32_t>(quiet_count))];
  return moves[rng.uniform(static_cast<std::uint32_t>(moves.size()))];
}

std::string State::action_to_string(Action a) const {
  const auto square = [](int cell) {
    return std::string(1, static_cast<char>('a' + cell % kSize)) + std::to_string(cell / kSize + 1);
  };
  return square(a / kCells) + "-" + square(a % kCells);
}

std::optional<Action> State::parse_action(std::string_view text) const {
  if (text.size() != 5 || text[2] != '-') return std::nullopt;
  const auto square = [](std::string_view sq) -> int {
    const int c = (sq[0] | 0x20) - 'a', r = sq[1] - '1';
    return c >= 0 && c < kSize && r >= 0 && r < kSize ? r * kSize + c : -1;
  };
  const int from = square(text.substr(0, 2)), to = square(text.substr(3, 2));
  if (from < 0 || to < 0) return std::nullopt;
  return from * kCells + to;
}

std::string State::to_string(int viewer) const {
  std::ostringstream os;
  for (int r = kSize - 1; r >= 0; --r) {
    os << r + 1 << " ";
    for (int c = 0; c < kSize; ++c) {
      const int cell = r * kSize + c;
      const Piece& p = at(cell);
      char ch = is_lake(cell) ? '~' : '.';
      if (p.owner >= 0) {
        const bool shown = viewer < 0 || p.owner == viewer || p.revealed;
        ch = shown ? rank_letter(p.rank) : (p.moved ? '!' : '?');
        if (p.owner == 1 && ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch | 0x20);
      }
      // Blue's pieces are lower case, or marked with a trailing quote.
      os << ' ' << ch << (p.owner == 1 ? '\'' : ' ');
    }
    os << '\n';
  }
  os << "   a  b  c  d  e  f\n";
  return os.str();
}

std::string State::to_string() const { return to_string(-1); }

}  // namespace arbor::stratego
