// Search under hidden information on a game small enough to value by hand.
//
// A coin lies hidden. The searcher may guess it now (right: +1, wrong:
// -0.5, so a blind guess is worth +0.25) or look first and then guess
// (right: +0.8, wrong: -0.8). Looking is worth +0.8 to a player whose guess
// can follow what it saw, and 0 to one whose later choice cannot.
//   - SO-ISMCTS splits its tree by what the look revealed: it looks.
//   - PIMC searches each deal knowing the coin: a guess now is +1 there,
//     so it guesses (the strategy fusion error of determinization).
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace arbor
