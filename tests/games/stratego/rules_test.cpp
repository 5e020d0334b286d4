// Stratego-lite rules from hand-set positions, and the determinization
// against exact counting: every dealt state agrees with the observation,
// and each hidden piece's rank follows the distribution found by
// enumerating every consistent deal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "games/stratego/belief.h"
#include "games/stratego/state.h"

namespace arbor::stratego {
namespace {

Action move(const State& s, const char* text) {
  const auto a = s.parse_action(text);
  EXPECT_TRUE(a.has_value()) << text;
  EXPECT_TRUE(a && s.is_legal(*a)) << text << "\n" << s.to_string();
  return a.value_or(0);
}

std::vector<std::string> moves_of(const State& s) {
  ActionList moves;
  s.legal_actions(moves);
  std::vector<std::string> out;
  for (Action a : moves) out.push_back(s.action_to_string(a));
  std::sort(out.begin(), out.end());
  return out;
}

bool has(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// A board with two pieces facing each other on c3 (Red) and c4 (Blue), the
// flags in the corners behind bombs' reach.
State duel(const char* red, const char* blue) {
  std::string b =
      "bF . . . . . "
      ". . . . . . "
      ". ~ " +
      std::string(blue) +
      " . ~ . "
      ". ~ " +
      std::string(red) +
      " . ~ . "
      ". . . . . . "
      ". . . . . rF";
  return State::from_board(b);
}

TEST(StrategoRules, SetupsAndTheirErrors) {
  const State s = State::from_setups("FB.2M3.S2G..", "FB.2M3.S2G..");
  EXPECT_EQ(s.at(0).rank, kFlag);     // a1
  EXPECT_EQ(s.at(4).rank, kMarshal);  // e1
  EXPECT_EQ(s.at(35).rank, kFlag);    // f6: Blue's back row from Blue's left
  EXPECT_EQ(s.at(35).owner, 1);
  EXPECT_THROW(State::from_setups("FB.2M3.S2G.", "FB.2M3.S2G.."), std::invalid_argument);
  EXPECT_THROW(State::from_setups("FB.2M3.S2GG.", "FB.2M3.S2G.."), std::invalid_argument);
  EXPECT_THROW(State::from_setups("FB.2M3.S2X..", "FB.2M3.S2G.."), std::invalid_argument);
  Rng rng(3);
  for (int i = 0; i < 50; ++i) EXPECT_NO_THROW(State::check_setup(State::random_setup(rng)));
}

TEST(StrategoRules, GuardedSetupsHideTheFlagBehindAPiece) {
  Rng rng(11);
  std::array<int, kSize> flag_columns{};
  int exposed_uniform = 0;
  for (int i = 0; i < 400; ++i) {
    const std::string g = State::random_setup(rng, State::Setups::kGuarded);
    ASSERT_NO_THROW(State::check_setup(g));
    const auto flag = g.find('F');
    ASSERT_LT(flag, static_cast<std::size_t>(kSize)) << g;  // the back row
    EXPECT_NE(g[flag + kSize], '.') << g;                   // a piece in front of it
    ++flag_columns[flag];
    const std::string u = State::random_setup(rng);
    const auto uf = u.find('F');
    if (uf >= static_cast<std::size_t>(kSize) || u[uf + kSize] == '.') ++exposed_uniform;
  }
  // Every column of the back row holds it (expected 66.7 each; 30 is 4.9
  // standard deviations below), and a uniform setup often leaves it open.
  for (int n : flag_columns) EXPECT_GT(n, 30);
  EXPECT_GT(exposed_uniform, 100);
}

TEST(StrategoPlayout, TakesTheFlagThenTheBestCaptureAndKeepsItsPieces) {
  ActionList moves;
  // The Scout on a2 reaches Blue's Flag; the Marshal could take the General.
  const State flag = State::from_board(
      "bF . . . . . "
      ". . . . . . "
      ". ~ . . ~ . "
      ". ~ . bG ~ . "
      "r2 . . rM bB . "
      "rF . . . . .");
  // No Flag in reach: the General (8) rather than the Bomb, which kills.
  const State capture = State::from_board(
      "bF . . . . . "
      ". . . . . . "
      ". ~ . . ~ . "
      ". ~ . bG ~ . "
      ". . . rM bB . "
      "rF . . . . .");
  // The Scout next to the Marshal: any move but the attack.
  const State quiet = State::from_board(
      "bF . . . . . "
      ". . . . . . "
      ". ~ . . ~ . "
      ". ~ bM . ~ . "
      ". . r2 . . . "
      "rF . . . . .");
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    Rng rng(seed);
    flag.legal_actions(moves);
    EXPECT_EQ(flag.action_to_string(flag.playout_action(moves, rng)), "a2-a6");
    capture.legal_actions(moves);
    EXPECT_EQ(capture.action_to_string(capture.playout_action(moves, rng)), "d2-d3");
    quiet.legal_actions(moves);
    const Action a = quiet.playout_action(moves, rng);
    EXPECT_TRUE(quiet.is_legal(a));
    EXPECT_NE(quiet.action_to_string(a), "c2-c3");
  }
}

// A Red Scout on b1 between its Bomb and the open first row, a Blue Miner on c2.
State scout_on_b1() {
  return State::from_board(
      "bF . . . . . "
      ". . . . . . "
      ". ~ . . ~ . "
      ". ~ . . ~ . "
      ". . b3 . . . "
      "rB r2 . . . rF");
}

// Each side's Miner in a corner, free to shuttle.
State miners_in_corners() {
  return State::from_board(
      "bF . . . . b3 "
      ". . . . . . "
      ". ~ . . ~ . "
      ". ~ . . ~ . "
      ". . . . . . "
      "r3 . . . . rF");
}

TEST(StrategoRules, StepsSlidesLakesAndFixedPieces) {
  const State s = scout_on_b1();
  const auto m = moves_of(s);
  // The Scout on b1 slides right to c1..e1 and up b2; b3 is a lake.
  EXPECT_EQ(m, (std::vector<std::string>{"b1-b2", "b1-c1", "b1-d1", "b1-e1"}));
  const State t = State::from_board(
      "bF . . . . . "
      ". . . . . . "
      ". ~ . . ~ . "
      ". ~ . . ~ . "
      ". . . . . . "
      "rB . r2 . b3 rF");
  const auto m2 = moves_of(t);
  // Up the open c file to c6; right along row 1 to d1, then the attack on e1.
  for (const char* want : {"c1-c2", "c1-c3", "c1-c6", "c1-b1", "c1-d1", "c1-e1"})
    EXPECT_TRUE(has(m2, want)) << want;
  EXPECT_FALSE(has(m2, "c1-f1"));  // past the Miner: no
}

TEST(StrategoRules, TheMirrorTakesEachFileToItsOpposite) {
  const State s = scout_on_b1();
  const State mirror = State::from_board(
      ". . . . . bF "
      ". . . . . . "
      ". ~ . . ~ . "
      ". ~ . . ~ . "
      ". . . b3 . . "
      "rF . . . r2 rB");
  ASSERT_EQ(s.num_symmetries(), 2);
  EXPECT_EQ(s.transformed(0), s);
  EXPECT_EQ(s.transformed(1), mirror);
  EXPECT_EQ(mirror.transformed(1), s);
  EXPECT_EQ(moves_of(mirror), (std::vector<std::string>{"e1-b1", "e1-c1", "e1-d1", "e1-e2"}));
  EXPECT_EQ(s.action_to_string(s.symmetry_action(1, move(s, "b1-d1"))), "e1-c1");
  EXPECT_EQ(s.action_to_string(s.symmetry_action(1, move(s, "b1-b2"))), "e1-e2");

  // The shuttle count and the last moves go along: the mirrored game
  // forbids the mirrored fourth shuttle.
  State a = miners_in_corners();
  State b = a.transformed(1);
  for (const char* m : {"a1-a2", "f6-f5", "a2-a1", "f5-f6", "a1-a2", "f6-f5"}) {
    const Action x = move(a, m);
    a.apply(x);
    b.apply(move(b, a.action_to_string(a.symmetry_action(1, x)).c_str()));
    ASSERT_EQ(b, a.transformed(1)) << m;
  }
  EXPECT_FALSE(has(moves_of(b), "f2-f1"));
  EXPECT_TRUE(has(moves_of(b), "f2-f3"));

  // A random game and its mirror, move by move, to the same result.
  Rng rng(7);
  State game = State::random(rng, State::Setups::kGuarded), image = game.transformed(1);
  ActionList legal;
  while (!game.is_terminal()) {
    game.legal_actions(legal);
    const Action x = legal[rng.uniform(static_cast<std::uint32_t>(legal.size()))];
    ASSERT_TRUE(image.is_legal(game.symmetry_action(1, x)));
    image.apply(game.symmetry_action(1, x));
    game.apply(x);
    ASSERT_EQ(image, game.transformed(1)) << "ply " << game.ply();
  }
  EXPECT_TRUE(image.is_terminal());
  EXPECT_EQ(image.returns(), game.returns());
}

TEST(StrategoRules, CombatTable) {
  struct Case {
    const char *red, *blue;
    const char* left_on_c4;  // what stands on c4 afterwards ("" empty)
    bool red_left_on_c3;
  };
  const Case cases[] = {
      {"rM", "bG", "rM", false}, {"rG", "bM", "bM", false}, {"r2", "b2", "", false},
      {"rS", "bM", "rS", false}, {"rM", "bS", "rM", false}, {"r3", "bB", "r3", false},
      {"rM", "bB", "bB", false}, {"rS", "b2", "b2", false},
  };
  for (const Case& c : cases) {
    State s = duel(c.red, c.blue);
    s.apply(move(s, "c3-c4"));
    const Piece& p = s.at(3 * kSize + 2);
    const std::string got = p.owner < 0 ? "" : std::string(p.owner == 0 ? "r" : "b") + "?";
    EXPECT_EQ(got.empty(), std::string(c.left_on_c4).empty()) << c.red << " x " << c.blue;
    if (p.owner >= 0) {
      EXPECT_EQ(p.owner == 0 ? 'r' : 'b', c.left_on_c4[0]) << c.red << " x " << c.blue;
      EXPECT_TRUE(p.revealed);  // the survivor is known to both
      const std::map<char, Rank> letter = {{'M', kMarshal}, {'G', kGeneral}, {'3', kMiner},
                                           {'2', kScout},   {'S', kSpy},     {'B', kBomb}};
      EXPECT_EQ(p.rank, letter.at(c.left_on_c4[1])) << c.red << " x " << c.blue;
    }
    EXPECT_EQ(s.at(2 * kSize + 2).owner, -1);  // the attacker left c3 in every case
  }
  // Taking the Flag ends the game.
  State s = State::from_board(
      "b3 . . . . . "
      ". . . . . . "
      ". ~ bF . ~ . "
      ". ~ r2 . ~ . "
      ". . . . . . "
      ". . . . . rF");
  s.apply(move(s, "c3-c4"));
  EXPECT_TRUE(s.is_terminal());
  EXPECT_EQ(s.winner(), 0);  // the flag taken
}

TEST(StrategoRules, RevealsAndMovedFlags) {
  State s = State::from_board(
      "bF . . . . . "
      ". . . . . . "
      ". ~ . . ~ . "
      ". ~ . . ~ . "
      ". . . . . b3 "
      "rB r2 r3 . . rF");
  s.apply(move(s, "b1-b2"));  // one square: still hidden, but known to move
  EXPECT_FALSE(s.at(kSize + 1).revealed);
  EXPECT_TRUE(s.at(kSize + 1).moved);
  s.apply(move(s, "f2-e2"));
  s.apply(move(s, "b2-d2"));  // two squares: only a Scout does that
  EXPECT_TRUE(s.at(kSize + 3).revealed);
  const Observation blue = s.observation(1);
  EXPECT_EQ(blue.cells[kSize + 3].rank, kScout);
  EXPECT_EQ(blue.cells[2].rank, kNoRank);  // the Miner on c1 stays hidden
}

TEST(StrategoRules, ShuttlingIsCappedAtThreeMoves) {
  State s = miners_in_corners();
  const char* red[] = {"a1-a2", "a2-a1", "a1-a2"};
  const char* blue[] = {"f6-f5", "f5-f6", "f6-f5"};
  for (int i = 0; i < 3; ++i) {
    s.apply(move(s, red[i]));
    s.apply(move(s, blue[i]));
  }
  EXPECT_FALSE(has(moves_of(s), "a2-a1"));  // a fourth shuttle move
  EXPECT_TRUE(has(moves_of(s), "a2-a3"));
}

TEST(StrategoRules, NoMoveLosesAndThePlyLimitDraws) {
  // Red has only its Flag and a Bomb: no move, Red loses at once.
  const State stuck = State::from_board(
      "bF . . . . b3 "
      ". . . . . . "
      ". ~ . . ~ . "
      ". ~ . . ~ . "
      ". . . . . . "
      "rB . . . . rF");
  EXPECT_TRUE(stuck.is_terminal());
  EXPECT_EQ(stuck.winner(), 1);
  const State both = State::from_board(
      "bF . . . . bB "
      ". . . . . . "
      ". ~ . . ~ . "
      ". ~ . . ~ . "
      ". . . . . . "
      "rB . . . . rF");
  EXPECT_TRUE(both.is_terminal());
  EXPECT_EQ(both.returns(), kDraw);
  Rng rng(5);
  State s = State::random(rng);
  int plies = 0;
  ActionList m;
  while (!s.is_terminal()) {
    s.legal_actions(m);
    s.apply(m[rng.uniform(static_cast<std::uint32_t>(m.size()))]);
    ++plies;
  }
  EXPECT_LE(plies, kMaxPlies);
}

using Marginals = std::map<int, std::map<int, double>>;  // cell -> rank -> chance

// Every way to give the unknown enemy pieces the ranks not yet seen; under
// the guarded prior, only those with the Flag on the setup's back row
// behind a piece.
// With `weight`, each way counts weight[Bomb's square] * weight[Flag's].
// With `piece_weight`, each way counts the product over pieces of
// piece_weight(square, rank).
Marginals exact_marginals(const Observation& o, State::Setups prior = State::Setups::kUniform,
                          const std::array<double, kCells>* weight = nullptr,
                          const std::function<double(int, int)>& piece_weight = nullptr) {
  const int enemy = 1 - o.player;
  std::vector<int> cells;
  std::vector<int> ranks;
  std::array<int, 13> left{};
  for (Rank r : kArmy) ++left[static_cast<std::size_t>(r)];
  for (int r = 0; r < 13; ++r)
    left[static_cast<std::size_t>(r)] -=
        o.captured[static_cast<std::size_t>(enemy)][static_cast<std::size_t>(r)];
  for (int c = 0; c < kCells; ++c) {
    const Piece& p = o.cells[static_cast<std::size_t>(c)];
    if (p.owner != enemy) continue;
    if (p.rank != kNoRank)
      --left[static_cast<std::size_t>(p.rank)];
    else
      cells.push_back(c);
  }
  for (int r = 0; r < 13; ++r)
    for (int k = 0; k < left[static_cast<std::size_t>(r)]; ++k) ranks.push_back(r);
  std::sort(ranks.begin(), ranks.end());
  Marginals count;
  double total = 0;
  do {  // distinct permutations of the multiset: each labelling once
    bool ok = true;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      ok = ok && !(o.cells[static_cast<std::size_t>(cells[i])].moved &&
                   (ranks[i] == kBomb || ranks[i] == kFlag));
      if (prior == State::Setups::kGuarded && ranks[i] == kFlag) {
        const int back = enemy == 0 ? 0 : kSize - 1, front = enemy == 0 ? 1 : kSize - 2;
        ok = ok && cells[i] / kSize == back &&
             (o.setup_cells >> (front * kSize + cells[i] % kSize) & 1);
      }
    }
    if (!ok) continue;
    double w = 1;
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (weight != nullptr && (ranks[i] == kBomb || ranks[i] == kFlag))
        w *= (*weight)[static_cast<std::size_t>(cells[i])];
    if (piece_weight)
      for (std::size_t i = 0; i < cells.size(); ++i) w *= piece_weight(cells[i], ranks[i]);
    total += w;
    for (std::size_t i = 0; i < cells.size(); ++i) count[cells[i]][ranks[i]] += w;
  } while (std::next_permutation(ranks.begin(), ranks.end()));
  for (auto& [cell, m] : count)
    for (auto& [rank, n] : m) n /= total;
  return count;
}

// 40,000 deals by `deal`: each agrees with the observation, and each hidden
// piece's ranks come as often as `exact` says. Returns the frequencies.
Marginals expect_deals_follow(const Observation& o, const Marginals& exact, std::uint64_t seed,
                              const std::function<State(Rng&)>& deal) {
  Rng rng(seed);
  Marginals seen;
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const State d = deal(rng);
    EXPECT_EQ(d.observation(o.player), o);
    for (const auto& [cell, m] : exact) seen[cell][d.at(cell).rank] += 1.0 / n;
  }
  for (const auto& [cell, m] : exact)
    for (const auto& [rank, p] : m)
      EXPECT_NEAR(seen[cell][rank], p, 0.012) << "cell " << cell << " rank " << rank;
  return seen;
}

// The guarded study's board: Blue's front row began on a5, b5 and d5, Red's
// on a2 and e2, so a guarded setup can have put Blue's Flag on a6, b6 or d6
// (f6 had no piece in front) and Red's on a1 or e1. A Blue Scout was lost.
constexpr const char* kGuardedStudyBoard =
    "bF b2 . bB . bS "
    "b3 bM . bG . . "
    ". ~ . . ~ . "
    ". ~ . . ~ . "
    "rM . . . rS . "
    "r2 r3 . . . rF";

// Red's view after the General has stepped off d5, which d6 keeps as
// guarded.
Observation guarded_study() {
  State s = State::from_board(kGuardedStudyBoard);
  s.apply(move(s, "b1-c1"));
  s.apply(move(s, "d5-d4"));
  return s.observation(0);
}

// Blue with six pieces left (its Scout lost) against five Red ones: the
// board of the deal and belief tests.
constexpr const char* kSixBluePieces =
    "bF b2 . . . bB "
    ". . b3 . . bM "
    ". ~ . bG ~ . "
    ". ~ . . ~ . "
    "rM . . . rS . "
    "r2 r3 . . . rF";

TEST(StrategoDeal, SamplesAgreeAndFollowTheExactMarginals) {
  // Blue (the enemy) has six pieces left, one revealed (its General), two
  // moved (so neither Bomb nor Flag), three unmoved; the Scout was lost.
  State s = State::from_board(kSixBluePieces);
  s = [&] {
    State t = s;
    t.apply(move(t, "b1-c1"));
    t.apply(move(t, "c5-c4"));  // moved
    t.apply(move(t, "c1-b1"));
    t.apply(move(t, "f5-f4"));  // moved
    return t;
  }();
  const Observation o = s.observation(0);
  const auto exact = exact_marginals(o);
  expect_deals_follow(o, exact, 77, [&o](Rng& rng) { return State::deal(o, rng); });
  // Moved pieces are never dealt a Bomb or Flag.
  EXPECT_EQ(exact.at(3 * kSize + 2).count(kBomb), 0u);
}

TEST(StrategoDeal, AGuardedPriorKeepsTheFlagBehindAPieceAndFollowsItsMarginals) {
  const Observation o = guarded_study();
  const auto exact = exact_marginals(o, State::Setups::kGuarded);
  // Three squares can hold the Flag, the unguarded f6 and the front row never.
  const int a6 = 5 * kSize, b6 = a6 + 1, d6 = a6 + 3, f6 = a6 + 5;
  EXPECT_EQ(exact.at(f6).count(kFlag), 0u);
  EXPECT_EQ(exact.at(4 * kSize).count(kFlag), 0u);
  EXPECT_GT(exact.at(d6).at(kFlag), 0.0);
  Marginals seen = expect_deals_follow(
      o, exact, 78, [&o](Rng& rng) { return State::deal(o, rng, State::Setups::kGuarded); });
  EXPECT_NEAR(seen[a6][kFlag] + seen[b6][kFlag] + seen[d6][kFlag], 1.0, 1e-9);
  // The uniform deal of the same observation puts it on f6 as often as on a6.
  const auto uniform = exact_marginals(o);
  EXPECT_NEAR(uniform.at(f6).at(kFlag), uniform.at(a6).at(kFlag), 1e-12);
}

TEST(StrategoDeal, WeightsOnTheFixedPiecesFollowTheWeightedMarginals) {
  // The guarded test's observation, with the Bomb and Flag weighted by
  // square: every weighted labelling counted, against 40,000 deals.
  const Observation o = guarded_study();
  std::array<double, kCells> w;
  w.fill(1.0);
  const int a6 = 5 * kSize, b6 = a6 + 1, d6 = a6 + 3, f6 = a6 + 5;
  w[a6] = 6, w[b6] = 0.5, w[d6] = 2, w[f6] = 3, w[4 * kSize] = 0.25;
  for (const auto prior : {State::Setups::kUniform, State::Setups::kGuarded}) {
    expect_deals_follow(o, exact_marginals(o, prior, &w), 79,
                        [&](Rng& rng) { return State::deal(o, rng, prior, &w); });
  }
  // Weighted, a6 holds the Flag more often than uniformly.
  EXPECT_GT(exact_marginals(o, State::Setups::kGuarded, &w).at(a6).at(kFlag),
            exact_marginals(o, State::Setups::kGuarded).at(a6).at(kFlag) + 0.1);
}

// The wider set's planes, whose first 32 are the observation's.
std::vector<float> planes_of(const State& s) {
  std::vector<float> planes(static_cast<std::size_t>(State::kPlanesWithFlags * kCells));
  s.encode_as(State::kPlanesWithFlags, planes);
  return planes;
}

// The cells where `plane` is set, and the value of a constant plane.
std::vector<int> cells_on(const std::vector<float>& planes, int plane) {
  std::vector<int> out;
  for (int c = 0; c < kCells; ++c)
    if (planes[static_cast<std::size_t>(plane * kCells + c)] != 0.0f) out.push_back(c);
  return out;
}
float constant(const std::vector<float>& planes, int plane) {
  const float v = planes[static_cast<std::size_t>(plane * kCells)];
  for (int c = 1; c < kCells; ++c)
    EXPECT_EQ(planes[static_cast<std::size_t>(plane * kCells + c)], v) << "plane " << plane;
  return v;
}

TEST(StrategoPlanes, AHandSetCombatGivesEachSideWhatItSees) {
  // Red's Marshal on c3 (cell 14) faces a Blue Scout on c4 (cell 20); the
  // Flags on f1 (5) and a6 (30); every other piece is lost already.
  State s = duel("rM", "b2");
  std::vector<float> red = planes_of(s);
  EXPECT_EQ(cells_on(red, 0), std::vector<int>{14});         // own Marshal
  EXPECT_EQ(cells_on(red, 6), std::vector<int>{5});          // own Flag
  EXPECT_EQ(cells_on(red, 15), (std::vector<int>{20, 30}));  // unknown, never moved
  EXPECT_TRUE(cells_on(red, 14).empty());
  EXPECT_EQ(cells_on(red, 29), (std::vector<int>{13, 16, 19, 22}));  // the lakes
  // Blue's unseen ranks: one Scout of two, the Flag; the rest were lost.
  const float unseen[7] = {0, 0, 0, 0.5f, 0, 0, 1};
  for (int k = 0; k < 7; ++k) EXPECT_EQ(constant(red, 22 + k), unseen[k]) << k;
  EXPECT_EQ(constant(red, 30), 1.0f);
  EXPECT_EQ(constant(red, 31), 0.0f);
  for (int plane : {16, 17, 18, 19, 20, 21}) EXPECT_TRUE(cells_on(red, plane).empty()) << plane;
  s.apply(move(s, "c3-c4"));  // the Marshal takes the Scout: both revealed
  const std::vector<float> blue = planes_of(s);
  EXPECT_EQ(cells_on(blue, 6), std::vector<int>{30});   // Blue's own Flag, all it has
  EXPECT_EQ(cells_on(blue, 7), std::vector<int>{20});   // the enemy Marshal, revealed
  EXPECT_EQ(cells_on(blue, 15), std::vector<int>{5});   // Red's Flag, unknown to Blue
  EXPECT_EQ(cells_on(blue, 20), std::vector<int>{14});  // the enemy's last move
  EXPECT_EQ(cells_on(blue, 21), std::vector<int>{20});
  EXPECT_TRUE(cells_on(blue, 18).empty());
  const float red_unseen[7] = {0, 0, 0, 0, 0, 0, 1};
  for (int k = 0; k < 7; ++k) EXPECT_EQ(constant(blue, 22 + k), red_unseen[k]) << k;
  EXPECT_EQ(constant(blue, 30), 0.0f);
  EXPECT_EQ(constant(blue, 31), 1.0f / kMaxPlies);
}

// On the guarded study's board, as play moves the pieces that stood in front.
TEST(StrategoPlanes, TheSquaresAGuardedSetupCanHideEachFlagOnOutlastThePiecesInFront) {
  State s = State::from_board(kGuardedStudyBoard);
  const int a1 = 0, a6 = 5 * kSize, b6 = a6 + 1, d6 = a6 + 3;
  const auto check = [&](const std::string& when) {
    const std::vector<float> planes = planes_of(s);
    const bool red = s.to_move() == 0;
    // The enemy's candidates, then the mover's own pieces the enemy could
    // take for the Flag: Red's Flag on f1 is not one (f2 began empty).
    const std::vector<int> blue_squares{a6, b6, d6}, red_squares{a1};
    EXPECT_EQ(cells_on(planes, 32), red ? blue_squares : red_squares) << when;
    EXPECT_EQ(cells_on(planes, 33), red ? red_squares : blue_squares) << when;
    // A net of the observation's 32 planes reads the same planes less these.
    std::vector<float> first(static_cast<std::size_t>(State::kPlanes * kCells));
    s.encode(first);
    EXPECT_TRUE(std::equal(first.begin(), first.end(), planes.begin())) << when;
  };
  check("at the start, Red to move");
  s.apply(move(s, "a2-a3"));
  check("Red's piece in front of a1 gone, Blue to move");
  s.apply(move(s, "a5-a4"));
  s.apply(move(s, "b1-c1"));
  s.apply(move(s, "b5-c5"));
  s.apply(move(s, "e2-d2"));
  check("Blue's pieces in front of a6 and b6 gone, Blue to move");
  // A piece that moves is neither Bomb nor Flag: Red's a1 Scout leaves.
  s.apply(move(s, "b6-b5"));
  s.apply(move(s, "a1-a2"));
  const std::vector<float> blue = planes_of(s);
  EXPECT_TRUE(cells_on(blue, 32).empty());
  EXPECT_EQ(cells_on(blue, 33), (std::vector<int>{a6, d6}));  // b6's Scout moved
  EXPECT_EQ(State::feature_planes("observation"), 32);
  EXPECT_EQ(State::feature_planes("observation-flags"), 34);
  EXPECT_EQ(State::feature_planes("ladders"), 0);
}

// Hidden ranks never reach the planes: every state dealt from the mover's
// observation (other ranks behind the enemy's unknown pieces) encodes to
// the same planes as the true state (both sets: the wider holds the
// observation's), over positions from random games.
TEST(StrategoPlanes, DealsOfTheSameObservationEncodeAlike) {
  Rng rng(2024);
  int positions = 0, differing_deals = 0;
  for (int game = 0; game < 12; ++game) {
    State s = State::random(rng, game % 2 ? State::Setups::kGuarded : State::Setups::kUniform);
    const int plies = 6 * game;
    ActionList moves;
    for (int ply = 0; ply <= plies && !s.is_terminal(); ++ply) {
      if (ply % 6 == 0) {
        const int mover = s.to_move();
        const Observation o = s.observation(mover);
        const std::vector<float> planes = planes_of(s);
        ++positions;
        for (int k = 0; k < 6; ++k) {
          const State dealt = State::deal(o, rng);
          ASSERT_EQ(dealt.observation(mover), o);
          differing_deals += !(dealt == s);
          EXPECT_EQ(planes_of(dealt), planes) << "game " << game << " ply " << ply;
        }
      }
      s.legal_actions(moves);
      s.apply(s.playout_action(moves, rng));
    }
  }
  EXPECT_GE(positions, 40);
  EXPECT_GE(differing_deals, 200);  // the deals did hide other ranks
}

TEST(StrategoBelief, PiecesThatCouldStepAndStayedStillLookFixed) {
  // Blue's Flag on a6 is boxed in by its Bomb and Marshal, which could
  // both step; Blue moves only its Scout. At each of its three turns three
  // pieces could step, of which 2 x 2/3 hidden fixed ones are expected, so
  // n = 5/3 and each piece passed over gains odds 1 / (1 - 3/5) = 2.5.
  State s = State::from_board(
      "bF bB . . . b2 "
      "bM . . . . . "
      ". ~ . . ~ . "
      ". ~ . . ~ . "
      ". . . . . . "
      "rM . . . . rF");
  StillnessBelief belief;
  const int a6 = 5 * kSize, b6 = a6 + 1, a5 = 4 * kSize;
  belief.observe(s.observation(0));
  for (const char* moves : {"a1-b1 f6-f5", "b1-a1 f5-f4", "a1-b1 f4-f5"}) {
    const std::string m(moves);
    s.apply(move(s, m.substr(0, 5).c_str()));
    s.apply(move(s, m.substr(6, 5).c_str()));
    belief.observe(s.observation(0));
    belief.observe(s.observation(0));  // the same observation again: no new evidence
  }
  EXPECT_NEAR(belief.weights()[b6], std::pow(2.5, 3), 1e-9);
  EXPECT_NEAR(belief.weights()[a5], std::pow(2.5, 3), 1e-9);
  EXPECT_DOUBLE_EQ(belief.weights()[a6], 1.0);  // it never could have moved
  EXPECT_DOUBLE_EQ(belief.weights()[5 * kSize + 5], 1.0);

  // The Marshal steps at last: known mobile, its odds are gone. The Bomb
  // and the Scout could step, one of them expected fixed: n = 2.
  s.apply(move(s, "b1-b2"));
  s.apply(move(s, "a5-a4"));
  belief.observe(s.observation(0));
  EXPECT_DOUBLE_EQ(belief.weights()[a5], 1.0);
  EXPECT_NEAR(belief.weights()[b6], std::pow(2.5, 3) * 2, 1e-9);

  // A deal from an earlier ply is a new game.
  belief.observe(State::from_board("bF bB . . . b2 "
                                   "bM . . . . . "
                                   ". ~ . . ~ . "
                                   ". ~ . . ~ . "
                                   ". . . . . . "
                                   "rM . . . . rF")
                     .observation(0));
  EXPECT_DOUBLE_EQ(belief.weights()[b6], 1.0);
}

// The belief's marginals are `exact` (every rank, the impossible ones at
// 0), and its draws follow them.
void expect_belief_is(const ConductBelief& belief, const Observation& o, const Marginals& exact,
                      std::uint64_t seed) {
  const auto marginals = belief.marginals();
  for (const auto& [cell, m] : exact)
    for (int r = 0; r < RankDealer::kRanks; ++r) {
      const auto it = m.find(rank_of_index(r));
      EXPECT_NEAR(marginals[static_cast<std::size_t>(cell)][static_cast<std::size_t>(r)],
                  it == m.end() ? 0.0 : it->second, 1e-12)
          << "cell " << cell << " rank " << r;
    }
  expect_deals_follow(o, exact, seed, [&](Rng& rng) { return belief.deal(o, rng); });
}

// The conduct belief with every likelihood 1 is the exact deal: its
// marginals are the enumeration's, and its draws follow them.
TEST(StrategoConductBelief, AFlatTableDealsAsTheExactDeal) {
  const Observation o = guarded_study();
  for (const auto prior : {State::Setups::kUniform, State::Setups::kGuarded}) {
    ConductBelief belief;
    belief.observe(o, prior);
    expect_belief_is(belief, o, exact_marginals(o, prior), 80);
  }
}

// With a table of likelihoods, every labelling counts the product of its
// pieces' likelihoods for their conduct classes: the marginals match the
// weighted enumeration exactly, and the draws follow them.
TEST(StrategoConductBelief, EachPieceWeighsByTheLikelihoodOfItsConduct) {
  // Blue's pieces have done different things: c5 stepped twice forward,
  // f5 once, the rest never moved.
  State s = State::from_board(kSixBluePieces);
  const Observation start = s.observation(0);
  ConductBelief::Table table;
  Rng rng(12);
  for (auto& row : table)
    for (double& x : row) x = 0.05 + rng.uniform_double();
  ConductBelief belief(table);
  belief.observe(start, State::Setups::kGuarded);
  for (const char* m : {"b1-c1", "c5-c4", "c1-b1", "c4-c3", "b1-c1", "f5-f4"}) {
    s.apply(move(s, m));
    if (s.to_move() == 0) belief.observe(s.observation(0), State::Setups::kGuarded);
  }
  const Observation o = s.observation(0);
  const int c3 = 2 * kSize + 2;
  EXPECT_EQ(belief.tracker().at(c3).moves, 2);
  EXPECT_EQ(belief.tracker().at(c3).advance, 2);
  EXPECT_FALSE(belief.tracker().at(c3).retreated);
  const auto weight = [&](int cell, int rank) {
    const int k = ConductTracker::conduct_class(belief.tracker().at(cell), o.ply);
    return table[static_cast<std::size_t>(k)]
                [static_cast<std::size_t>(rank_index(static_cast<Rank>(rank)))];
  };
  expect_belief_is(belief, o, exact_marginals(o, State::Setups::kGuarded, nullptr, weight), 81);
}

// What the tracker carries: steps, the farthest advance, contact, retreat,
// and the back row a piece set up on, moving with the piece.
TEST(StrategoConductBelief, TheTrackerFollowsEachPiece) {
  State s = State::from_board(
      "bF . . . . bB "
      ". . bM . . . "
      ". ~ . . ~ . "
      ". ~ . . ~ . "
      ". . rS . . . "
      ". . . . . rF");
  ConductTracker t;
  t.observe(s.observation(0));
  const int c5 = 4 * kSize + 2, c4 = 3 * kSize + 2, c3 = 2 * kSize + 2, f6 = 5 * kSize + 5;
  EXPECT_TRUE(t.at(f6).back_row);
  EXPECT_EQ(t.at(c5).moves, 0);
  for (const char* m : {"c2-d2", "c5-c4", "d2-c2", "c4-c3"}) s.apply(move(s, m));
  t.observe(s.observation(0));  // one observation a turn: the move c5-c4 was missed, c4-c3 seen
  s.apply(move(s, "c2-d2"));
  s.apply(move(s, "c3-c4"));  // back
  t.observe(s.observation(0));
  EXPECT_EQ(t.at(c4).moves, 2);
  EXPECT_TRUE(t.at(c4).retreated);
  EXPECT_EQ(t.at(c3).moves, 0);  // nothing stands there now
  EXPECT_FALSE(t.at(c4).back_row);
}

// A belief learned from games predicts the ranks of held-out games' hidden
// pieces better than the uniform deal (lower log-loss of the true rank)
// when the games' pieces act by their ranks: here a mover that picks the
// Marshal's moves 8 times and the General's 4 times as often as another
// piece's.
TEST(StrategoConductBelief, ALearnedTableBeatsTheUniformDealOnHeldOutGames) {
  const auto game = [](std::uint64_t seed) {
    Rng rng(seed);
    State s = State::random(rng, State::Setups::kGuarded);
    const State start = s;
    std::vector<Action> moves;
    ActionList legal;
    while (!s.is_terminal() && moves.size() < 60) {
      s.legal_actions(legal);
      double total = 0;
      std::vector<double> odds;
      for (Action a : legal) {
        const Rank r = s.at(a / kCells).rank;
        odds.push_back(r == kMarshal ? 8 : r == kGeneral ? 4 : 1);
        total += odds.back();
      }
      double pick = rng.uniform_double() * total;
      std::size_t i = 0;
      while (i + 1 < odds.size() && (pick -= odds[i]) >= 0) ++i;
      moves.push_back(legal[i]);
      s.apply(legal[i]);
    }
    return std::pair{start, moves};
  };
  ConductCounts counts;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const auto [start, moves] = game(seed);
    counts.add_game(start, moves);
  }
  EXPECT_GT(counts.pieces(), 10000);
  // Save and load: the table survives its text.
  std::stringstream text;
  ConductBelief(counts.likelihoods()).save(text);
  const std::string path =
      ::testing::TempDir() + "arbor-stratego-belief-" + std::to_string(::getpid()) + ".txt";
  { std::ofstream(path) << text.str(); }
  const ConductBelief learned = ConductBelief::load(path);
  double loss_learned = 0, loss_uniform = 0;
  long n = 0;
  for (std::uint64_t seed = 1001; seed <= 1100; ++seed) {
    auto [start, moves] = game(seed);
    std::array<ConductBelief, 2> a{learned, learned}, u;
    State s = start;
    for (std::size_t ply = 0; ply < moves.size(); ++ply) {
      const int me = s.to_move();
      const Observation o = s.observation(me);
      a[static_cast<std::size_t>(me)].observe(o, State::Setups::kGuarded);
      u[static_cast<std::size_t>(me)].observe(o, State::Setups::kGuarded);
      const auto pa = a[static_cast<std::size_t>(me)].marginals();
      const auto pu = u[static_cast<std::size_t>(me)].marginals();
      for (int c = 0; c < kCells; ++c) {
        const Piece& seen = o.cells[static_cast<std::size_t>(c)];
        if (seen.owner != 1 - me || seen.rank != kNoRank) continue;
        const auto r = static_cast<std::size_t>(rank_index(s.at(c).rank));
        loss_learned -= std::log(std::max(pa[static_cast<std::size_t>(c)][r], 1e-12));
        loss_uniform -= std::log(std::max(pu[static_cast<std::size_t>(c)][r], 1e-12));
        ++n;
      }
      s.apply(moves[ply]);
    }
  }
  ASSERT_GT(n, 1000);
  loss_learned /= static_cast<double>(n);
  loss_uniform /= static_cast<double>(n);
  EXPECT_LT(loss_learned, loss_uniform - 0.1) << loss_learned << " nats against " << loss_uniform;
  // A damaged table is refused with its file and row.
  { std::ofstream(path) << "arbor stratego conduct belief 1\n1 2 x\n"; }
  try {
    ConductBelief::load(path);
    ADD_FAILURE() << "loaded a damaged table";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("row 1"), std::string::npos) << e.what();
  }
  { std::ofstream(path) << "not a table\n"; }
  EXPECT_THROW(ConductBelief::load(path), std::runtime_error);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace arbor::stratego
