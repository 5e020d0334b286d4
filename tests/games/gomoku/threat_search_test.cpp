// Victory by continuous threats (VCT) against independent truth: a
// hand-drawn double three, and on small boards a brute-force search where
// the defender may play anything, which must confirm every claimed win.
#include <gtest/gtest.h>

#include <unordered_map>

#include "games/gomoku/state.h"
#include "games/gomoku/vcf.h"

namespace arbor::gomoku {
namespace {

State play(const Rules& r, std::initializer_list<const char*> moves) {
  State s(r);
  for (const char* m : moves) s.apply(*s.parse_action(m));
  return s;
}

TEST(GomokuThreatSearch, ADoubleThreeIsAVctButNoVcf) {
  // Black h8 i8 (a row) and j9 j10 (a column): j8 makes two open threes,
  // White blocks one and Black makes an open four of the other.
  const State s = play(Rules{}, {"h8", "a15", "i8", "o15", "j9", "a1", "j10", "o1"});
  EXPECT_FALSE(find_vcf(s).move.has_value());
  const VcfResult r = find_vct(s);
  ASSERT_TRUE(r.move.has_value());
  EXPECT_EQ(s.action_to_string(*r.move), "j8");
  // Two stones make one three at most, which a block ends: nothing forcing.
  const State pair = play(Rules{}, {"h8", "a15", "i8", "o15"});
  EXPECT_FALSE(find_vct(pair).move.has_value());
}

// A brute-force check of a claimed win by threats, independent of the
// defences the engine lists: the attacker tries every four and open three,
// the defender every legal move (full width), within `depth` threats.
class ThreatChecker {
 public:
  explicit ThreatChecker(int attacker) : attacker_(attacker) {}

  bool attacker_wins(const State& s, int depth) {
    const int me = attacker_, them = 1 - me;
    if (!s.five_points(me).empty()) return true;
    const CellSet& theirs = s.five_points(them);
    if (theirs.size() >= 2) return false;
    if (theirs.size() == 1) {  // the defender's four: blocked, and the defender moves again
      State t = s;
      t.apply(theirs[0]);
      return defender_loses(t, depth);
    }
    if (!s.win_points(me).empty()) return true;
    if (depth == 0) return false;
    const std::uint64_t key = s.hash() * 8 + static_cast<std::uint64_t>(depth);
    if (const auto it = memo_.find(key); it != memo_.end()) return it->second;
    bool won = false;
    ActionList moves;
    s.legal_actions(moves);
    for (Action c : moves) {
      const CellThreats t = s.threats_at(c, me);
      if (t.fours == 0 && t.open_threes == 0) continue;
      State u = s;
      u.apply(c);
      if (defender_loses(u, depth - 1)) {
        won = true;
        break;
      }
    }
    memo_[key] = won;
    return won;
  }

  bool defender_loses(const State& s, int depth) {
    if (s.is_terminal()) return s.winner() == attacker_;
    ActionList moves;
    s.legal_actions(moves);
    for (Action m : moves) {
      State t = s;
      t.apply(m);
      if (t.is_terminal()) {
        if (t.winner() != attacker_) return false;
        continue;
      }
      if (!attacker_wins(t, depth)) return false;
    }
    return true;
  }

 private:
  int attacker_;
  std::unordered_map<std::uint64_t, bool> memo_;
};

TEST(GomokuThreatSearch, EveryClaimedWinHoldsAgainstEveryDefence) {
  int claims = 0;
  for (const Rules r : {Rules{7, 7, false, 0}, Rules{7, 7, true, 0}}) {
    int found = 0;
    for (std::uint64_t seed = 1; seed <= 4000 && found < 25; ++seed) {
      Rng rng(seed);
      State s(r);
      const int stones = 22 + static_cast<int>(seed % 10);
      while (s.stones() < stones && !s.is_terminal()) {
        ActionList moves;
        s.legal_actions(moves);
        s.apply(moves[rng.uniform(static_cast<std::uint32_t>(moves.size()))]);
      }
      if (s.is_terminal()) continue;
      if (find_vcf(s).move) continue;  // fours alone: on trial in the VCF tests
      const VcfResult r_vct = find_vct(s, VctLimits{4, 20'000});
      if (!r_vct.move) continue;
      ++claims;
      ++found;
      State t = s;
      t.apply(*r_vct.move);
      ASSERT_TRUE(ThreatChecker(s.to_move()).defender_loses(t, 3))
          << s.action_to_string(*r_vct.move) << " must win\n"
          << s.to_string();
    }
  }
  EXPECT_GE(claims, 40);  // wins that needed threes, not fours alone
}

}  // namespace
}  // namespace arbor::gomoku
