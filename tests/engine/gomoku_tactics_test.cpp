// Gomoku tactics from independent truth, each solved by UCT with rollouts
// within a fixed playout budget: a win in one, a four that must be blocked,
// and wins by continuous fours (VCF) found by a brute-force search written
// here, which knows nothing of the engine.
#include <gtest/gtest.h>

#include <set>

#include "engine/mcts.h"
#include "games/gomoku/state.h"
#include "games/gomoku/vcf.h"

namespace arbor::gomoku {
namespace {

// Random positions near the centre, seeded; none over.
State random_position(std::uint64_t seed, int plies) {
  Rng rng(seed);
  State s(Rules{});
  for (int i = 0; i < plies && !s.is_terminal(); ++i) {
    ActionList near;
    s.candidate_actions(near);
    s.apply(near[rng.uniform(static_cast<std::uint32_t>(near.size()))]);
  }
  return s;
}

std::set<Action> cells(const CellSet& set) {
  std::set<Action> out;
  for (int i = 0; i < set.size(); ++i) out.insert(set[i]);
  return out;
}

// Does the mover win by a sequence of fours within `depth` of its moves?
// Every move of the attacker makes a five-point; a defender with a
// five-point of its own, or with a choice of blocks (one of them wins for
// it by the defender's own five), is respected: the defender must block,
// and an attacker who can no longer win by fours has failed.
bool vcf(const State& s, int depth) {
  const int me = s.to_move();
  if (!s.five_points(me).empty()) return true;
  if (depth == 0 || !s.five_points(1 - me).empty()) return false;
  for (int c = 0; c < s.num_actions(); ++c) {
    if (!s.is_legal(c) || s.threat_at(c, me) < Threat::kFour) continue;
    State t = s;
    t.apply(c);
    const std::set<Action> blocks = cells(t.five_points(me));
    if (blocks.size() >= 2) return true;  // an open four: one block is not enough
    State u = t;
    u.apply(*blocks.begin());
    if (vcf(u, depth - 1)) return true;
  }
  return false;
}

// First moves that start a winning VCF.
std::set<Action> vcf_moves(const State& s, int depth) {
  std::set<Action> out;
  const int me = s.to_move();
  for (int c = 0; c < s.num_actions(); ++c) {
    if (!s.is_legal(c) || s.threat_at(c, me) < Threat::kFour) continue;
    State t = s;
    t.apply(c);
    const std::set<Action> blocks = cells(t.five_points(me));
    if (blocks.size() >= 2) {
      out.insert(c);
      continue;
    }
    if (!t.five_points(1 - me).empty()) continue;
    State u = t;
    u.apply(*blocks.begin());
    if (vcf(u, depth - 1)) out.insert(c);
  }
  return out;
}

// The search's VCF against the brute force above: the same verdict at
// the same depth, and a first move the brute force confirms.
TEST(GomokuTactics, VcfSearchAgreesWithBruteForce) {
  int with = 0, without = 0;
  for (std::uint64_t seed = 1000; seed < 1400; ++seed) {
    const State s = random_position(seed, 14 + static_cast<int>(seed % 20));
    if (s.is_terminal() || !s.five_points(0).empty() || !s.five_points(1).empty()) continue;
    const std::set<Action> winning = vcf_moves(s, 3);
    const VcfResult r = find_vcf(s, VcfLimits{3, 10'000'000});
    ASSERT_EQ(r.move.has_value(), !winning.empty()) << "seed " << seed << "\n" << s.to_string();
    if (r.move) {
      EXPECT_TRUE(winning.count(*r.move)) << s.to_string();
    }
    (r.move ? with : without)++;
  }
  std::printf("%d positions with a VCF of up to 3 fours, %d without\n", with, without);
  EXPECT_GT(with, 20);
  EXPECT_GT(without, 20);
}

// A fresh search of `playouts` from `s`: UCT with the game's tactics, or
// without them (pure MCTS).
template <class E = RolloutEvaluator>
SearchSummary search_summary(const State& s, int playouts, std::uint64_t seed,
                             bool game_tactics = true, bool refute_root = true) {
  SearchConfig c;
  if constexpr (E::kGivesPriors) {  // as the threats engine searches
    c.rule = SelectionRule::kPuct;
    c.c_puct = 3.0f;
    c.expand_visits = 0;
  }
  c.seed = seed;
  c.max_memory = std::size_t{256} << 20;
  c.game_tactics = game_tactics;
  c.refute_root = refute_root;
  Mcts<State, E> mcts(c, E{});
  mcts.set_root(s);
  return mcts.search(playouts);
}

Action search(const State& s, int playouts, std::uint64_t seed) {
  return search_summary(s, playouts, seed).best_action();
}

TEST(GomokuTactics, WinsInOneAndBlocksFours) {
  int wins = 0, blocks = 0;
  for (std::uint64_t seed = 1; seed < 400 && (wins < 10 || blocks < 10); ++seed) {
    const State s = random_position(seed, 8 + static_cast<int>(seed % 25));
    if (s.is_terminal()) continue;
    const int me = s.to_move();
    const std::set<Action> mine = cells(s.five_points(me)), theirs = cells(s.five_points(1 - me));
    if (!mine.empty() && wins < 10) {
      EXPECT_TRUE(mine.count(search(s, 100, seed))) << s.to_string();
      ++wins;
    } else if (mine.empty() && theirs.size() == 1 && blocks < 10) {
      EXPECT_EQ(search(s, 100, seed), *theirs.begin()) << s.to_string();
      ++blocks;
    }
  }
  EXPECT_EQ(wins, 10);
  EXPECT_EQ(blocks, 10);
}

TEST(GomokuTactics, FindsWinsByContinuousFours) {
#ifdef NDEBUG
  const int playouts = 20000;
#else
  const int playouts = 5000;  // the sanitizer build: fewer positions, same budget kind
#endif
  int found = 0;
  const int wanted = 6;
  for (std::uint64_t seed = 1000; seed < 3000 && found < wanted; ++seed) {
    const State s = random_position(seed, 14 + static_cast<int>(seed % 20));
    if (s.is_terminal() || !s.five_points(0).empty() || !s.five_points(1).empty()) continue;
    if (vcf(s, 1)) continue;  // a bare open four next move: too easy
    const std::set<Action> winning = vcf_moves(s, 4);
    if (winning.empty()) continue;
    ++found;
    const Action a = search(s, playouts, seed);
    EXPECT_TRUE(winning.count(a)) << "seed " << seed << ": played " << s.action_to_string(a) << "\n"
                                  << s.to_string();
  }
  EXPECT_EQ(found, wanted);
}

// Inside the tree: a move after which the opponent wins by at most two
// fours (the brute force above) is proven lost as soon as the search
// expands it, without playouts down the forced line.
TEST(GomokuTactics, ProvesWinsByFoursInsideTheTree) {
  int positions = 0, checked = 0;
  for (std::uint64_t seed = 3000; seed < 6000 && positions < 6; ++seed) {
    const State s = random_position(seed, 14 + static_cast<int>(seed % 20));
    if (s.is_terminal() || !s.five_points(0).empty() || !s.five_points(1).empty()) continue;
    if (vcf(s, 4)) continue;  // the root's own solver would end the search
    ActionList moves;
    s.search_actions(moves);
    std::set<Action> losing;
    for (const Action m : moves) {
      State t = s;
      t.apply(m);
      if (!t.is_terminal() && vcf(t, 2)) losing.insert(m);
    }
    if (losing.empty() || losing.size() == moves.size()) continue;
    ++positions;
    for (const ChildInfo& child : search_summary(s, 3000, seed).children) {
      if (!losing.count(child.action) || child.visits < 2) continue;  // not expanded
      ++checked;
      EXPECT_EQ(child.proven, -1) << "seed " << seed << ": " << s.action_to_string(child.action)
                                  << " loses by fours\n"
                                  << s.to_string();
    }
  }
  EXPECT_EQ(positions, 6);
  EXPECT_GT(checked, 20);
}

State play(std::initializer_list<const char*> moves) {
  State s(Rules{});
  for (const char* m : moves) s.apply(*s.parse_action(m));
  return s;
}

// The threats engine (PUCT on the patterns' priors): a double three is a
// win by threats its root proves at once; an open three is met by one of
// its defences, which are all the root expands.
TEST(GomokuTactics, ThreatsEnginePlaysTheDoubleThreeAndMeetsAThree) {
  const State fork = play({"h8", "a15", "i8", "o15", "j9", "a1", "j10", "o1"});
  const SearchSummary won = search_summary<HeuristicPriorRolloutEvaluator>(fork, 200, 5);
  EXPECT_EQ(fork.action_to_string(won.best_action()), "j8");
  EXPECT_EQ(won.root_proven, 1);
  const State three = play({"h8", "a1", "i8", "b1", "k8", "c1", "o15"});
  const SearchSummary met = search_summary<HeuristicPriorRolloutEvaluator>(three, 300, 5);
  std::set<std::string> expanded;
  for (const ChildInfo& c : met.children) expanded.insert(three.action_to_string(c.action));
  EXPECT_EQ(expanded, (std::set<std::string>{"d1", "e1", "g8", "j8", "l8"}));
  EXPECT_TRUE(expanded.count(three.action_to_string(met.best_action())));
}

// Whether the opponent of the mover has a forced win after `m`, as the
// game's solver sees it (itself checked against brute force on small boards).
bool refuted(const State& s, Action m) {
  State t = s;
  t.apply(m);
  return !t.is_terminal() && t.forced_win().has_value();
}

// Positions from games lost to a stronger engine, at the move that let it
// force a win: only one or two of the moves the search considers leave the
// opponent no win by fours or threats. Unchecked, both engines play a
// refuted move; with the root check, a move the solver cannot refute, and
// every root child marked lost is refuted.
TEST(GomokuTactics, TheRootMoveIsCheckedForTheOpponentsForcedWin) {
  const State positions[] = {
      play({"h8", "g8", "h6", "j8", "h7", "h5", "g7"}),
      play({"h8", "g7", "f10", "e6", "g10", "h7", "g9", "i7", "f7"}),
      play({"h8", "g7", "i10", "f8", "i11", "h6", "e9", "i7", "i9", "i5", "j4", "i8"}),
  };
  int unchecked_refuted = 0;
  for (const State& s : positions) {
    ActionList moves;
    s.search_actions(moves);
    int safe = 0;
    for (Action m : moves) safe += !refuted(s, m);
    ASSERT_GE(safe, 1) << s.to_string();
    ASSERT_LE(safe, 2) << s.to_string();
    for (const bool threats : {false, true}) {
      const auto summary = [&](bool refute) {
        return threats ? search_summary<HeuristicPriorRolloutEvaluator>(s, 2000, 3, true, refute)
                       : search_summary(s, 2000, 3, true, refute);
      };
      const SearchSummary checked = summary(true);
      EXPECT_FALSE(refuted(s, checked.best_action()))
          << (threats ? "threats" : "uct") << " plays a refuted "
          << s.action_to_string(checked.best_action()) << "\n"
          << s.to_string();
      int lost = 0;
      for (const ChildInfo& c : checked.children)
        if (c.proven < 0) {
          ++lost;
          EXPECT_TRUE(refuted(s, c.action)) << s.action_to_string(c.action);
        }
      EXPECT_GE(lost, 1);
      unchecked_refuted += refuted(s, summary(false).best_action());
    }
  }
  EXPECT_GE(unchecked_refuted, 4);  // of 6: the check has teeth
}

// Pure MCTS, the yardstick, knows none of this: facing a four it expands
// every empty cell, where the tactical search expands the one block.
TEST(GomokuTactics, PureMctsExpandsEveryEmptyCellWhereTacticsExpandTheBlock) {
  int checked = 0;
  for (std::uint64_t seed = 1; seed < 400 && checked < 3; ++seed) {
    const State s = random_position(seed, 8 + static_cast<int>(seed % 25));
    if (s.is_terminal()) continue;
    const int me = s.to_move();
    if (!s.five_points(me).empty() || s.five_points(1 - me).size() != 1) continue;
    ++checked;
    EXPECT_EQ(search_summary(s, 50, seed).children.size(), 1u);
    EXPECT_EQ(search_summary<UniformRolloutEvaluator>(s, 50, seed, false).children.size(),
              static_cast<std::size_t>(s.num_actions() - s.stones()));
  }
  EXPECT_EQ(checked, 3);
}

}  // namespace
}  // namespace arbor::gomoku
