// Search under hidden information on games small enough to value by hand.
//
// A coin lies hidden. The searcher may guess it now (right: +1, wrong:
// -0.5, so a blind guess is worth +0.25) or look first and then guess
// (right: +0.8, wrong: -0.8). Looking is worth +0.8 to a player whose guess
// can follow what it saw, and 0 to one whose later choice cannot.
//   - SO-ISMCTS splits its tree by what the look revealed: it looks.
//   - PIMC searches each deal knowing the coin: a guess now is +1 there,
//     so it guesses (the strategy fusion error of determinization).
//
// A second game has the opponent hold the hidden card, see below. IS-PUCT
// (the same tree searched by PUCT on an evaluator's priors and values) is
// held to the same answers.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "engine/is_puct.h"
#include "engine/ismcts.h"

namespace arbor {
namespace {

class PeekGame {
 public:
  static constexpr std::string_view kName = "peek";
  static constexpr Action kHeads = 0, kTails = 1, kLook = 2;
  struct Observation {
    bool looked = false;
    int seen = -1;
    bool done = false;
    bool operator==(const Observation&) const = default;
  };

  int to_move() const { return 0; }
  void legal_actions(ActionList& out) const {
    out.clear();
    if (done_) return;
    out.push_back(kHeads);
    out.push_back(kTails);
    if (!looked_) out.push_back(kLook);
  }
  bool is_legal(Action a) const { return !done_ && a >= 0 && a <= (looked_ ? 1 : 2); }
  void apply(Action a) {
    if (a == kLook) {
      looked_ = true;
      return;
    }
    done_ = true;
    right_ = a == coin_;
  }
  bool is_terminal() const { return done_; }
  Returns returns() const {
    const float v = looked_ ? (right_ ? 0.8f : -0.8f) : (right_ ? 1.0f : -0.5f);
    return {v, -v};
  }
  int public_outcome(Action a) const { return a == kLook ? 2 + coin_ : 0; }
  double material(int) const { return 0.0; }

  std::uint64_t hash() const { return compute_hash(); }
  std::uint64_t compute_hash() const {
    return static_cast<std::uint64_t>(coin_ + 2 * looked_ + 4 * done_ + 8 * right_);
  }
  int num_actions() const { return 3; }
  PlaneShape plane_shape() const { return {1, 1, 1}; }
  void encode(std::span<float> planes) const { planes[0] = looked_ ? 1.0f : 0.0f; }
  int num_symmetries() const { return 1; }
  Action symmetry_action(int, Action a) const { return a; }
  PeekGame transformed(int) const { return *this; }
  Observation observation(int) const { return {looked_, looked_ ? coin_ : -1, done_}; }
  PeekGame sample_state(int, Rng& rng) const {
    PeekGame g = *this;
    if (!looked_) g.coin_ = static_cast<int>(rng.uniform(2));
    return g;
  }
  std::string action_to_string(Action a) const {
    return a == kLook ? "look" : a == kHeads ? "heads" : "tails";
  }
  std::optional<Action> parse_action(std::string_view) const { return std::nullopt; }
  std::string to_string() const { return looked_ ? "looked" : "hidden"; }

 private:
  int coin_ = 0;
  bool looked_ = false, done_ = false, right_ = false;
};

static_assert(Game<PeekGame>);

const Deal<PeekGame> kDeal = [](Rng& rng) { return PeekGame{}.sample_state(0, rng); };

TEST(Ismcts, LooksBeforeGuessingBecauseItsTreeSplitsByWhatWasSeen) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Rng rng(seed);
    SoIsmcts<PeekGame, CutoffRolloutEvaluator<PeekGame>> search(
        CutoffRolloutEvaluator<PeekGame>{0, false});
    EXPECT_EQ(search.search(kDeal, 3000, rng), PeekGame::kLook) << "seed " << seed;
  }
}

TEST(IsPuct, LooksBeforeGuessingAndValuesTheLookAtItsWorth) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Rng rng(seed);
    IsPuct<PeekGame, UniformEvaluator> search(UniformEvaluator{});
    EXPECT_EQ(search.search(kDeal, 3000, rng), PeekGame::kLook) << "seed " << seed;
    int total = 0, looked = 0;
    for (const auto& [a, n] : search.root_visits()) {
      total += n;
      if (a == PeekGame::kLook) looked = n;
    }
    EXPECT_EQ(total, 2999);  // the first iteration evaluated the root
    EXPECT_GT(looked, 2700);
    // Looking is worth +0.8; the visits to blind guesses (+0.25) pull the
    // root's mean a little below.
    EXPECT_NEAR(search.root_value(0), 0.8, 0.06) << "seed " << seed;
  }
}

TEST(Ismcts, DeterminizedUctGuessesBlindBecauseEachDealShowsItTheCoin) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Rng rng(seed);
    SearchConfig c;
    c.rule = SelectionRule::kUcb1;
    const Action a =
        pimc_search<PeekGame>(kDeal, 8, 3000, c, CutoffRolloutEvaluator<PeekGame>{0, false}, rng);
    EXPECT_NE(a, PeekGame::kLook) << "seed " << seed;
  }
}

// The searcher plays safe (0) or bold. After bold the opponent, who sees
// its card (high one time in four), calls (high: -1 for the searcher,
// low: +1) or waits (+0.2). An opponent who calls only on a high card
// makes bold worth 0.25 * -1 + 0.75 * 0.2 = -0.1, so the searcher should
// play safe; one blind to its own card never calls (+0.5 for the searcher
// on average, against +0.2 for waiting), and bold looks worth +0.2.
class CallGame {
 public:
  static constexpr std::string_view kName = "call";
  static constexpr Action kSafe = 0, kBold = 1, kCall = 2, kWait = 3;
  struct Observation {
    int ply = 0;
    bool operator==(const Observation&) const = default;
  };

  int to_move() const { return static_cast<int>(moves_.size()) % 2; }
  void legal_actions(ActionList& out) const {
    out.clear();
    if (is_terminal()) return;
    out.push_back(moves_.empty() ? kSafe : kCall);
    out.push_back(moves_.empty() ? kBold : kWait);
  }
  bool is_legal(Action a) const {
    return !is_terminal() && (moves_.empty() ? a == kSafe || a == kBold : a == kCall || a == kWait);
  }
  void apply(Action a) { moves_.push_back(a); }
  bool is_terminal() const {
    return (moves_.size() == 1 && moves_[0] == kSafe) || moves_.size() == 2;
  }
  Returns returns() const {
    float v = 0.0f;
    if (moves_.size() == 2) v = moves_[1] == kWait ? 0.2f : card_ == 0 ? -1.0f : 1.0f;
    return {v, -v};
  }
  int private_detail(Action a) const { return a == kCall || a == kWait ? card_ : 0; }
  double material(int) const { return 0.0; }

  std::uint64_t hash() const { return compute_hash(); }
  std::uint64_t compute_hash() const {
    std::uint64_t h = static_cast<std::uint64_t>(card_);
    for (Action a : moves_) h = h * 5 + static_cast<std::uint64_t>(a + 1);
    return h;
  }
  int num_actions() const { return 4; }
  PlaneShape plane_shape() const { return {1, 1, 1}; }
  void encode(std::span<float> planes) const { planes[0] = static_cast<float>(moves_.size()); }
  int num_symmetries() const { return 1; }
  Action symmetry_action(int, Action a) const { return a; }
  CallGame transformed(int) const { return *this; }
  Observation observation(int) const { return {static_cast<int>(moves_.size())}; }
  CallGame sample_state(int, Rng& rng) const {
    CallGame g = *this;
    g.card_ = static_cast<int>(rng.uniform(4));
    return g;
  }
  std::string action_to_string(Action a) const { return std::to_string(a); }
  std::optional<Action> parse_action(std::string_view) const { return std::nullopt; }
  std::string to_string() const { return std::to_string(moves_.size()); }
  bool high_card() const { return card_ == 0; }

 private:
  int card_ = 0;
  std::vector<Action> moves_;
};

static_assert(Game<CallGame>);

Action call_game_choice(bool sighted_opponent, std::uint64_t seed) {
  Rng rng(seed);
  SoIsmcts<CallGame, CutoffRolloutEvaluator<CallGame>> search(
      CutoffRolloutEvaluator<CallGame>{0, false}, 1.41421356, sighted_opponent);
  const Deal<CallGame> deal = [](Rng& r) { return CallGame{}.sample_state(0, r); };
  return search.search(deal, 4000, rng);
}

TEST(Ismcts, PlaysSafeAgainstAnOpponentThatChoosesByItsOwnHiddenCard) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    EXPECT_EQ(call_game_choice(true, seed), CallGame::kSafe) << "seed " << seed;
}

TEST(Ismcts, AnOpponentBlindToItsOwnCardNeverCallsSoBoldLooksBetter) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    EXPECT_EQ(call_game_choice(false, seed), CallGame::kBold) << "seed " << seed;
}

// IS-PUCT's opponent chooses by the statistics of the searcher's
// information set, as SO-ISMCTS's blind opponent does (a net's priors at
// its nodes would see its dealt card; uniform ones see nothing): it waits,
// and bold (+0.2) beats safe (0).
TEST(IsPuct, WithUniformPriorsItsOpponentIsBlindToItsCardAndBoldLooksBetter) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Rng rng(seed);
    IsPuct<CallGame, UniformEvaluator> search(UniformEvaluator{});
    const Deal<CallGame> deal = [](Rng& r) { return CallGame{}.sample_state(0, r); };
    EXPECT_EQ(search.search(deal, 4000, rng), CallGame::kBold) << "seed " << seed;
    EXPECT_NEAR(search.root_value(0), 0.2, 0.06) << "seed " << seed;
  }
}

// An evaluator that sees what the opponent sees: at the opponent's node it
// calls on a high card and waits on a low one (its priors say so), and its
// value is that reply's result.
struct SightedCallEvaluator {
  static constexpr bool kGivesPriors = true;
  Returns evaluate(const CallGame& s, const ActionList& actions, std::span<float> priors, Rng&) {
    if (s.to_move() == 0) {
      for (float& p : priors) p = 1.0f / static_cast<float>(actions.size());
      return kDraw;
    }
    for (std::size_t i = 0; i < actions.size(); ++i)
      priors[i] = (actions[i] == CallGame::kCall) == s.high_card() ? 0.9f : 0.1f;
    const float v = s.high_card() ? -1.0f : 0.2f;
    return {v, -v};
  }
};

// Evaluated on one deal, the opponent's node grows into the searcher's
// information set, where the opponent cannot see its card: it waits and
// bold looks worth +0.2. Evaluated on every deal that reaches it, the node
// is valued as the sighted evaluator sees each deal: bold is worth
// 0.25 * -1 + 0.75 * 0.2 = -0.1, and safe (0) is the move.
TEST(IsPuct, AnOpponentNodeEvaluatedOnManyDealsIsValuedAsItsEvaluatorSeesThem) {
  const Deal<CallGame> deal = [](Rng& r) { return CallGame{}.sample_state(0, r); };
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Rng rng(seed);
    IsPuct<CallGame, SightedCallEvaluator> once(SightedCallEvaluator{});
    EXPECT_EQ(once.search(deal, 4000, rng), CallGame::kBold) << "seed " << seed;
    EXPECT_NEAR(once.root_value(0), 0.2, 0.06) << "seed " << seed;

    IsPuct<CallGame, SightedCallEvaluator> every(SightedCallEvaluator{});
    every.set_opponent_deals(4000);
    EXPECT_EQ(every.search(deal, 4000, rng), CallGame::kSafe) << "seed " << seed;
    int bold = 0;
    for (const auto& [a, n] : every.root_visits())
      if (a == CallGame::kBold) bold = n;
    EXPECT_GT(bold, 0);
    EXPECT_NEAR(every.root_value(0), 0.0, 0.06) << "seed " << seed;
    // Nothing grew below the opponent's node: the root, safe's and bold's.
    EXPECT_EQ(every.nodes(), 3u);
  }
}

}  // namespace
}  // namespace arbor
