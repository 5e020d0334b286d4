// One suite, run on every game: random games from fixed seeds checked move by
// move against the game's own contract (OpenSpiel's basic tests and chess
// perft play this role elsewhere). A new game joins with one line in
// GameTypes below.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "games/go/state.h"
#include "games/gomoku/state.h"
#include "games/mnk.h"
#include "games/nim.h"
#include "games/stratego/state.h"
#include "games/symmetry.h"
#include "games/tictactoe.h"

namespace arbor {
namespace {

// How a game is set up for the suite, and how long its games may last.
struct TicTacToeSetup {
  using State = tictactoe::State;
  static State make() { return State{}; }
  static constexpr int kMaxPlies = 9;
  static constexpr int kGames = 300;
};
struct NimSetup {
  using State = nim::State;
  static State make() { return State{3, 4, 5}; }
  static constexpr int kMaxPlies = 12;
  static constexpr int kGames = 300;
};

struct Mnk554Setup {
  using State = mnk::State;
  static State make() { return State{}; }
  static constexpr int kMaxPlies = 25;
  static constexpr int kGames = 200;
};
struct Mnk643Setup {  // a board that is not square: no symmetries
  using State = mnk::State;
  static State make() { return State{mnk::Rules{6, 4, 3}}; }
  static constexpr int kMaxPlies = 24;
  static constexpr int kGames = 100;
};

struct Go9Setup {
  using State = go::State;
  static State make() { return State{9}; }
  static constexpr int kMaxPlies = 3 * 81;
  static constexpr int kGames = 6;
};
struct Go5Setup {
  using State = go::State;
  static State make() { return State{5}; }
  static constexpr int kMaxPlies = 3 * 25;
  static constexpr int kGames = 40;
};

struct Gomoku7Setup {
  using State = gomoku::State;
  static State make() { return State{gomoku::Rules{7, 7, false, 0}}; }
  static constexpr int kMaxPlies = 49;
  static constexpr int kGames = 60;
};
struct Gomoku15ExactSetup {
  using State = gomoku::State;
  static State make() { return State{gomoku::Rules{15, 15, true, 0}}; }
  static constexpr int kMaxPlies = 225;
  static constexpr int kGames = 6;
};
struct GomokuRectSetup {
  using State = gomoku::State;
  static State make() { return State{gomoku::Rules{9, 6, false, 40}}; }
  static constexpr int kMaxPlies = 40;
  static constexpr int kGames = 30;
};

struct StrategoSetup {
  using State = stratego::State;
  static State make() {
    static int game = 0;
    Rng rng(static_cast<std::uint64_t>(++game));
    return State::random(rng);
  }
  static constexpr int kMaxPlies = stratego::kMaxPlies;
  static constexpr int kGames = 20;
};

template <class Setup>
class Conformance : public ::testing::Test {};

using GameTypes =
    ::testing::Types<TicTacToeSetup, NimSetup, Mnk554Setup, Mnk643Setup, Go5Setup, Go9Setup,
                     Gomoku7Setup, Gomoku15ExactSetup, GomokuRectSetup, StrategoSetup>;
TYPED_TEST_SUITE(Conformance, GameTypes);

template <Game S>
std::set<Action> legal_set(const S& s) {
  ActionList actions;
  s.legal_actions(actions);
  return {actions.begin(), actions.end()};
}

template <Game S>
std::vector<float> encoded(const S& s) {
  std::vector<float> planes(static_cast<std::size_t>(s.plane_shape().size()));
  s.encode(planes);
  return planes;
}

// Calls check(state) before every move of kGames seeded random games, and
// final(state) at each end.
template <class Setup, class Check, class Final>
void for_each_position(Check check, Final final) {
  for (int g = 0; g < Setup::kGames; ++g) {
    Rng rng(static_cast<std::uint64_t>(1000 + g));
    auto state = Setup::make();
    int plies = 0;
    while (!state.is_terminal()) {
      ASSERT_LT(plies, Setup::kMaxPlies) << "game " << g << " did not end";
      check(state, rng);
      ActionList actions;
      state.legal_actions(actions);
      ASSERT_FALSE(actions.empty());
      state.apply(actions[rng.uniform(static_cast<std::uint32_t>(actions.size()))]);
      ++plies;
    }
    final(state);
  }
}

TYPED_TEST(Conformance, RandomGamesEndWithZeroSumReturns) {
  for_each_position<TypeParam>([](const auto&, Rng&) {},
                               [](const auto& s) {
                                 const Returns r = s.returns();
                                 EXPECT_GE(r[0], -1.0f);
                                 EXPECT_LE(r[0], 1.0f);
                                 EXPECT_EQ(r[0], -r[1]);
                                 EXPECT_TRUE(legal_set(s).empty());
                               });
}

TYPED_TEST(Conformance, IncrementalHashMatchesRecomputation) {
  for_each_position<TypeParam>([](const auto& s, Rng&) { ASSERT_EQ(s.hash(), s.compute_hash()); },
                               [](const auto& s) { ASSERT_EQ(s.hash(), s.compute_hash()); });
}

TYPED_TEST(Conformance, LegalActionsAreExactlyTheLegalOnes) {
  for_each_position<TypeParam>(
      [](const auto& s, Rng&) {
        ActionList actions;
        s.legal_actions(actions);
        const std::set<Action> unique(actions.begin(), actions.end());
        ASSERT_EQ(unique.size(), actions.size()) << "duplicate actions";
        for (Action a = 0; a < s.num_actions(); ++a)
          ASSERT_EQ(s.is_legal(a), unique.contains(a)) << "action " << a;
        EXPECT_FALSE(s.is_legal(-1));
        EXPECT_FALSE(s.is_legal(s.num_actions()));
      },
      [](const auto&) {});
}

TYPED_TEST(Conformance, CopiesStayIndependentAndAgree) {
  for_each_position<TypeParam>(
      [](const auto& s, Rng& rng) {
        auto copy = s;
        ASSERT_EQ(copy.hash(), s.hash());
        ASSERT_EQ(copy.to_string(), s.to_string());
        ActionList actions;
        s.legal_actions(actions);
        const Action a = actions[rng.uniform(static_cast<std::uint32_t>(actions.size()))];
        auto a1 = s, a2 = s;
        a1.apply(a);
        a2.apply(a);
        ASSERT_EQ(a1.hash(), a2.hash());
        ASSERT_EQ(a1.to_string(), a2.to_string());
        ASSERT_EQ(copy.hash(), s.hash()) << "applying to a copy changed the original";
      },
      [](const auto&) {});
}

TYPED_TEST(Conformance, EncodeFillsTheDeclaredShape) {
  for_each_position<TypeParam>(
      [](const auto& s, Rng&) {
        const PlaneShape shape = s.plane_shape();
        ASSERT_GT(shape.size(), 0);
        // A guard value after the planes catches writes past the end.
        std::vector<float> planes(static_cast<std::size_t>(shape.size()) + 1, NAN);
        s.encode(std::span<float>(planes.data(), static_cast<std::size_t>(shape.size())));
        for (int i = 0; i < shape.size(); ++i) ASSERT_TRUE(std::isfinite(planes[i])) << i;
        ASSERT_TRUE(std::isnan(planes.back()));
      },
      [](const auto&) {});
}

TYPED_TEST(Conformance, ActionsRoundTripThroughText) {
  for_each_position<TypeParam>(
      [](const auto& s, Rng&) {
        for (Action a : legal_set(s)) {
          const auto parsed = s.parse_action(s.action_to_string(a));
          ASSERT_TRUE(parsed.has_value()) << s.action_to_string(a);
          ASSERT_EQ(*parsed, a);
        }
        ASSERT_FALSE(s.parse_action("").has_value());
        ASSERT_FALSE(s.parse_action("\x01garbage").has_value());
      },
      [](const auto&) {});
}

TYPED_TEST(Conformance, SymmetriesFormAGroupActingOnActions) {
  const auto s = TypeParam::make();
  const int n = s.num_symmetries();
  ASSERT_GE(n, 1);
  std::vector<std::vector<Action>> maps(static_cast<std::size_t>(n));
  for (int sym = 0; sym < n; ++sym) {
    std::set<Action> image;
    for (Action a = 0; a < s.num_actions(); ++a) {
      const Action b = s.symmetry_action(sym, a);
      ASSERT_GE(b, 0);
      ASSERT_LT(b, s.num_actions());
      image.insert(b);
      maps[static_cast<std::size_t>(sym)].push_back(b);
    }
    ASSERT_EQ(static_cast<int>(image.size()), s.num_actions()) << "symmetry " << sym;
    if (sym == 0) {
      for (Action a = 0; a < s.num_actions(); ++a)
        ASSERT_EQ(maps[0][static_cast<std::size_t>(a)], a);
    }
  }
  // Closed under composition: every composite is one of the maps.
  for (const auto& f : maps)
    for (const auto& g : maps) {
      std::vector<Action> composite;
      for (Action a = 0; a < s.num_actions(); ++a)
        composite.push_back(f[static_cast<std::size_t>(g[static_cast<std::size_t>(a)])]);
      bool found = false;
      for (const auto& h : maps) found = found || h == composite;
      ASSERT_TRUE(found);
    }
}

TYPED_TEST(Conformance, TransformedPositionsMatchTransformedActionsAndPlanes) {
  for_each_position<TypeParam>(
      [](const auto& s, Rng&) {
        const PlaneShape shape = s.plane_shape();
        const auto planes = encoded(s);
        for (int sym = 0; sym < s.num_symmetries(); ++sym) {
          const auto t = s.transformed(sym);
          ASSERT_EQ(t.hash(), t.compute_hash());
          std::set<Action> image;
          for (Action a : legal_set(s)) image.insert(s.symmetry_action(sym, a));
          ASSERT_EQ(image, legal_set(t)) << "symmetry " << sym;
          if (shape.height == shape.width) {
            std::vector<float> moved(planes.size());
            transform_planes(shape, dihedral_element(s.num_symmetries(), sym), planes, moved);
            ASSERT_EQ(moved, encoded(t)) << "symmetry " << sym;
          }
        }
      },
      [](const auto&) {});
}

TYPED_TEST(Conformance, SampledStatesAgreeWithTheObservation) {
  for_each_position<TypeParam>(
      [](const auto& s, Rng& rng) {
        for (int player = 0; player < 2; ++player) {
          const auto sample = s.sample_state(player, rng);
          ASSERT_TRUE(sample.observation(player) == s.observation(player));
          ASSERT_EQ(sample.to_move(), s.to_move());
          // The mover knows their own pieces, so their options survive a deal.
          if (player == s.to_move()) {
            ASSERT_EQ(legal_set(sample), legal_set(s));
          }
        }
      },
      [](const auto&) {});
}

}  // namespace
}  // namespace arbor
