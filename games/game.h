// The Game concept: one shape for every game Arbor plays
// (docs/ARCHITECTURE.md, "games/").
//
// A State is a copyable value. Players are 0 and 1; `returns()` of a terminal
// state gives one value per player from that player's own view (+1 win,
// -1 loss, 0 draw). Imperfect-information games expose what a player may
// see through `observation(player)` and deal a full state consistent with it
// through `sample_state(player, rng)`; perfect-information games inherit the
// trivial versions from PerfectInformation.
#pragma once

#include <array>
#include <concepts>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/fixed_vector.h"
#include "core/rng.h"

namespace arbor {

using Action = std::int32_t;
inline constexpr Action kNoAction = -1;

// Large enough for every game: 19x19 Go has 362 actions, 22x22 gomoku 484.
inline constexpr std::size_t kMaxActions = 512;
using ActionList = FixedVector<Action, kMaxActions>;

using Returns = std::array<float, 2>;

// Feature planes, channel-major: planes x height x width floats.
struct PlaneShape {
  int planes = 0;
  int height = 0;
  int width = 0;
  [[nodiscard]] int size() const { return planes * height * width; }
  bool operator==(const PlaneShape&) const = default;
};

template <class S>
concept Game = std::copyable<S> &&
    requires(const S& cs, S& s, ActionList& out, Action a, std::span<float> planes, int player,
             int sym, Rng& rng, std::string_view text) {
  typename S::Observation;
  requires std::equality_comparable<typename S::Observation>;
  { S::kName } -> std::convertible_to<std::string_view>;
  { cs.to_move() } -> std::same_as<int>;
  { cs.legal_actions(out) } -> std::same_as<void>;
  { cs.is_legal(a) } -> std::same_as<bool>;
  { s.apply(a) } -> std::same_as<void>;
  { cs.is_terminal() } -> std::same_as<bool>;
  { cs.returns() } -> std::same_as<Returns>;
  // Incremental Zobrist key, and a from-scratch recomputation for checks.
  { cs.hash() } -> std::same_as<std::uint64_t>;
  { cs.compute_hash() } -> std::same_as<std::uint64_t>;
  // Fixed for a game configuration (Go 9x9: 82 with pass).
  { cs.num_actions() } -> std::same_as<int>;
  { cs.plane_shape() } -> std::same_as<PlaneShape>;
  { cs.encode(planes) } -> std::same_as<void>;
  // Symmetries of the board: 8 (the dihedral group), 2 (the identity and
  // the left-right mirror) or 1 (none); games/symmetry.h's
  // dihedral_element names each as a move of the planes. Symmetry 0 is the
  // identity; `transformed(sym)` is the whole position under symmetry sym,
  // and `symmetry_action(sym, a)` the image of an action.
  { cs.num_symmetries() } -> std::same_as<int>;
  { cs.symmetry_action(sym, a) } -> std::same_as<Action>;
  { cs.transformed(sym) } -> std::same_as<S>;
  { cs.observation(player) } -> std::same_as<typename S::Observation>;
  { cs.sample_state(player, rng) } -> std::same_as<S>;
  { cs.action_to_string(a) } -> std::same_as<std::string>;
  { cs.parse_action(text) } -> std::same_as<std::optional<Action>>;
  { cs.to_string() } -> std::same_as<std::string>;
};

// A game whose positions encode for nets of several feature sets (Go: the
// AlphaZero planes, or those and liberties), told apart by their plane
// counts. A net reads the set of its own input planes, whatever the state
// was made with, so one game can be played by nets of different sets.
template <class S>
concept MultiFeatureGame = requires(const S& cs, int planes, std::span<float> out) {
  { cs.encodes(planes) } -> std::same_as<bool>;
  { cs.encode_as(planes, out) } -> std::same_as<void>;
};

// Whether a net of `planes` input planes can read positions of s's game.
template <Game S>
bool encodes_planes(const S& s, int planes) {
  if constexpr (MultiFeatureGame<S>)
    return s.encodes(planes);
  else
    return planes == s.plane_shape().planes;
}
// s's plane shape for a net of `planes` planes (encodes_planes holds).
template <Game S>
PlaneShape plane_shape_for(const S& s, int planes) {
  PlaneShape shape = s.plane_shape();
  shape.planes = planes;
  return shape;
}
// Encodes s for a net of `planes` planes (encodes_planes holds).
template <Game S>
void encode_for(const S& s, int planes, std::span<float> out) {
  if constexpr (MultiFeatureGame<S>)
    s.encode_as(planes, out);
  else
    s.encode(out);
}

// Trivial observation and determinization for perfect-information games:
// a player sees the whole state, so the only consistent deal is the state.
template <class S>
struct PerfectInformation {
  using Observation = S;
  S observation(int /*player*/) const { return static_cast<const S&>(*this); }
  S sample_state(int /*player*/, Rng& /*rng*/) const { return static_cast<const S&>(*this); }
  bool operator==(const PerfectInformation&) const = default;
};

inline Returns win_for(int player) {
  Returns r{-1.0f, -1.0f};
  r[player] = 1.0f;
  return r;
}
inline constexpr Returns kDraw{0.0f, 0.0f};

}  // namespace arbor
