#include "games/gomoku/vcf.h"

#include <algorithm>
#include <unordered_map>

namespace arbor::gomoku {
namespace {

struct Search {
  const VcfLimits& limits;
  long nodes = 0;

  // True if the mover of `s` wins by fours within `depth` attacking moves.
  bool wins(const State& s, int depth) {
    const int me = s.to_move();
    if (!s.five_points(me).empty()) return true;
    if (depth == 0 || !s.five_points(1 - me).empty()) return false;
    for (Action c : four_moves(s))
      if (attack(s, c, depth)) return true;
    return false;
  }

  // True if the four at `c` wins: an open (or double) four, or a forced
  // block after which the attack goes on.
  bool attack(const State& s, Action c, int depth) {
    if (++nodes > limits.max_nodes) return false;
    const int me = s.to_move();
    State t = s;
    t.apply(c);
    const CellSet& fives = t.five_points(me);
    if (fives.empty()) return false;  // not a four after all (an overline under exact five)
    if (fives.size() >= 2) return true;
    if (!t.five_points(1 - me).empty()) return false;  // the defender has a five of its own
    t.apply(fives[0]);
    return !t.is_terminal() && wins(t, depth - 1);
  }
};

// The attacker's fours, then (with `threes`) its open threes that are not
// fours. An open three threatens too slowly while the defender has a
// winning four of its own to make: the callers leave threes out then.
ActionList threat_moves(const State& s, bool threes) {
  ActionList moves = four_moves(s);
  if (!threes) return moves;
  const int me = s.to_move();
  const CellSet& open = s.three_points(me);
  for (int i = 0; i < open.size(); ++i)
    if (!s.four_points(me).contains(open[i])) moves.push_back(open[i]);
  return moves;
}

// AND-OR search over threats: the attacker picks a four or an open three,
// the defender must answer every one of its defences.
struct ThreatSearch {
  const VctLimits& limits;
  int attacker;
  long nodes = 0;
  // Attacker-to-move positions: +1 won; -d not won within d threats.
  std::unordered_map<std::uint64_t, int> seen;

  bool over_budget() { return ++nodes > limits.max_nodes; }

  // The attacker is to move in `s`.
  bool wins(const State& s, int depth) {
    const int me = s.to_move(), them = 1 - me;
    if (!s.five_points(me).empty()) return true;
    if (!s.five_points(them).empty()) return false;  // a forced block: not this search's line
    if (!s.win_points(me).empty()) return true;      // an open four or a double four
    if (depth == 0) return false;
    const auto it = seen.find(s.hash());
    if (it != seen.end() && (it->second > 0 || -it->second >= depth)) return it->second > 0;
    bool won = false;
    for (Action c : threat_moves(s, depth >= 2 && s.win_points(them).empty())) {
      if (over_budget()) break;
      State t = s;
      t.apply(c);
      if (defender_loses(t, depth - 1)) {
        won = true;
        break;
      }
    }
    if (nodes <= limits.max_nodes || won) seen[s.hash()] = won ? 1 : -depth;
    return won;
  }

  // The defender is to move in `t`, just threatened.
  bool defender_loses(const State& t, int depth) {
    if (t.is_terminal()) return t.winner() == attacker;
    const int def = t.to_move();
    if (!t.five_points(def).empty()) return false;
    const CellSet& fives = t.five_points(attacker);
    if (fives.size() >= 2) return true;
    if (fives.size() == 1) {
      State u = t;
      u.apply(fives[0]);
      return !u.is_terminal() && wins(u, depth);
    }
    if (t.win_points(attacker).empty()) return false;  // the move threatened nothing
    ActionList defences;
    t.threat_defences(defences);
    for (Action m : defences) {
      if (over_budget()) return false;
      State u = t;
      u.apply(m);
      if (u.is_terminal()) return false;
      const CellSet& counter = u.five_points(def);
      if (counter.empty()) {
        if (!wins(u, depth)) return false;
        continue;
      }
      // The defender's four: the attacker blocks it (or wins at once), and
      // the defender faces the threat again.
      if (!u.five_points(attacker).empty()) continue;
      if (counter.size() >= 2) return false;
      State v = u;
      v.apply(counter[0]);
      if (v.is_terminal() || !defender_loses(v, depth)) return false;
    }
    return true;
  }
};

}  // namespace

ActionList four_moves(const State& s) {
  const CellSet& fours = s.four_points(s.to_move());
  ActionList out;
  for (int i = 0; i < fours.size(); ++i) out.push_back(fours[i]);
  std::sort(out.begin(), out.end());  // the order of play, not of the set's history
  return out;
}

std::optional<Action> State::forced_win() const {
  // Some hundredths of a second on 15x15: cheap next to a move's search.
  if (const auto vcf = find_vcf(*this, VcfLimits{12, 20'000}).move) return vcf;
  return find_vct(*this, VctLimits{5, 20'000}).move;
}

bool State::quick_forced_win() const {
  // A few hundred positions: most expansions have no four or three to try.
  return find_vct(*this, VctLimits{3, 300}).move.has_value();
}

VcfResult find_vcf(const State& s, const VcfLimits& limits) {
  VcfResult r;
  if (s.is_terminal()) return r;
  const int me = s.to_move();
  if (!s.five_points(me).empty()) {
    r.move = s.five_points(me)[0];
    return r;
  }
  if (!s.five_points(1 - me).empty()) return r;
  Search search{limits};
  // Iterative deepening: the shortest win is found first, and a shallow
  // win is never lost to the node budget spent on deep lines.
  for (int depth = 1; depth <= limits.max_fours && search.nodes <= limits.max_nodes; ++depth) {
    for (Action c : four_moves(s)) {
      if (search.attack(s, c, depth)) {
        r.move = c;
        r.nodes = search.nodes;
        return r;
      }
    }
  }
  r.nodes = search.nodes;
  return r;
}

VcfResult find_vct(const State& s, const VctLimits& limits) {
  VcfResult r = find_vcf(s, VcfLimits{limits.max_threats + 4, limits.max_nodes / 4});
  if (r.move || s.is_terminal() || !s.five_points(1 - s.to_move()).empty()) return r;
  ThreatSearch search{limits, s.to_move(), 0, {}};
  search.nodes = r.nodes;
  const int me = s.to_move();
  for (int depth = 2; depth <= limits.max_threats && search.nodes <= limits.max_nodes; ++depth) {
    for (Action c : threat_moves(s, s.win_points(1 - me).empty())) {
      if (search.over_budget()) break;
      State t = s;
      t.apply(c);
      if (search.defender_loses(t, depth - 1)) {
        r.move = c;
        r.nodes = search.nodes;
        return r;
      }
    }
  }
  r.nodes = search.nodes;
  return r;
}

}  // namespace arbor::gomoku
