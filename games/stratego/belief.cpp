#include "games/stratego/belief.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace arbor::stratego {

void StillnessBelief::observe(const Observation& obs) {
  if (obs.ply == last_ply_) return;  // seen already
  if (obs.ply < last_ply_) {         // a new game
    log_odds_.fill(0);
    weight_ = ones();
  }
  last_ply_ = obs.ply;
  const int enemy = 1 - obs.player;
  const int from = obs.last_from[static_cast<std::size_t>(enemy)];
  const int to = obs.last_to[static_cast<std::size_t>(enemy)];
  const auto cell = [&obs](int c) -> const Piece& {
    return obs.cells[static_cast<std::size_t>(c)];
  };
  const auto hidden_unmoved = [&](int c) {
    const Piece& p = cell(c);
    return p.owner == enemy && p.rank == kNoRank && !p.moved;
  };
  // Squares of pieces no longer standing there unmoved and hidden carry no
  // evidence (a piece that has moved is known to be mobile).
  for (int c = 0; c < kCells; ++c)
    if (!hidden_unmoved(c)) log_odds_[static_cast<std::size_t>(c)] = 0;
  if (from >= 0 && to >= 0) {
    // The position the enemy chose in: its mover back on `from`, and `to`
    // not its own (empty, or ours before a combat).
    const auto own_before = [&](int c) {
      if (c == from) return true;
      if (c == to) return false;
      return cell(c).owner == enemy;
    };
    const auto could_step = [&](int c) {
      const int r = c / kSize, k = c % kSize;
      const int dr[4] = {1, -1, 0, 0}, dk[4] = {0, 0, 1, -1};
      for (int d = 0; d < 4; ++d) {
        const int rr = r + dr[d], kk = k + dk[d];
        if (rr < 0 || rr >= kSize || kk < 0 || kk >= kSize) continue;
        const int n = rr * kSize + kk;
        if (!is_lake(n) && !own_before(n)) return true;
      }
      return false;
    };
    // The pieces able to step then, the mover among them; the hidden fixed
    // pieces still on the board count among them by their expected share.
    int steppers = 1, hidden_steppers = 0, hidden = 0;
    const auto& lost = obs.captured[static_cast<std::size_t>(enemy)];
    int fixed_left = 2 - lost[kBomb] - lost[kFlag];
    for (int c = 0; c < kCells; ++c) {
      const Piece& p = cell(c);
      if (p.owner != enemy || c == to) continue;
      if (p.rank == kBomb || p.rank == kFlag) {
        --fixed_left;  // revealed and still standing
        continue;
      }
      const bool unknown_still = hidden_unmoved(c);
      hidden += unknown_still;
      if (!could_step(c)) continue;
      ++steppers;
      hidden_steppers += unknown_still;
    }
    const double expected_fixed =
        hidden > 0 ? static_cast<double>(fixed_left) * hidden_steppers / hidden : 0.0;
    const double n = std::max(1.0, steppers - expected_fixed);
    const double gain = n > 1 ? -std::log(1 - 1 / n) : 0.0;
    for (int c = 0; c < kCells; ++c)
      if (c != to && hidden_unmoved(c) && could_step(c))
        log_odds_[static_cast<std::size_t>(c)] += gain;
  }
  for (int c = 0; c < kCells; ++c)
    weight_[static_cast<std::size_t>(c)] =
        std::exp(strength_ * log_odds_[static_cast<std::size_t>(c)]);
}

}  // namespace arbor::stratego

namespace arbor::stratego {

namespace {

bool adjacent_to(const Observation& obs, int cell, int owner) {
  const int r = cell / kSize, k = cell % kSize;
  const int dr[4] = {1, -1, 0, 0}, dk[4] = {0, 0, 1, -1};
  for (int d = 0; d < 4; ++d) {
    const int rr = r + dr[d], kk = k + dk[d];
    if (rr < 0 || rr >= kSize || kk < 0 || kk >= kSize) continue;
    if (obs.cells[static_cast<std::size_t>(rr * kSize + kk)].owner == owner) return true;
  }
  return false;
}

}  // namespace

void ConductTracker::observe(const Observation& obs) {
  if (obs.ply == last_ply_) return;
  const int enemy = 1 - obs.player;
  if (obs.ply < last_ply_ || last_ply_ < 0) {  // a new game: every piece where it was set up
    cells_.fill(PieceConduct{});
    const int back = enemy == 0 ? 0 : kSize - 1;
    for (int c = 0; c < kCells; ++c) {
      start_row_[static_cast<std::size_t>(c)] = c / kSize;
      cells_[static_cast<std::size_t>(c)].back_row = c / kSize == back;
    }
  }
  last_ply_ = obs.ply;
  const int from = obs.last_from[static_cast<std::size_t>(enemy)];
  const int to = obs.last_to[static_cast<std::size_t>(enemy)];
  if (from < 0 || to < 0) return;
  const auto f = static_cast<std::size_t>(from), t = static_cast<std::size_t>(to);
  PieceConduct c = cells_[f];
  const int start = start_row_[f];
  cells_[f] = PieceConduct{};
  const int forward = enemy == 0 ? 1 : -1;
  const int step = (to / kSize - from / kSize) * forward;
  ++c.moves;
  c.advance = std::max(c.advance, (to / kSize - start) * forward);
  if (step < 0) c.retreated = true;
  if (adjacent_to(obs, to, obs.player)) c.approached = true;
  cells_[t] = c;
  start_row_[t] = start;
}

int ConductTracker::conduct_class(const PieceConduct& c, int ply) {
  if (c.moves == 0) {
    // How long it has stood: the turns of a game's opening, middle, late.
    const int phase = ply < 6 ? 0 : ply < 16 ? 1 : ply < 32 ? 2 : 3;
    return 64 + (c.back_row ? 4 : 0) + phase;
  }
  const int moves = std::min(c.moves, 4) - 1;  // 1, 2, 3, 4+
  const int advance = std::clamp(c.advance, 0, 3);
  return ((moves * 4 + advance) * 2 + (c.approached ? 1 : 0)) * 2 + (c.retreated ? 1 : 0);
}

int RankDealer::index_of(const std::array<int, kRanks>& m) const {
  int index = 0;
  for (int r = 0; r < kRanks; ++r)
    index += m[static_cast<std::size_t>(r)] * stride_[static_cast<std::size_t>(r)];
  return index;
}

void RankDealer::unpack(int index, std::array<int, kRanks>& m) const {
  for (int r = kRanks - 1; r >= 0; --r) {
    m[static_cast<std::size_t>(r)] = index / stride_[static_cast<std::size_t>(r)];
    index %= stride_[static_cast<std::size_t>(r)];
  }
}

bool RankDealer::prepare(const FixedVector<int, 8>& cells, const std::array<int, kRanks>& left,
                         const std::array<Weights, 8>& w) {
  cells_ = cells;
  left_ = left;
  w_ = w;
  states_ = 1;
  for (int r = 0; r < kRanks; ++r) {
    stride_[static_cast<std::size_t>(r)] = states_;
    states_ *= left[static_cast<std::size_t>(r)] + 1;
  }
  const int n = static_cast<int>(cells.size());
  z_.assign(static_cast<std::size_t>((n + 1) * states_), 0.0);
  z_[static_cast<std::size_t>(n * states_)] = 1;  // nothing left for no piece
  // Backwards: z(i, m) sums over piece i's rank r in m of w[i][r] z(i+1, m - r).
  std::array<int, kRanks> m{};
  for (int i = n - 1; i >= 0; --i) {
    for (int index = 0; index < states_; ++index) {
      unpack(index, m);
      double sum = 0;
      for (int r = 0; r < kRanks; ++r)
        if (m[static_cast<std::size_t>(r)] > 0)
          sum += w[static_cast<std::size_t>(i)][static_cast<std::size_t>(r)] *
                 z_[static_cast<std::size_t>((i + 1) * states_ + index -
                                             stride_[static_cast<std::size_t>(r)])];
      z_[static_cast<std::size_t>(i * states_ + index)] = sum;
    }
  }
  return z_[static_cast<std::size_t>(index_of(left))] > 0;
}

void RankDealer::draw(Rng& rng, std::array<Rank, kCells>& out) const {
  int index = index_of(left_);
  std::array<int, kRanks> m = left_;
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    std::array<double, kRanks> odds{};
    double total = 0;
    for (int r = 0; r < kRanks; ++r) {
      const auto rr = static_cast<std::size_t>(r);
      if (m[rr] == 0) continue;
      odds[rr] = w_[i][rr] * z_[(i + 1) * static_cast<std::size_t>(states_) +
                                static_cast<std::size_t>(index - stride_[rr])];
      total += odds[rr];
    }
    double pick = rng.uniform_double() * total;
    int chosen = -1;
    for (int r = 0; r < kRanks; ++r) {
      const auto rr = static_cast<std::size_t>(r);
      if (odds[rr] <= 0) continue;
      chosen = r;
      if ((pick -= odds[rr]) < 0) break;
    }
    const auto c = static_cast<std::size_t>(chosen);
    --m[c];
    index -= stride_[c];
    out[static_cast<std::size_t>(cells_[i])] = rank_of_index(chosen);
  }
}

RankDealer::Weights RankDealer::marginal(int piece) const {
  // Forward masses over the multisets left after the pieces before `piece`.
  std::vector<double> mass(static_cast<std::size_t>(states_), 0.0), next(mass.size());
  mass[static_cast<std::size_t>(index_of(left_))] = 1;
  std::array<int, kRanks> m{};
  for (int i = 0; i < piece; ++i) {
    std::fill(next.begin(), next.end(), 0.0);
    for (int index = 0; index < states_; ++index) {
      if (mass[static_cast<std::size_t>(index)] == 0) continue;
      unpack(index, m);
      for (int r = 0; r < kRanks; ++r)
        if (m[static_cast<std::size_t>(r)] > 0)
          next[static_cast<std::size_t>(index - stride_[static_cast<std::size_t>(r)])] +=
              mass[static_cast<std::size_t>(index)] *
              w_[static_cast<std::size_t>(i)][static_cast<std::size_t>(r)];
    }
    mass.swap(next);
  }
  Weights out{};
  double total = 0;
  const auto p = static_cast<std::size_t>(piece);
  for (int index = 0; index < states_; ++index) {
    if (mass[static_cast<std::size_t>(index)] == 0) continue;
    unpack(index, m);
    for (int r = 0; r < kRanks; ++r) {
      const auto rr = static_cast<std::size_t>(r);
      if (m[rr] == 0) continue;
      const double x = mass[static_cast<std::size_t>(index)] * w_[p][rr] *
                       z_[(p + 1) * static_cast<std::size_t>(states_) +
                          static_cast<std::size_t>(index - stride_[rr])];
      out[rr] += x;
      total += x;
    }
  }
  if (total > 0)
    for (double& x : out) x /= total;
  return out;
}

void ConductBelief::observe(const Observation& obs, State::Setups prior) {
  tracker_.observe(obs);
  prior_ = prior;
  const int enemy = 1 - obs.player;
  std::array<int, RankDealer::kRanks> left{};
  for (Rank r : kArmy) ++left[static_cast<std::size_t>(rank_index(r))];
  for (int r = 0; r < 13; ++r) {
    const int i = rank_index(static_cast<Rank>(r));
    if (i >= 0)
      left[static_cast<std::size_t>(i)] -=
          obs.captured[static_cast<std::size_t>(enemy)][static_cast<std::size_t>(r)];
  }
  FixedVector<int, 8> cells;
  std::array<RankDealer::Weights, 8> w{};
  for (int c = 0; c < kCells; ++c) {
    const Piece& p = obs.cells[static_cast<std::size_t>(c)];
    if (p.owner != enemy) continue;
    if (p.rank != kNoRank) {
      --left[static_cast<std::size_t>(rank_index(p.rank))];
      continue;
    }
    RankDealer::Weights& x = w[cells.size()];
    x = table_[static_cast<std::size_t>(ConductTracker::conduct_class(tracker_.at(c), obs.ply))];
    if (p.moved) x[5] = x[6] = 0;  // neither Bomb nor Flag
    if (prior == State::Setups::kGuarded && !State::guarded_flag_square(obs, c)) x[6] = 0;
    cells.push_back(c);
  }
  uniform_ = !dealer_.prepare(cells, left, w);
}

State ConductBelief::deal(const Observation& obs, Rng& rng) const {
  if (uniform_) return State::deal(obs, rng, prior_);
  std::array<Rank, kCells> ranks{};
  dealer_.draw(rng, ranks);
  return State::with_hidden_ranks(obs, ranks);
}

std::array<RankDealer::Weights, kCells> ConductBelief::marginals() const {
  std::array<RankDealer::Weights, kCells> out{};
  for (std::size_t i = 0; i < dealer_.cells().size(); ++i)
    out[static_cast<std::size_t>(dealer_.cells()[i])] = dealer_.marginal(static_cast<int>(i));
  return out;
}

void ConductBelief::save(std::ostream& out) const {
  out << "arbor stratego conduct belief 1\n";
  for (const RankDealer::Weights& row : table_) {
    for (std::size_t r = 0; r < row.size(); ++r) out << (r ? " " : "") << row[r];
    out << '\n';
  }
}

ConductBelief ConductBelief::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the belief table");
  std::string header;
  std::getline(in, header);
  if (header != "arbor stratego conduct belief 1")
    throw std::runtime_error(path + ": not a Stratego conduct belief (its first line is '" +
                             header + "')");
  Table t{};
  for (std::size_t k = 0; k < t.size(); ++k)
    for (double& x : t[k])
      if (!(in >> x) || !(x >= 0) || !std::isfinite(x))
        throw std::runtime_error(path + ": row " + std::to_string(k + 1) +
                                 " of the belief table is damaged or short");
  std::string extra;
  if (in >> extra) throw std::runtime_error(path + ": text after the belief table");
  return ConductBelief(t);
}

void ConductCounts::add_game(const State& start, const std::vector<Action>& moves) {
  std::array<ConductTracker, 2> trackers;
  State s = start;
  for (std::size_t ply = 0; ply <= moves.size() && !s.is_terminal(); ++ply) {
    const int me = s.to_move(), enemy = 1 - me;
    const Observation obs = s.observation(me);
    ConductTracker& t = trackers[static_cast<std::size_t>(me)];
    t.observe(obs);
    for (int c = 0; c < kCells; ++c) {
      const Piece& seen = obs.cells[static_cast<std::size_t>(c)];
      if (seen.owner != enemy || seen.rank != kNoRank) continue;
      const int k = ConductTracker::conduct_class(t.at(c), obs.ply);
      counts_[static_cast<std::size_t>(k)][static_cast<std::size_t>(rank_index(s.at(c).rank))] += 1;
      ++pieces_;
    }
    if (ply == moves.size()) break;
    if (!s.is_legal(moves[ply]))
      throw std::invalid_argument("an illegal move at ply " + std::to_string(ply));
    s.apply(moves[ply]);
  }
}

ConductBelief::Table ConductCounts::likelihoods() const {
  ConductBelief::Table t{};
  for (int r = 0; r < RankDealer::kRanks; ++r) {
    double total = 0;
    for (const auto& row : counts_) total += row[static_cast<std::size_t>(r)];
    for (int k = 0; k < ConductTracker::kClasses; ++k)
      t[static_cast<std::size_t>(k)][static_cast<std::size_t>(r)] =
          (counts_[static_cast<std::size_t>(k)][static_cast<std::size_t>(r)] + 1) /
          (total + ConductTracker::kClasses);
  }
  return t;
}

}  // namespace arbor::stratego
