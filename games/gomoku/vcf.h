// Threat-space search (Allis 1994). Victory by continuous fours (VCF): a
// win where every attacking move makes a four, so each defence is forced.
// Victory by continuous threats (VCT): every attacking move makes a four or
// an open three, and every defence the rules leave (threat_defences: the
// blocks and the defender's own fours) is answered by a win. Gomoku engines
// search both apart from the main search because they are narrow and deep:
// a handful of candidate moves per level where the tree search sees
// hundreds.
#pragma once

#include <optional>

#include "games/gomoku/state.h"

namespace arbor::gomoku {

struct VcfLimits {
  int max_fours = 8;         // attacking moves in the sequence
  long max_nodes = 200'000;  // positions visited before giving up
};

struct VcfResult {
  std::optional<Action> move;  // the first move of a win by fours, if one was found
  long nodes = 0;
};

// The cells where a stone of the mover makes a four (a new five-point), in
// cell order: the state's four_points.
ActionList four_moves(const State& s);

// Looks for a VCF for the player to move. A win in one counts (depth 0).
// Sound: a move is returned only when every defence loses; but bounded, so
// a longer or unusual win may be missed.
VcfResult find_vcf(const State& s, const VcfLimits& limits = {});

struct VctLimits {
  int max_threats = 4;     // attacking moves (fours and threes) in the sequence
  long max_nodes = 5'000;  // positions visited before giving up
};

// Looks for a VCT for the player to move (a VCF counts). Sound like
// find_vcf; positions already decided within the search are looked up,
// not searched again.
VcfResult find_vct(const State& s, const VctLimits& limits = {});

}  // namespace arbor::gomoku
